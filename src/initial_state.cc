// Initial states: statics, pinned and held statics, straight lines (see initial_state.h).
#include "src/initial_state.h"

#include <Eigen/LU>

#include <cmath>
#include <sstream>

#include "src/cable_model_impl.h"  // also CableModel<AutoDiffScalar> for dA/dc
#include "src/constitutive.h"
#include "src/enum_names.h"
#include "src/error.h"
#include "src/statics.h"

namespace cablefit {
namespace {

// A stretch to start Newton from: that of the sphere's wet weight, or 1 if the law cannot
// carry it (the static check in MakeCableSystem has already rejected impossible loads).
double GuessStretch(const CableSystem& sys) {
  const double e = StretchForTension(std::fabs(sys.SphereWetWeight()), sys.coefficients.EA, sys.options.law);
  return std::isfinite(e) ? e : 1.0;
}

StaticConstraint ConstraintOf(InitialKind kind) {
  switch (kind) {
    case InitialKind::kPinnedStatic: return StaticConstraint::kPinned;
    case InitialKind::kHeldStatic: return StaticConstraint::kHeldX;
    default: return StaticConstraint::kFree;
  }
}

// The initial state for a given unstretched length lambda0.
InitialState ShapeFor(const CaseSpec& spec, const CableSystem& sys, const SpectralMesh& mesh, double lambda0) {
  InitialState out;
  out.lambda0 = lambda0;
  const InitialSpec& init = spec.initial;
  const Vec2 top = sys.top.Position(0.0);
  const double e_guess = GuessStretch(sys);
  const bool sinks = sys.SphereWetWeight() + sys.CableWetWeight() * lambda0 > 0;
  CableModel<double> model(sys, sys.coefficients, mesh, lambda0);

  const bool anchored = sys.end0 == EndKind::kAnchor;
  // The case reader refuses these; a case built in code gets the same words.
  if (anchored && (init.kind == InitialKind::kPinnedStatic || init.kind == InitialKind::kHeldStatic))
    throw InputError("initial.kind: pinned_static and held_static need a sphere at s = 0, not an anchor");
  if (anchored && IsGiven(init.tension_N))
    throw InputError("initial.tension_N: a straight line to an anchor has the stretch of its distance");
  if (init.kind == InitialKind::kStraight) {
    // To the sphere's given position, or to the anchor (where the line's stretch follows
    // from the distance: the case reader refuses a tension there).
    const Vec2 end = anchored ? sys.anchor : init.sphere_position_m;
    const double dx = end[0] - top[0], dy = end[1] - top[1];
    const double distance = std::hypot(dx, dy);
    if (!(distance > 0))
      throw InputError(anchored ? "anchor.position_m: the anchor must not be at the top position"
                                : "initial.sphere_position_m: the sphere must not be at the top position");
    double stretch = distance / lambda0;
    if (IsGiven(init.tension_N)) {
      stretch = StretchForTension(init.tension_N, sys.coefficients.EA, sys.options.law);
      if (!std::isfinite(stretch))
        throw InputError("initial.tension_N = " + FormatNumber(init.tension_N) + ": law P cannot carry EA = " +
                         FormatNumber(sys.coefficients.EA) + " N or more");
    }
    out.y = StraightLineState(model, 0.0, {dx / distance, dy / distance}, stretch);
    return out;
  }

  VectorX<double> guess;
  if (anchored) {  // hanging between the anchor and the top
    const double e = StretchForTension(std::fabs(sys.CableWetWeight()) * lambda0, sys.coefficients.EA,
                                       sys.options.law);
    // An anchor on the floor: the line lies along it up to its touch-down point (a
    // catenary through both ends would dip through the floor and start Newton against
    // the contact's stiffness).
    const bool on_floor = sys.seabed.present && sys.anchor[1] <= sys.seabed.y + sys.d0;
    if (!on_floor || !GroundedLineState(model, 0.0, sys.anchor, sys.seabed.y, &guess))
      guess = SaggedLineState(model, 0.0, sys.anchor, std::isfinite(e) ? e : 1.0);
  } else if (init.kind == InitialKind::kStatic) {
    guess = StraightLineState(model, 0.0, {0.0, sinks ? -1.0 : 1.0}, e_guess);
  } else if (init.kind == InitialKind::kPinnedStatic) {
    const double e = StretchForTension(std::fabs(sys.CableWetWeight()) * lambda0, sys.coefficients.EA,
                                       sys.options.law);
    guess = SaggedLineState(model, 0.0, init.sphere_position_m, std::isfinite(e) ? e : 1.0);
  } else {  // held: the sphere's x fixed, on a straight line from the top
    const double reach = lambda0 * e_guess, dx = init.sphere_x_m - top[0];
    if (std::fabs(dx) >= reach)
      throw InputError("initial.sphere_x_m = " + FormatNumber(init.sphere_x_m) + ": farther from the top (x = " +
                       FormatNumber(top[0]) + ") than the cable reaches (" + FormatNumber(reach) + " m)");
    const double dy = (sinks ? -1.0 : 1.0) * std::sqrt(reach * reach - dx * dx);
    guess = StraightLineState(model, 0.0, {dx / reach, dy / reach}, e_guess);
  }

  const StaticConstraint constraint = ConstraintOf(init.kind);
  try {
    const StaticSolution s = SolveStatics(model, 0.0, guess, constraint);
    out.y = s.y;
    out.holding_force_N = s.holding_force_N;
    out.newton_iterations = s.iterations;
    return out;
  } catch (const NumericalError&) {
    if (sys.current[0] == 0.0 && sys.current[1] == 0.0) throw;
  }
  // A strong current can defeat Newton from a vertical guess: continue in the current.
  VectorX<double> y = guess;
  const int kSteps = 16;
  for (int k = 1; k <= kSteps; ++k) {
    CableSystem scaled = sys;
    scaled.current = {sys.current[0] * k / kSteps, sys.current[1] * k / kSteps};
    CableModel<double> step_model(scaled, scaled.coefficients, mesh, lambda0);
    const StaticSolution s = SolveStatics(step_model, 0.0, y, constraint);
    y = s.y;
    out.holding_force_N = s.holding_force_N;
    out.newton_iterations += s.iterations;
  }
  out.y = y;
  return out;
}

double StretchedLength(const CableSystem& sys, const SpectralMesh& mesh, const InitialState& state) {
  CableModel<double> model(sys, sys.coefficients, mesh, state.lambda0);
  VectorX<double> f(model.Size());
  const CableWorkspace<double>& w = model.Evaluate(0.0, state.y.data(), f.data());
  double sum = 0.0;
  for (int j = 0; j <= mesh.n; ++j) sum += mesh.weight[j] * w.e[j];
  return w.lambda * sum;
}

}  // namespace

InitialState MakeInitialState(const CaseSpec& spec, const CableSystem& sys, const SpectralMesh& mesh) {
  const InitialKind kind = spec.initial.kind;
  if (kind != InitialKind::kStraight) {
    const double v = sys.winch.Speed(0.0);
    const Vec2 u = sys.top.Velocity(0.0);
    // At the key that sets the motion where the spec came from a file, else at the file.
    const auto where = [&spec](const std::string& source_key) {
      if (!source_key.empty()) return source_key + ": ";
      return spec.source_path.empty() ? std::string() : spec.source_path + ": ";
    };
    if (v != 0.0)
      throw InputError(where(spec.winch.source_key) + "initial.kind = \"" +
                       std::string(NameOf(kInitialKindNames, kind)) +
                       "\" needs the cable at rest at t = 0, but the winch speed is " + FormatNumber(v) +
                       " m/s then" +
                       (spec.winch.kind == WinchKind::kTable
                            ? ": start the table later, from a speed of 0 (the winch rests until then), or use "
                              "initial.kind = \"straight\""
                            : " (start the schedule later, or use initial.kind = \"straight\")"));
    if (u[0] != 0.0 || u[1] != 0.0) {
      const std::string fix =
          spec.top.kind == TopMotionKind::kTable
              ? ": the [top] table's spline moves at its first point; start the table later (the top rests "
                "at its first point until then), use top.kind = \"ramp\" for a tow from rest, or use "
                "initial.kind = \"straight\""
              : " (start the motion later, or use initial.kind = \"straight\")";
      throw InputError(where(spec.top.source_key) + "initial.kind = \"" + std::string(NameOf(kInitialKindNames, kind)) +
                       "\" needs the top at rest at t = 0, but its velocity is (" + FormatNumber(u[0]) + ", " +
                       FormatNumber(u[1]) + ") m/s then" + fix);
    }
  }
  const double length = spec.winch.initial_length_m;
  InitialState state;
  if (spec.winch.length_reference == LengthReference::kUnstretched) {
    state = ShapeFor(spec, sys, mesh, length);
  } else {
    if (kind == InitialKind::kStraight && sys.end0 == EndKind::kAnchor)
      throw InputError("winch.length_reference = \"stretched\" with initial.kind = \"straight\" to an anchor: the "
                       "straight line's length is the distance to the anchor; give the unstretched length instead");
    if (kind == InitialKind::kStraight && !IsGiven(spec.initial.tension_N))
      throw InputError("winch.length_reference = \"stretched\" with initial.kind = \"straight\" needs "
                       "initial.tension_N (the stretch of the line)");
    // Fixed point lambda <- lambda L_target / L(lambda): converges fast since L ~ e lambda.
    double lambda0 = length / GuessStretch(sys);
    for (int iter = 0; iter < 60; ++iter) {
      state = ShapeFor(spec, sys, mesh, lambda0);
      const double stretched = StretchedLength(sys, mesh, state);
      if (std::fabs(stretched - length) < 1e-13 * length) break;
      lambda0 *= length / stretched;
      if (iter == 59)
        throw NumericalError("could not match the stretched initial length winch.initial_length_m = " +
                             FormatNumber(length) + " m (reached " + FormatNumber(stretched) + " m)");
    }
  }
  const StateLayout layout(mesh.n, sys.end0 == EndKind::kSphere, spec.winch.speed_reference == LengthReference::kStretched);
  // With water.surface_y_m the line may leave the water (mooring.md §5).
  for (int j = layout.first_free_node(); j <= layout.last_free_node() && !sys.has_surface; ++j)
    if (state.y[layout.Position(j, 1)] > 1e-9) {
      state.warnings.push_back("the initial shape has node " + std::to_string(j) + " at y = " +
                               FormatNumber(state.y[layout.Position(j, 1)]) +
                               " m, above the water surface: the model assumes y <= 0");
      break;
    }
  // Before a [top] table the top is at rest at its first point: a table that starts later
  // moving jumps to its velocity there, an impulse on the line.
  if (spec.top.kind == TopMotionKind::kTable && spec.top.table_time_s.front() > 0.0) {
    const double t0 = spec.top.table_time_s.front();
    const Vec2 u = sys.top.Velocity(t0);
    if (u[0] != 0.0 || u[1] != 0.0)
      state.warnings.push_back("the [top] table starts at t = " + FormatNumber(t0) + " s moving at (" +
                               FormatNumber(u[0]) + ", " + FormatNumber(u[1]) +
                               ") m/s: the top jumps there from rest to that velocity (an impulse on the line); "
                               "a tow from rest is top.kind = \"ramp\"");
  }
  return state;
}

}  // namespace cablefit

