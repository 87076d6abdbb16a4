// The model instantiated on ceres::Jet: derivatives of the simulation with respect to
// the six coefficients (EA, Cn, Ct, Cm, CD, CLm) against central finite differences of the
// double simulation with the same fixed steps, and the seabed's friction through the
// fit's sampler, and the RHS Jacobian df/dy (Eigen
// AutoDiffScalar inside the model) against finite differences. Ceres is included only
// here: the model receives Jets through its template parameter.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "src/cable_model_impl.h"
#include "src/initial_state.h"
#include "src/integrate.h"
#include "src/integrator_sdirk3.h"
#include "src/case_file.h"
#include "src/model_sampler_impl.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace jet_test {

using Jet6 = ceres::Jet<double, 6>;

// A buoy relaxation on the rubber cable (2-D: every coefficient acts; its axial modes are
// slow, so the run is smooth in the coefficients), 0.6 s from its held static start.
CaseSpec BuoyCase() {
  CaseSpec spec = testing::VerificationCase(testing::Material::kRubber, 1.8, 8);
  spec.sphere.mass_kg = -0.54 / 9.81 + 1000.0 * testing::SphereVolume(0.0254);
  spec.top.position_m = {0.0, -3.0};
  spec.initial.kind = InitialKind::kHeldStatic;
  spec.initial.sphere_x_m = 0.6;
  spec.model.compression = Compression::kSmooth;
  return spec;
}

constexpr double kDuration = 0.6;
constexpr double kStep = 1e-4;

// Final state of the double simulation with coefficients c.
VectorX<double> RunDouble(const CableSystem& sys, const SpectralMesh& col, const InitialState& init,
                          const Coefficients<double>& c) {
  CableModel<double> model(sys, c, col, init.lambda0);
  VectorX<double> y = init.y;
  IntegratorOptions options;
  options.kind = IntegratorKind::kRk4;
  options.step_s = kStep;
  Integrate(model, 0.0, kDuration, &y, options, [](const DenseStep<double>&) {});
  return y;
}

double& Component(Coefficients<double>& c, int k) { return c[k]; }

TEST(JetThroughSimulation, DerivativesMatchCentralDifferences) {
  const CaseSpec spec = BuoyCase();
  const CableSystem sys = MakeCableSystem(spec);
  const SpectralMesh col = MakeSpectralMesh(spec.numerics);
  const InitialState init = MakeInitialState(spec, sys, col);

  Coefficients<double> c = sys.coefficients;
  c.Ct = 0.01;  // nonzero so that every derivative is exercised
  Coefficients<Jet6> cj{Jet6(c.EA, 0), Jet6(c.Cn, 1), Jet6(c.Ct, 2),
                        Jet6(c.Cm, 3), Jet6(c.CD, 4), Jet6(c.CLm, 5)};
  CableModel<Jet6> model(sys, cj, col, init.lambda0);
  VectorX<Jet6> y(init.y.size());
  for (int i = 0; i < y.size(); ++i) y[i] = Jet6(init.y[i]);  // the start does not depend on c here
  IntegratorOptions options;
  options.kind = IntegratorKind::kRk4;
  options.step_s = kStep;
  Integrate(model, 0.0, kDuration, &y, options, [](const DenseStep<Jet6>&) {});

  const VectorX<double> base = RunDouble(sys, col, init, c);
  // The same arithmetic: on the x86-64 baseline the value parts equal the double run bit
  // for bit (RhsOnJets below checks the RHS exactly). The tolerance is for a target that
  // contracts multiply-adds differently on the two, where 6000 steps of a stiff system
  // amplify last-bit differences to ~1e-11; 1e-9 would still catch any real change.
  for (int i = 0; i < y.size(); ++i) EXPECT_NEAR(y[i].a, base[i], 1e-9 * (1 + std::fabs(base[i])));

  // Reference: central differences D(h) and D(h/2). The drag
  // terms |u|u are only C^1 in the state, so do not assume the O(h^2) error constant: for
  // any convergence order p >= 1 the error of D(h/2) is at most |D(h/2) - D(h)|, which is
  // the tolerance, plus the runs' round-off (~1e-11, as the value check above shows) over
  // the step. A wrong derivative is off by O(1).
  auto central = [&](int k, double h) {
    Coefficients<double> up = c, down = c;
    Component(up, k) += h;
    Component(down, k) -= h;
    return VectorX<double>((RunDouble(sys, col, init, up) - RunDouble(sys, col, init, down)) / (2 * h));
  };
  for (int k = 0; k < 6; ++k) {
    // Choose the step with the smallest error bound: EA is strongly nonlinear (wants small
    // steps), Ct's runs are noisy (wants large ones).
    VectorX<double> fine, coarse;
    double best = INFINITY, noise = 0;
    for (double relative : {1e-2, 1e-3, 1e-4}) {
      const double h = relative * std::max(std::fabs(Component(c, k)), 1e-2);
      const VectorX<double> d1 = central(k, h), d2 = central(k, h / 2);
      const double bound = (d2 - d1).lpNorm<Eigen::Infinity>() + 4e-11 / h;
      if (bound < best) {
        best = bound;
        fine = d2;
        coarse = d1;
        noise = 4e-11 / h;  // the runs' round-off over the difference step h/2
      }
    }
    const double scale = fine.lpNorm<Eigen::Infinity>();
    ASSERT_GT(scale, 0.0) << "coefficient " << k << " has no effect: the test would be vacuous";
    EXPECT_LT(best, 1e-3 * scale) << "the reference itself is poor for coefficient " << k;
    for (int i = 0; i < y.size(); ++i)
      EXPECT_NEAR(y[i].v[k], fine[i], noise + std::fabs(fine[i] - coarse[i]))
          << "coefficient " << k << " component " << i;
  }
}

