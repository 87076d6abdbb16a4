// Identification of the coefficients EA, Cn, Ct, Cm, CD, CLm (and per-history time
// shifts) from one or several experiments by weighted nonlinear least squares:
//   minimise 1/2 sum_h sum_i ((model_h(t_i - shift_h; p) - y_hi) / sigma_h)^2
// with Ceres (Levenberg–Marquardt, exact Jacobians, residual blocks evaluated in
// parallel), then the uncertainty from ceres::Covariance, cov(p) = (J^T J)^-1 at the
// optimum (sigma_h estimated from the residuals, s_h^2 = RSS_h / (n_h - p n_h / n),
// where an experiment asks for it), with an identifiability check that names the
// parameters the data cannot determine instead of reporting a confident wrong number.
//
// Sharing: the cable coefficients (EA, Cn, Ct, Cm) of experiments with the same cable
// (diameter and mass per length) are one parameter; the sphere's (CD, CLm) are one per
// experiment. Experiment files may name groups to share differently
// (docs/experiment-format.md).
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <ostream>
#include <string>
#include <vector>

#include "fit/experiment.h"
#include "fit/goodness_of_fit.h"
#include "src/case_spec.h"
#include "src/cable_system.h"

namespace cablefit {

class SpareThreads;  // fit/spare_threads.h

struct ParameterBounds {
  double lower = kNotGiven;
  double upper = kNotGiven;
};

struct FitSettings {
  // EA, Cn, Ct, Cm, CD free; CLm and the seabed's friction fixed (the five), in
  // kCoefficientNames order.
  std::array<bool, kNumCoefficients> free = {true, true, true, true, true, false, false};
  std::array<ParameterBounds, kNumCoefficients> bounds;  // user bounds; defaults: >= 0 (EA > 0)
  int max_iterations = 50;
  int threads = 2;
  std::ostream* progress = nullptr;  // per-iteration lines (cost, gradient norm, step)
  // Scan each free time shift over its range before the local solve and start from the
  // best (fit/time_shift_scan.h); off only to show what the local solve alone finds.
  bool scan_time_shifts = true;
  // When this becomes true (a SIGINT handler sets it) the fit stops after the iteration
  // under way and returns the best parameters so far, with FitResult::interrupted set.
  const std::atomic<bool>* stop_requested = nullptr;
  // Local solves from this many start points (fit/multi_start.h), run in parallel on
  // `threads`; the best is kept. 1: the case files' values only.
  int starts = 1;
  // Profile-likelihood intervals for every free parameter with a standard error, not only
  // for those the covariance interval describes poorly (fit/profile_likelihood.h).
  bool profile = false;
  // Moving-block bootstrap replicates (fit/bootstrap.h), run in parallel on `threads`; 0: none.
  int bootstrap = 0;
  // Jacobians by central differences of the residuals instead of the exact Jets
  // (fit/numeric_experiment_cost.h): for cross-checks and the benchmark only.
  bool numeric_jacobian = false;
  // Set by Fit() for a multi-start's solves (fit/spare_threads.h): the threads whose
  // workers have no start left, which a solve borrows for its Jacobians. Null: none.
  SpareThreads* spare_threads = nullptr;
};

// One free time shift scanned before the local solve (fit/time_shift_scan.h).
struct TimeShiftScan {
  std::string history;  // its clock: "experiment/label" (a history's own) or "experiment" (shared)
  double lower_s = 0.0, upper_s = 0.0;
  int points = 0;
  double start_s = 0.0, best_s = 0.0;  // the shift before the scan, and the one chosen
  // Its histories' squared residuals in units of their starting sigmas, summed (before
  // the shared clock, fit.json files held one history's, in its SI unit squared).
  double start_cost = 0.0, best_cost = 0.0;
};

// One distinct minimum of a multi-start fit (fit/multi_start.h).
struct LocalMinimum {
  double negative_log_likelihood = 0.0;  // L, comparable across starts (fit/multi_start.h)
  std::vector<int> starts;               // the starts that ended in it, from 1 (the case files' values)
  std::vector<double> values;            // per parameter of FitResult::parameters, physical
  bool converged = false;                // the solve of its first start
};

struct FittedParameter {
  std::string name;         // "EA [cable d=1.5 mm, 1.18 g/m]", "time_shift [exp/label]"
  std::string coefficient;  // "EA" ... "CLm", or "time_shift"
  std::string group;
  std::vector<std::string> experiments;
  std::string unit;  // "N", "1", "s"
  bool free = false;
  bool identifiable = true;
  double start = 0.0, value = 0.0;
  double std_error = kNotGiven;  // not given for fixed or unidentifiable parameters
  double ci95_low = kNotGiven, ci95_high = kNotGiven;
  // Allowing for the residuals' autocorrelation (fit/goodness_of_fit.h,
  // AutocorrelationInflation): each history's sigma inflated by its AR(1) factor, the
  // covariance formed again; the interval as ci95 (same factor, cut at the bounds).
  // Not given where std_error is not, or when no history's residual lag-1 correlation
  // exceeds 3 / sqrt(n) (white noise's spread: the factors would be 1 within it).
  double std_error_autocorrelated = kNotGiven;
  double ci95_autocorrelated_low = kNotGiven, ci95_autocorrelated_high = kNotGiven;
  // The profile-likelihood interval (fit/profile_likelihood.h): with --profile for every
  // free parameter with a standard error, otherwise for those whose covariance interval
  // was cut at a bound or whose standard error exceeds their value. Not given where not
  // formed (or an end could not be found: a warning says why).
  double ci95_profile_low = kNotGiven, ci95_profile_high = kNotGiven;
  // The moving-block bootstrap's (fit/bootstrap.h; --bootstrap N): the replicates' standard
  // deviation and their 2.5% and 97.5% quantiles. Not given without it.
  double std_error_bootstrap = kNotGiven;
  double ci95_bootstrap_low = kNotGiven, ci95_bootstrap_high = kNotGiven;
  double lower = kNotGiven, upper = kNotGiven;
};

struct HistoryFit {
  std::string experiment, label, file;
  Quantity quantity;
  int samples = 0;
  double sigma = 0.0;  // SI
  bool sigma_estimated = false;
  double rms_residual = 0.0;             // SI
  double rms_normalised_residual = 0.0;  // in units of sigma
  double time_shift_s = 0.0;             // fitted (or fixed) shift: model evaluated at t - shift
  HistoryGoodness goodness;              // its chi-square test and residual autocorrelation
  int bootstrap_block_length = 0;        // samples per block of the bootstrap (0: none ran)
  // The model values the final residuals were computed from, at the model times
  // t_i - shift (one per sample, in the history's order), SI.
  std::vector<double> model_time_s, model_value;
};

struct FitResult {
  std::vector<FittedParameter> parameters;
  // Correlations among the free identifiable parameters; correlation_index[i] is the
  // index in `parameters` of row/column i.
  Eigen::MatrixXd correlation;
  std::vector<int> correlation_index;
  double initial_cost = 0.0, final_cost = 0.0;
  int iterations = 0;
  std::string termination;
  bool converged = false;
  bool interrupted = false;  // stopped by FitSettings::stop_requested (never converged)
  // Where an experiment asks for central differences: the final pass's cost roughness
  // (fit/cost_roughness.h), and whether the solve stopped on it; NaN otherwise.
  double cost_roughness = kNotGiven;
  bool stopped_on_roughness = false;
  double wall_time_s = 0.0;
  // The 95% intervals are value +- interval_factor * std_error: Student's t quantile
  // t_{0.975, interval_dof} when some sigma was estimated from the residuals (dof: those
  // histories' samples less their share of the free parameters), else the normal 1.96
  // (interval_dof kNotGiven).
  double interval_factor = 0.0;
  double interval_dof = kNotGiven;
  std::vector<HistoryFit> histories;
  // The residuals against the stated noise (fit/goodness_of_fit.h); its warnings are also
  // in `warnings`.
  GoodnessOfFit goodness;
  std::vector<TimeShiftScan> time_shift_scans;  // the best start's
  // The multi-start (fit/multi_start.h): how many starts, and the distinct minima they
  // reached, the best (the result above) first. One start: its own minimum.
  int starts = 1;
  std::vector<LocalMinimum> minima;
  // The bootstrap's replicates, and how many of their fits failed or did not converge
  // (left out of its statistics); 0 and 0 without one.
  int bootstrap_replicates = 0, bootstrap_failed = 0;
  std::vector<std::string> warnings;
  // Per experiment (in input order): the fitted coefficients, and the case the model was
  // integrated as at the optimum (src/model_sampler.h, ModelCase: those coefficients, the
  // fit's numerics including a frozen explicit step, the held smooth-law delta, the
  // duration reaching the last sample). Simulate(model_cases[e]) is the fitted curve.
  std::vector<Coefficients<double>> coefficients;
  std::vector<CaseSpec> model_cases;
};

// What one start's local solve of a multi-start fit (fit/multi_start.h) ended in: all that
// the fit needs of the starts other than the best. A campaign runs each start as a task of
// its own (campaign/) and hands the outcomes to FitFromStarts.
struct StartOutcome {
  std::string failure;  // "" unless the model could not be evaluated at the start values
  bool converged = false;
  int iterations = 0;
  double negative_log_likelihood = kNotGiven;  // L at its optimum (+inf where it failed)
  std::vector<double> values;                  // per parameter, physical (empty where it failed)
};

// Throws InputError for an impossible request (no free parameter, bounds that exclude
// the start, lower > upper), naming the parameter.
FitResult Fit(const std::vector<Experiment>& experiments, const FitSettings& settings);

// Start k (0-based, of settings.starts) of the fit of `experiments` (as read), solved on
// its own: the outcome that start has inside Fit(), bit for bit.
StartOutcome SolveStart(const std::vector<Experiment>& experiments, const FitSettings& settings, int k);

// Fit() with every start's outcome given (one per start, from SolveStart in any process):
// the best one is solved again here, which gives the numbers it had, and the fit finishes
// as Fit() does. The result equals Fit()'s (the wall time aside).
FitResult FitFromStarts(const std::vector<Experiment>& experiments, const FitSettings& settings,
                        const std::vector<StartOutcome>& outcomes);

// The experiments as Fit() integrates them: an explicit scheme's step frozen at a
// fraction of its stable step at the start values (fit.cc says why and how much). A
// replicate of a fit run in another process (a campaign's bootstrap task) starts from
// these, so that it integrates as the fit did.
std::vector<Experiment> ExperimentsAsFitted(const std::vector<Experiment>& experiments, const FitSettings& settings);

}  // namespace cablefit
