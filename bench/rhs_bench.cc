// Cost of one RHS evaluation of the cable model (src/cable_model.h) for double and for
// ceres::Jet<double, 6> (the six fitted coefficients), and of the AutoDiff Jacobian used by
// statics and SDIRK3, at the static state of the nylon reel-in case (model.md §4.3
// estimates 12 N^2 + 150 N flop per RHS). Google Benchmark prints the table.
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include "src/cable_model_impl.h"
#include "src/case_file.h"
#include "src/initial_state.h"

namespace cablefit {
namespace {

struct Fixture {
  CableSystem sys;
  SpectralMesh col;
  InitialState init;
  explicit Fixture(int nodes) : sys(MakeSystem()), col(MakeSpectralMesh(1, nodes - 1)), init(Start(nodes)) {}
  static CaseSpec Spec(int nodes) {
    CaseSpec spec = ReadCaseFile(std::string(CABLEFIT_SOURCE_DIR) + "/data/cases/ward_nylon_reelin.toml");
    spec.numerics.nodes = nodes;
    return spec;
  }
  CableSystem MakeSystem() { return MakeCableSystem(Spec(10)); }
  InitialState Start(int nodes) { return MakeInitialState(Spec(nodes), sys, col); }
};

void BM_RhsDouble(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  CableModel<double> model(f.sys, f.sys.coefficients, f.col, f.init.lambda0);
  VectorX<double> dydt(model.Size());
  for (auto _ : state) {
    model.Rhs(0.8, f.init.y.data(), dydt.data());
    benchmark::DoNotOptimize(dydt.data());
  }
}

void BM_RhsJet6(benchmark::State& state) {
  using Jet = ceres::Jet<double, 6>;
  Fixture f(static_cast<int>(state.range(0)));
  const Coefficients<double>& c = f.sys.coefficients;
  CableModel<Jet> model(f.sys, {Jet(c.EA, 0), Jet(c.Cn, 1), Jet(c.Ct, 2), Jet(c.Cm, 3), Jet(c.CD, 4), Jet(c.CLm, 5)},
                        f.col, f.init.lambda0);
  VectorX<Jet> y(f.init.y.size()), dydt(model.Size());
  for (int i = 0; i < y.size(); ++i) y[i] = Jet(f.init.y[i]);
  for (auto _ : state) {
    model.Rhs(0.8, y.data(), dydt.data());
    benchmark::DoNotOptimize(dydt.data());
  }
}

void BM_Jacobian(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)));
  CableModel<double> model(f.sys, f.sys.coefficients, f.col, f.init.lambda0);
  Eigen::MatrixXd jac;
  for (auto _ : state) {
    model.Jacobian(0.8, f.init.y.data(), &jac);
    benchmark::DoNotOptimize(jac.data());
  }
}

BENCHMARK(BM_RhsDouble)->Arg(8)->Arg(10)->Arg(16)->Arg(25)->Arg(40);
BENCHMARK(BM_RhsJet6)->Arg(8)->Arg(10)->Arg(16)->Arg(25)->Arg(40);
BENCHMARK(BM_Jacobian)->Arg(8)->Arg(10)->Arg(16)->Arg(25)->Arg(40);

}  // namespace
}  // namespace cablefit

BENCHMARK_MAIN();