namespace cablefit {

Eigen::MatrixXd InitialStateSensitivity(const CaseSpec& spec, const CableSystem& sys, const SpectralMesh& mesh,
                                        const InitialState& state) {
  CableModel<double> model(sys, sys.coefficients, mesh, state.lambda0);
  const StateLayout& layout = model.layout();
  const int size = model.Size();
  Eigen::MatrixXd sensitivity = Eigen::MatrixXd::Zero(size, kNumCoefficients);
  if (spec.winch.length_reference == LengthReference::kStretched)
    throw InputError("winch.length_reference = \"stretched\": derivatives with respect to the coefficients are "
                     "not supported for a stretched initial length (lambda0 would depend on EA)");
  const InitialKind kind = spec.initial.kind;
  if (kind == InitialKind::kStraight) {
    if (!IsGiven(spec.initial.tension_N)) return sensitivity;  // the shape is given outright
    const double te = spec.initial.tension_N, ea = sys.coefficients.EA;
    const double de_dea = sys.options.law == ConstitutiveLaw::kPaper ? -te / ((ea - te) * (ea - te)) : -te / (ea * ea);
    const Vec2 top = sys.top.Position(0.0);
    // A straight line to the sphere with a given tension (never an anchor: refused there).
    const double dx = state.y[layout.Position(0, 0)] - top[0], dy = state.y[layout.Position(0, 1)] - top[1];
    const double distance = std::hypot(dx, dy);
    for (int j = layout.first_free_node(); j <= layout.last_free_node(); ++j) {
      const double along = (1.0 - mesh.sigma[j]) * state.lambda0 * de_dea;
      sensitivity(layout.Position(j, 0), 0) = along * dx / distance;
      sensitivity(layout.Position(j, 1), 0) = along * dy / distance;
    }
    return sensitivity;
  }
  // Static: the free coordinates as in SolveStatics.
  const std::vector<int> free = FreeCoordinates(layout, ConstraintOf(kind));
  const int offset = layout.velocity_offset();
  Eigen::MatrixXd jacobian;
  model.Jacobian(0.0, state.y.data(), &jacobian);
  Eigen::MatrixXd a_y(free.size(), free.size());
  for (size_t i = 0; i < free.size(); ++i)
    for (size_t k = 0; k < free.size(); ++k) a_y(i, k) = jacobian(offset + free[i], free[k]);
  // dA/dc: the model on coefficients carrying derivative directions.
  using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNumCoefficients, 1>>;
  auto seeded = [](double value, int k) {
    Ad x(value);
    x.derivatives().setZero();
    x.derivatives()[k] = 1.0;
    return x;
  };
  const Coefficients<double>& c = sys.coefficients;
  Coefficients<Ad> ca;
  for (int k = 0; k < kNumCoefficients; ++k) ca[k] = seeded(c[k], k);
  CableModel<Ad> ad_model(sys, ca, mesh, state.lambda0);
  std::vector<Ad> y(size), f(size);
  for (int i = 0; i < size; ++i) {
    y[i] = Ad(state.y[i]);
    y[i].derivatives().setZero();
  }
  ad_model.Rhs(0.0, y.data(), f.data());
  Eigen::MatrixXd a_c(free.size(), kNumCoefficients);
  for (size_t i = 0; i < free.size(); ++i) a_c.row(i) = f[offset + free[i]].derivatives().transpose();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a_y);
  if (!lu.isInvertible())
    throw NumericalError("the static Jacobian is singular (a slack initial shape?): the initial state's "
                         "sensitivity to the coefficients is undefined");
  const Eigen::MatrixXd d_free = -lu.solve(a_c);
  for (size_t i = 0; i < free.size(); ++i) sensitivity.row(free[i]) = d_free.row(i);
  return sensitivity;
}

}  // namespace cablefit