// The seabed's friction, a coefficient since the Lindahl fit frees it: Lindahl's chain
// (data/cases/lindahl_T3.5s.toml at K = 8) through the first 3 s of its circle's one-period
// ramp, while the touch-down region slides and no segment goes slack yet; the fairlead
// tension sampled through the fit's path (SampleModel, its initial-state sensitivity
// included: friction has none at rest) with Jets, against central differences of the
// double runs. Reference and tolerance as above: D(h/2) within |D(h/2) - D(h)| plus the
// runs' round-off over h. The contact is smoothed over 1 mm instead of the case's 1e-8 m:
// a node that lifts off within one step is a kink in time, where the differences converge
// only to first order (at 1e-8 m and h = 1e-3, |Jet - D(h/2)| was 4x |D(h/2) - D(h)| at
// t = 1.2 s). With it and h = 1e-4 they agree within 8e-5 of the largest derivative (measured).
TEST(JetThroughSimulation, SeabedFrictionDerivativeMatchesCentralDifferences) {
  CaseSpec spec = ReadCaseFile(testing::DataPath("data/cases/lindahl_T3.5s.toml"));
  spec.numerics.elements = 8;
  spec.numerics.duration_s = 3.0;
  spec.seabed.smoothing_m = 1e-3;
  std::vector<SampleRequest> requests;
  for (int i = 1; i <= 30; ++i) requests.push_back({Quantity::kTopTension, 0.1 * i});
  Coefficients<double> c = CaseCoefficients(spec);
  ASSERT_EQ(c.friction, 0.3);
  using Jet2 = ceres::Jet<double, 2>;
  Coefficients<Jet2> cj = c.Cast<Jet2>();
  cj.friction.v[0] = 1.0;
  cj.Cn.v[1] = 1.0;  // a second direction, so that friction's column is not the only one
  const ModelSamples<Jet2> jets = SampleModel(spec, cj, requests);
  auto tension = [&](double friction) {
    Coefficients<double> at = c;
    at.friction = friction;
    return SampleModel(spec, at, requests).value;
  };
  auto central = [&](double h) {
    const std::vector<double> up = tension(c.friction + h), down = tension(c.friction - h);
    std::vector<double> d(up.size());
    for (size_t i = 0; i < d.size(); ++i) d[i] = (up[i] - down[i]) / (2 * h);
    return d;
  };
  const double h = 1e-4;
  const std::vector<double> coarse = central(h), fine = central(h / 2);
  double scale = 0;
  for (double d : fine) scale = std::max(scale, std::fabs(d));
  ASSERT_GT(scale, 1e-3) << "friction must move the tension for the test to mean anything";
  for (size_t i = 0; i < fine.size(); ++i)
    EXPECT_NEAR(jets.value[i].v[0], fine[i], std::fabs(fine[i] - coarse[i]) + 1e-9 / h + 1e-6 * scale)
        << "sample " << i;
}

