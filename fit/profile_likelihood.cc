// Profile-likelihood intervals (see profile_likelihood.h).
#include "fit/profile_likelihood.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fit/solver_callbacks.h"
#include "src/error.h"
#include "fit/uncertainty.h"

namespace cablefit {
namespace {

// C_j(v) - C_min, found by a local solve from `warm` (scaled values, updated to the
// constrained optimum). NaN where the solve fails.
class Profile {
 public:
  Profile(FitProblem& fit, size_t j, double minimum_cost, const std::vector<double>& optimum, int threads,
          const std::atomic<bool>* stop, double roughness)
      : fit_(fit), j_(j), minimum_cost_(minimum_cost), warm_(optimum), stop_(stop), roughness_(roughness) {
    options_.callbacks.push_back(&stop_);  // Ctrl-C ends a constrained solve too
    // A rough model's constrained solve ends as the fit's does, where a step's predicted
    // gain falls below the roughness (NaN: a smooth one, never).
    options_.callbacks.push_back(&roughness_);
    options_.linear_solver_type = ceres::DENSE_QR;
    options_.max_num_iterations = 30;
    options_.num_threads = threads;
    // An end is wanted to 1% of f, i.e. 2 dC to about 0.04 f^2 / 2, ~1e-4 of the cost of a
    // fit with a few hundred samples; a relative change of 1e-6 per iteration is well below.
    options_.function_tolerance = 1e-6;
    options_.parameter_tolerance = 1e-10;
    options_.gradient_tolerance = 1e-16;
    options_.max_num_line_search_step_size_iterations = 0;
    options_.logging_type = ceres::SILENT;
  }

  // The excess cost 2 (C_j(v) - C_min) at physical value v.
  double ExcessAt(double v) {
    ++solves_;
    for (size_t i = 0; i < warm_.size(); ++i) *fit_.value(i) = warm_[i];
    *fit_.value(j_) = v / fit_.scale(j_);
    ceres::Problem* problem = fit_.problem();
    problem->SetParameterBlockConstant(fit_.value(j_));
    ceres::Solver::Summary summary;
    ceres::Solve(options_, problem, &summary);
    problem->SetParameterBlockVariable(fit_.value(j_));
    if (stop_.Requested() || !summary.IsSolutionUsable() || !std::isfinite(summary.final_cost)) return NAN;
    for (size_t i = 0; i < warm_.size(); ++i) warm_[i] = *fit_.value(i);
    // A constrained minimum cannot lie below the free one; round-off can put it there.
    return std::max(0.0, 2 * (summary.final_cost - minimum_cost_));
  }
  int solves() const { return solves_; }
  bool interrupted() const { return stop_.Requested(); }

