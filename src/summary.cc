// FormatSummary (summary.h): the terminal summary printed by `cablefit simulate`.
#include "src/summary.h"

#include <cstdarg>
#include <cstdio>
#include <string>

namespace cablefit {
namespace {

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

// "label ............ value\n" with the value starting in a fixed column.
void Line(std::string* out, const char* label, const std::string& value) {
  *out += Format("  %-28s %s\n", label, value.c_str());
}

const char* InitialKindName(InitialKind kind) {
  switch (kind) {
    case InitialKind::kStatic:
      return "static equilibrium";
    case InitialKind::kPinnedStatic:
      return "static, sphere pinned";
    case InitialKind::kHeldStatic:
      return "static, sphere held at x";
    case InitialKind::kStraight:
      return "straight line at rest";
  }
  return "unknown";
}

}  // namespace

std::string FormatSummary(const SimulationResult& r) {
  std::string out;
  const std::string name = r.spec.name.empty() ? std::string("(unnamed)") : r.spec.name;
  out += "case " + name;
  if (!r.spec.source_path.empty()) out += " (" + r.spec.source_path + ")";
  out += '\n';

  const size_t n = r.time_s.size();
  if (n == 0) {
    Line(&out, "samples", "0");
  } else {
    Line(&out, "samples",
         Format("%zu, t = %.6g s to %.6g s", n, r.time_s.front(), r.time_s.back()));
  }
  const NumericsSpec& numerics = r.spec.numerics;
  Line(&out, "mesh", Format("%d element%s of degree %d (%zu nodes), s = 0 end: %s", numerics.elements,
                            numerics.elements == 1 ? "" : "s", numerics.Degree(), r.node_sigma.size(),
                            EndName(r.spec.end0)));
  Line(&out, "initial top tension",
       Format("%.6g N (%s)", r.initial_top_tension_N, InitialKindName(r.spec.initial.kind)));

  if (n > 0 && r.top_tension_N.size() == n) {
    size_t i_min = 0, i_max = 0;
    for (size_t i = 1; i < n; ++i) {
      if (r.top_tension_N[i] < r.top_tension_N[i_min]) i_min = i;
      if (r.top_tension_N[i] > r.top_tension_N[i_max]) i_max = i;
    }
    Line(&out, "min top tension",
         Format("%.6g N at t = %.6g s", r.top_tension_N[i_min], r.time_s[i_min]));
    Line(&out, "max top tension",
         Format("%.6g N at t = %.6g s", r.top_tension_N[i_max], r.time_s[i_max]));
    Line(&out, "final top tension",
         Format("%.6g N at t = %.6g s", r.top_tension_N[n - 1], r.time_s[n - 1]));
  }

  if (r.slack_time_s > 0.0 || IsGiven(r.first_slack_time_s)) {
    Line(&out, "slack time (strain <= 0)",
         Format("%.6g s, first at t = %.6g s", r.slack_time_s, r.first_slack_time_s));
  } else {
    Line(&out, "slack time (strain <= 0)", "0 s (never slack)");
  }
  Line(&out, "max node y", Format("%.6g m", r.max_node_y_m));

  const IntegratorStats& s = r.stats;
  Line(&out, "steps", Format("%ld (rejected %ld)", s.steps, s.rejected_steps));
  Line(&out, "RHS evaluations", Format("%ld", s.rhs_evaluations));
  if (s.jacobian_evaluations > 0 || s.lu_factorizations > 0 || s.newton_iterations > 0) {
    Line(&out, "Jacobians / LU / Newton",
         Format("%ld / %ld / %ld", s.jacobian_evaluations, s.lu_factorizations,
                s.newton_iterations));
  }
  if (s.steps > 0) {
    Line(&out, "step size", Format("%.3g s to %.3g s", s.min_step_s, s.max_step_s));
  }
  Line(&out, "wall time (integration)", Format("%.3f s", r.wall_time_s));

  const bool above_surface = !IsGiven(r.spec.water.surface_y_m) && r.max_node_y_m > 0.0;
  if (above_surface) {
    out += Format("warning: a node rose %.6g m above the water surface; the model assumes y <= 0\n",
                  r.max_node_y_m);
  }
  for (const std::string& w : r.warnings) out += "warning: " + w + '\n';
  if (r.warnings.empty() && !above_surface) Line(&out, "warnings", "none");
  return out;
}

}  // namespace cablefit