// The double kernel computes D P, D V and D F column by column in vector pairs and the
// tangents as array operations (src/cable_model_impl.h); a Jet's goes row by row, point by
// point. Both sum each entry in the same order, and every division in the kernel is a
// product with a reciprocal, as ceres::Jet divides; so a Jet's value part is the double
// RHS bit for bit. States: one element and spectral elements with a sphere; law P's
// smooth compression inside its softplus band; the Lindahl mooring line (an anchor, the
// water surface, the seabed) moving, and at rest with its floor nodes inside the contact's
// smoothing band and sliding. Reference: CableModel<double>::Rhs at the same state;
// tolerance: none (exact equality), since a fit's values and its derivatives must come
// from the same arithmetic. Only without FMA contraction (the project's x86-64 baseline):
// a compiler may fuse a double multiply-add that a Jet's operators keep apart.
TEST(RhsOnJets, ValuePartIsTheDoubleRhsBitForBit) {
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
  GTEST_SKIP() << "multiply-adds may be contracted differently on double and on Jets";
#endif
  struct Variant {
    const char* name;
    bool mooring;
    int elements, degree;
    bool positions_moved;  // else only the velocities (the line keeps its contact state)
    double smooth_strain_scale, seabed_smoothing_m;
  };
  const Variant variants[] = {
      {"buoy, one element, p = 7", false, 1, 7, true, kNotGiven, kNotGiven},
      {"buoy, one element, p = 12", false, 1, 12, true, kNotGiven, kNotGiven},
      {"buoy, three elements", false, 3, 4, true, kNotGiven, kNotGiven},
      {"buoy, every segment in the softplus band", false, 1, 7, true, 0.013, kNotGiven},
      {"Lindahl, moving", true, 6, 4, true, kNotGiven, kNotGiven},
      {"Lindahl, floor nodes in the contact band, sliding", true, 6, 4, false, kNotGiven, 1e-4},
  };
  for (const Variant& v : variants) {
    CaseSpec spec = v.mooring ? ReadCaseFile(testing::DataPath("data/cases/lindahl_T3.5s.toml")) : BuoyCase();
    spec.numerics.elements = v.elements;
    spec.numerics.degree = v.degree;
    if (IsGiven(v.smooth_strain_scale)) spec.model.smooth_strain_scale = v.smooth_strain_scale;
    if (IsGiven(v.seabed_smoothing_m)) spec.seabed.smoothing_m = v.seabed_smoothing_m;
    const CableSystem sys = MakeCableSystem(spec);
    const SpectralMesh mesh = MakeSpectralMesh(spec.numerics);
    const InitialState init = MakeInitialState(spec, sys, mesh);
    CableModel<double> model(sys, sys.coefficients, mesh, init.lambda0);
    // The start, set in motion (and bent): velocities of ~1 cm/s.
    VectorX<double> y = init.y;
    const int velocities = model.layout().Velocity(model.layout().first_free_node(), 0);
    for (int i = v.positions_moved ? 0 : velocities; i < y.size(); ++i) y[i] += 1e-2 * std::sin(1.7 * i + 0.3);
    VectorX<double> f(y.size());
    model.Rhs(0.3, y.data(), f.data());

    const Coefficients<double>& c = sys.coefficients;
    const Coefficients<Jet6> cj{Jet6(c.EA, 0), Jet6(c.Cn, 1), Jet6(c.Ct, 2), Jet6(c.Cm, 3),
                                Jet6(c.CD, 4), Jet6(c.CLm, 5), Jet6(c.friction)};
    CableModel<Jet6> jet_model(sys, cj, mesh, init.lambda0);
    VectorX<Jet6> yj(y.size()), fj(y.size());
    for (int i = 0; i < y.size(); ++i) yj[i] = Jet6(y[i]);
    jet_model.Rhs(0.3, yj.data(), fj.data());
    for (int i = 0; i < y.size(); ++i) EXPECT_EQ(fj[i].a, f[i]) << v.name << ": " << model.DescribeComponent(i);
  }
}

