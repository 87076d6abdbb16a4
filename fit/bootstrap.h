// The moving-block bootstrap of a fit (issue 13, `--bootstrap N`): standard errors and 95%
// intervals that need neither a quadratic cost nor independent noise.
//
// At the optimum p^ each history's residuals e_i = y_i - m_i(p^) are centred and cut into
// overlapping blocks of l_h consecutive samples; a replicate's data are
//   y*_i = m_i(p^) + e*_i,
// e* the concatenation of blocks drawn with replacement (circularly, so that every sample
// is equally likely), cut to n_h. Blocks keep the residuals' short-range correlation,
// which resampling single residuals would destroy (and with it the honesty of the
// intervals on 1 kHz records and digitized curves). l_h = n_h^(1/3) (the rate that
// balances a block bootstrap's bias and variance) times sqrt(tau_h), tau_h = (1 + rho) /
// (1 - rho) the AR(1) correlation time of the residuals' lag-1 correlation rho (>= 0),
// between 1 and n_h / 4. Each replicate is fitted again from p^ (the local solve alone:
// no scan, no other starts); the standard error is the replicates' standard deviation and
// the interval their 2.5% and 97.5% quantiles (percentile interval). Replicate b's noise
// comes from its own generator seeded with b, and the replicates run in parallel, one per
// thread: results do not depend on the thread count. A history with fewer than ~30
// independent stretches (n_h / tau_h) gets a warning: the residuals of a fit have lost the
// noise's lowest frequencies to the fitted parameters, too few blocks bring them back, and
// the intervals run narrow (tests/fit_coverage_test.cc: 33 of 40 at tau 9, n 120).
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/fit.h"
#include "fit/parameter_layout.h"

namespace cablefit {

struct BootstrapResult {
  int replicates = 0, failed = 0;                  // failed: replicates whose fit did not converge
  std::vector<std::vector<int>> block_length;      // per experiment, per history
  std::vector<double> std_error, ci95_low, ci95_high;  // per parameter (kNotGiven for fixed ones)
};

// experiments: as fitted (frozen steps); layout: the fit's, its starts moved to the
// optimum `values` (per parameter); model: per experiment, per history, the model values
// at the optimum; rho: per experiment, per history, the residuals' lag-1 correlation
// (kNotGiven: 0). settings: the fit's (its free set, bounds, threads, stop request).
BootstrapResult Bootstrap(const std::vector<Experiment>& experiments, const Layout& layout,
                          const std::vector<double>& values, const std::vector<std::vector<std::vector<double>>>& model,
                          const std::vector<std::vector<double>>& rho, int replicates, const FitSettings& settings);

// What every replicate shares: the experiments as fitted, each history's model values at
// the optimum, its centred residuals and block length, the layout with its starts at the
// optimum, and the settings of a replicate's local solve (one thread, one start, no scan).
struct BootstrapSetup {
  std::vector<Experiment> experiments;
  Layout at_optimum;
  std::vector<std::vector<std::vector<double>>> model, residuals;  // per experiment, history, sample
  std::vector<std::vector<int>> block_length;                      // per experiment, history
  FitSettings settings;
};

// Arguments as Bootstrap's.
BootstrapSetup PrepareBootstrap(const std::vector<Experiment>& experiments, const Layout& layout,
                                const std::vector<double>& values,
                                const std::vector<std::vector<std::vector<double>>>& model,
                                const std::vector<std::vector<double>>& rho, const FitSettings& settings);

// Replicate b (0-based; its noise from a generator seeded with b + 1): its fitted values,
// one per parameter of the layout, or empty where its fit failed or did not converge. The
// same numbers in any process: a campaign's bootstrap tasks (campaign/) run one each.
std::vector<double> FitBootstrapReplicate(const BootstrapSetup& setup, size_t b);

// The standard errors and percentile intervals of the free parameters from the
// replicates' values (empty entries: failed replicates, left out), into *result.
void SummarizeBootstrap(const Layout& layout, const std::vector<std::vector<double>>& fitted, BootstrapResult* result);

// The block length for n samples with lag-1 residual correlation rho (above).
int BlockLength(int n, double rho);

// Runs settings.bootstrap replicates at the fit's optimum (result's parameters, and each
// history's model values and residual correlation) and fills the parameters'
// std_error_bootstrap and ci95_bootstrap, the histories' block lengths and the counts, with
// warnings for an interrupted run, failed replicates, too few replicates, and histories
// with too few independent stretches. experiments and layout: as fitted.
void AddBootstrap(const std::vector<Experiment>& experiments, const Layout& layout, const FitSettings& settings,
                  FitResult* result);

}  // namespace cablefit