 private:
  FitProblem& fit_;
  size_t j_;
  double minimum_cost_;
  std::vector<double> warm_;
  StopRequestWatcher stop_;
  CostRoughnessWatcher roughness_;
  ceres::Solver::Options options_;
  int solves_ = 0;
};

struct End {
  double value = kNotGiven;
  bool at_bound = false;
  std::string failure;
};

// One end of the interval, on the side `direction` (+1 or -1) of the optimum.
End FindEnd(Profile& profile, double optimum, double std_error, double factor, double bound, int direction) {
  End end;
  auto g = [&](double v) { return std::sqrt(profile.ExcessAt(v)) - factor; };
  double inside = optimum, g_inside = -factor;  // g(optimum) = -f
  double outside = kNotGiven, g_outside = 0.0;
  for (double k : {1.0, 2.0, 4.0, 8.0}) {
    double v = optimum + direction * k * factor * std_error;
    const bool past = IsGiven(bound) && direction * (v - bound) >= 0;
    if (past) v = bound;
    const double gv = g(v);
    if (!std::isfinite(gv)) {
      end.failure = profile.interrupted() ? "interrupted (SIGINT)" : "the constrained solve failed at " + FormatNumber(v);
      return end;
    }
    if (std::fabs(gv) < 0.01 * factor && !past) {  // a cost quadratic enough: the first guess holds
      end.value = v;
      return end;
    }
    if (gv >= 0) {
      outside = v;
      g_outside = gv;
      break;
    }
    inside = v;
    g_inside = gv;
    if (past) {  // the cost stays within the level up to the bound
      end.value = bound;
      end.at_bound = true;
      return end;
    }
  }
  if (!IsGiven(outside)) {
    end.failure = "the cost stays within the interval's level for 8 factor standard errors";
    return end;
  }
  // Illinois regula falsi between inside (g < 0) and outside (g >= 0).
  int kept_side = 0;
  for (int iteration = 0; iteration < 12; ++iteration) {
    const double v = (inside * g_outside - outside * g_inside) / (g_outside - g_inside);
    const double gv = g(v);
    if (!std::isfinite(gv)) {
      end.failure = profile.interrupted() ? "interrupted (SIGINT)" : "the constrained solve failed at " + FormatNumber(v);
      return end;
    }
    if (std::fabs(gv) < 0.01 * factor) {
      end.value = v;
      return end;
    }
    if (gv < 0) {
      inside = v;
      g_inside = gv;
      if (kept_side == -1) g_outside /= 2;
      kept_side = -1;
    } else {
      outside = v;
      g_outside = gv;
      if (kept_side == 1) g_inside /= 2;
      kept_side = 1;
    }
  }
  end.value = (inside * g_outside - outside * g_inside) / (g_outside - g_inside);
  return end;
}

}  // namespace

std::vector<ProfileInterval> ProfileIntervals(FitProblem& fit, const std::vector<std::vector<double>>& sigma,
                                              const std::vector<double>& std_error, double factor,
                                              const std::vector<bool>& which, const std::vector<bool>& held_at_bound,
                                              int threads, const std::atomic<bool>* stop, std::ostream* progress,
                                              double roughness) {
  const Layout& layout = fit.layout();
  std::vector<ProfileInterval> intervals(layout.parameters.size());
  std::vector<double> optimum;
  for (size_t i = 0; i < layout.parameters.size(); ++i) optimum.push_back(*fit.value(i));
  fit.Build(sigma);
  // As in the fit's final solve: a parameter the data push against its bound stays there
  // (fit/active_set.h), or the bounded solver crawls along it.
  for (size_t i = 0; i < held_at_bound.size(); ++i)
    if (held_at_bound[i] && fit.problem()->HasParameterBlock(fit.value(i))) fit.problem()->SetParameterBlockConstant(fit.value(i));
  double minimum_cost = 0.0;
  if (!fit.problem()->Evaluate(ceres::Problem::EvaluateOptions(), &minimum_cost, nullptr, nullptr, nullptr)) {
    for (ProfileInterval& p : intervals) p.failure = "the cost cannot be evaluated at the optimum";
    return intervals;
  }
  for (size_t j = 0; j < layout.parameters.size(); ++j) {
    if (!which[j] || !IsGiven(std_error[j]) || !fit.problem()->HasParameterBlock(fit.value(j))) continue;
    const Parameter& p = layout.parameters[j];
    const double value = fit.Physical(j);
    Profile profile(fit, j, minimum_cost, optimum, threads, stop, roughness);
    const End low = FindEnd(profile, value, std_error[j], factor, p.bounds.lower, -1);
    const End high = FindEnd(profile, value, std_error[j], factor, p.bounds.upper, +1);
    ProfileInterval& interval = intervals[j];
    interval.low = low.value;
    interval.high = high.value;
    interval.low_at_bound = low.at_bound;
    interval.high_at_bound = high.at_bound;
    interval.solves = profile.solves();
    if (!low.failure.empty()) interval.failure = "lower end: " + low.failure;
    if (!high.failure.empty()) interval.failure += (interval.failure.empty() ? "" : "; ") + ("upper end: " + high.failure);
    if (progress != nullptr) {
      char line[256];
      std::snprintf(line, sizeof line, "profile %s: [%.6g, %.6g] in %d solves\n", p.Name().c_str(), interval.low,
                    interval.high, interval.solves);
      *progress << line;
    }
  }
  for (size_t i = 0; i < optimum.size(); ++i) *fit.value(i) = optimum[i];
  fit.Build(sigma);
  return intervals;
}

// The profile-likelihood intervals (fit/profile_likelihood.h) of the parameters asked for,
// or flagged: a covariance interval cut at a bound, a standard error above the value.
// Says where the two kinds of interval disagree by more than a quarter of the half-width.
void AddProfileIntervals(FitProblem& fit, const HistorySigmas& sigmas, const Uncertainty& u,
                         const std::vector<bool>& held_at_bound, const FitSettings& settings, bool costly,
                         FitResult* result) {
  if (result->interrupted) return;
  std::vector<bool> which(result->parameters.size(), false);
  bool any = false;
  for (size_t i = 0; i < result->parameters.size(); ++i) {
    const FittedParameter& p = result->parameters[i];
    if (!p.free || !IsGiven(p.std_error)) continue;
    const double low = p.value - u.interval_factor * p.std_error, high = p.value + u.interval_factor * p.std_error;
    const bool cut = p.ci95_low != low || p.ci95_high != high;
    which[i] = settings.profile || cut || p.std_error > std::fabs(p.value);
    any = any || which[i];
  }
  if (!any) return;
  if (costly && !settings.profile) {
    std::string names;
    for (size_t i = 0; i < which.size(); ++i)
      if (which[i]) names += (names.empty() ? "" : ", ") + result->parameters[i].name;
    result->warnings.push_back(
        "no profile-likelihood intervals for " + names +
        " (their covariance intervals are cut at a bound or wider than the value): each needs dozens of constrained "
        "solves, and with central-difference derivatives those take tens of minutes; --profile computes them");
    return;
  }
  const std::vector<ProfileInterval> profiles = ProfileIntervals(
      fit, sigmas.sigma, u.std_error, u.interval_factor, which, held_at_bound, std::max(1, settings.threads),
      settings.stop_requested, settings.progress, result->cost_roughness);
  for (size_t i = 0; i < result->parameters.size(); ++i) {
    if (!which[i]) continue;
    FittedParameter& p = result->parameters[i];
    const ProfileInterval& q = profiles[i];
    p.ci95_profile_low = q.low;
    p.ci95_profile_high = q.high;
    if (!q.failure.empty()) {
      result->warnings.push_back(p.name + ": its profile-likelihood interval is not complete (" + q.failure + ")");
      continue;
    }
    // Against the covariance interval as reported, cut at the bounds: an end at a bound
    // that both share is no disagreement.
    const double half = u.interval_factor * p.std_error;
    if (std::fabs(q.low - p.ci95_low) > 0.25 * half || std::fabs(q.high - p.ci95_high) > 0.25 * half)
      result->warnings.push_back(p.name + ": the profile-likelihood 95% interval [" + FormatNumber(q.low) + ", " +
                                 FormatNumber(q.high) + "]" + (q.low_at_bound || q.high_at_bound ? " (to its bound)" : "") +
                                 " differs from value +- " + FormatNumber(u.interval_factor) + " standard errors [" +
                                 FormatNumber(p.ci95_low) + ", " + FormatNumber(p.ci95_high) +
                                 "]: the cost is not quadratic over the interval; the profile interval follows it");
  }
}

}  // namespace cablefit