TEST(RhsJacobian, MatchesFiniteDifferences) {
  // A moving, stretched, drag-loaded state: take the buoy 0.3 s after release.
  const CaseSpec spec = BuoyCase();
  const CableSystem sys = MakeCableSystem(spec);
  const SpectralMesh col = MakeSpectralMesh(spec.numerics);
  const InitialState init = MakeInitialState(spec, sys, col);
  CableModel<double> model(sys, sys.coefficients, col, init.lambda0);
  VectorX<double> y = init.y;
  IntegratorOptions options;
  options.kind = IntegratorKind::kRk4;
  Integrate(model, 0.0, 0.3, &y, options, [](const DenseStep<double>&) {});

  Eigen::MatrixXd jac;
  model.Jacobian(0.3, y.data(), &jac);
  const int size = model.Size();
  VectorX<double> fp(size), fm(size);
  for (int k = 0; k < size; ++k) {
    const double h = 1e-6 * std::max(1.0, std::fabs(y[k]));
    VectorX<double> yp = y, ym = y;
    yp[k] += h;
    ym[k] -= h;
    model.Rhs(0.3, yp.data(), fp.data());
    model.Rhs(0.3, ym.data(), fm.data());
    const VectorX<double> column = (fp - fm) / (2 * h);
    // Central differences: truncation ~h^2 f''' and round-off ~eps |f| / h; 1e-6 of the
    // column's scale covers both for the stiff axial entries (|J| up to ~1e8).
    const double scale = std::max(column.lpNorm<Eigen::Infinity>(), 1.0);
    for (int i = 0; i < size; ++i) EXPECT_NEAR(jac(i, k), column[i], 1e-6 * scale) << i << "," << k;
  }
}


// SDIRK3 with Jets carried through its Newton iteration (src/integrator_sdirk3.h):
// the duals must be the sensitivities of the implicit scheme. Reference: central
// differences of the double SDIRK3 at the same fixed steps, over a scan of difference
// steps (both runs solve the stage equations only to 1% of rtol = 1e-6, so the
// differences carry ~1e-8 noise over the step; at the best step they agree to 1e-4).
TEST(JetThroughSdirk3, SensitivitiesMatchCentralDifferences) {
  const CaseSpec spec = BuoyCase();
  const CableSystem sys = MakeCableSystem(spec);
  const SpectralMesh col = MakeSpectralMesh(spec.numerics);
  const InitialState init = MakeInitialState(spec, sys, col);
  IntegratorOptions options;
  options.kind = IntegratorKind::kSdirk3;
  options.step_s = 2e-3;
  // The same integrator on double: the same iteration and grid.
  auto run_double = [&](const Coefficients<double>& c) {
    CableModel<double> model(sys, c, col, init.lambda0);
    VectorX<double> y = init.y;
    IntegrateSdirk3Grid(model, model, 0.0, kDuration, &y, options, [](const DenseStep<double>&) {});
    return y;
  };
  Coefficients<double> c = sys.coefficients;
  c.Ct = 0.01;
  Coefficients<Jet6> cj{Jet6(c.EA, 0), Jet6(c.Cn, 1), Jet6(c.Ct, 2), Jet6(c.Cm, 3), Jet6(c.CD, 4), Jet6(c.CLm, 5)};
  CableModel<Jet6> model(sys, cj, col, init.lambda0);
  CableModel<double> value_model(sys, c, col, init.lambda0);
  VectorX<Jet6> y(init.y.size());
  for (int i = 0; i < y.size(); ++i) y[i] = Jet6(init.y[i]);
  const IntegratorStats stats = IntegrateSdirk3Grid(model, value_model, 0.0, kDuration, &y, options, [](const DenseStep<Jet6>&) {});
  // The grid: the graded start and equal steps, no step halved.
  EXPECT_EQ(stats.steps, static_cast<long>(internal::GradedSteps(kDuration, options.step_s).size()));
  const VectorX<double> base = run_double(c);
  for (int i = 0; i < y.size(); ++i) EXPECT_NEAR(y[i].a, base[i], 1e-7 * (1 + std::fabs(base[i])));
  for (int k = 0; k < 6; ++k) {
    double best = INFINITY;
    for (double relative : {1e-2, 1e-3, 1e-4, 1e-5}) {
      Coefficients<double> up = c, down = c;
      const double h = relative * std::max(std::fabs(Component(c, k)), 1e-2);
      Component(up, k) += h;
      Component(down, k) -= h;
      const VectorX<double> fd = (run_double(up) - run_double(down)) / (2 * h);
      double scale = 1e-12, error = 0;
      for (int i = 0; i < y.size(); ++i) scale = std::max(scale, std::fabs(fd[i]));
      for (int i = 0; i < y.size(); ++i) error = std::max(error, std::fabs(y[i].v[k] - fd[i]));
      best = std::min(best, error / scale);
    }
    EXPECT_LT(best, 1e-4) << "coefficient " << k;
  }
}

}  // namespace jet_test
}  // namespace cablefit
