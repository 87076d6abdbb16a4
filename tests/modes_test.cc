// Small oscillations about the static state: eigenvalues of the RHS Jacobian (exact, by
// forward-mode differentiation) against model.md §6 (c) axial and (d) transverse modes.
// At rest the quadratic drag has no linear part, so the spectrum is +-i omega.
// (c) exact for a neutrally buoyant cable (m = rho a, uniform stretch):
//     beta tan beta = m lambda / Mx, omega = beta sqrt(K/m) / lambda, K = EA/e^2 (law P);
// (d) for m = rho a: beta tan beta = (m + m_a) lambda / Mx, omega = (beta/lambda)
//     sqrt(Te / (e (m + m_a))) (stretched geometry); other cases by a shooting reference
//     solution of the Sturm–Liouville problems (values in model.md).
// A vertical cable's x and y motions decouple: the y block of J gives the axial modes, the
// x block the transverse ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "src/cable_model.h"
#include "src/initial_state.h"
#include "tests/eigenvalues.h"
#include "tests/test_support.h"

namespace cablefit {
// Named after the file, not anonymous: files share a unity translation unit
// (tests/CMakeLists.txt).
namespace modes_test {

using testing::Material;
using testing::VerificationCase;

// Sorted positive imaginary parts of the eigenvalues of the axis-`axis` block of J.
std::vector<double> ModeFrequencies(const CaseSpec& spec, int axis, double* max_real_part = nullptr) {
  const CableSystem sys = MakeCableSystem(spec);
  const SpectralMesh col = MakeSpectralMesh(spec.numerics);
  const InitialState init = MakeInitialState(spec, sys, col);
  CableModel<double> model(sys, sys.coefficients, col, init.lambda0);
  Eigen::MatrixXd jac;
  model.Jacobian(0.0, init.y.data(), &jac);
  std::vector<int> idx;
  for (int i = 0; i < model.Size(); ++i)
    if (i % 2 == axis) idx.push_back(i);
  Eigen::MatrixXd block(idx.size(), idx.size());
  for (size_t i = 0; i < idx.size(); ++i)
    for (size_t k = 0; k < idx.size(); ++k) block(i, k) = jac(idx[i], idx[k]);
  const Eigen::VectorXcd eigenvalues = testing::Eigenvalues(block);
  std::vector<double> omega;
  double max_re = 0;
  for (int i = 0; i < eigenvalues.size(); ++i) {
    const auto ev = eigenvalues[i];
    max_re = std::max(max_re, std::fabs(ev.real()));
    if (ev.imag() > 0) omega.push_back(ev.imag());
  }
  std::sort(omega.begin(), omega.end());
  if (max_real_part) *max_real_part = max_re;
  return omega;
}

CaseSpec Neutral(Material material, double lambda, int nodes) {
  CaseSpec spec = VerificationCase(material, lambda, nodes);
  const double a = std::pow(spec.cable.diameter_m, 2) * std::numbers::pi / 4;
  spec.cable.mass_per_length_kg_m = 1000.0 * a;
  return spec;
}

constexpr int kAxial = 1, kTransverse = 0;

// N = 10 reproduces modes 1-2 to round-off of the eigen-solver (1e-8 relative is what
// model.md reports for its prototype); the exact references are printed to 9 digits, so
// assert 2e-8 relative.
TEST(AxialModes, NeutralRubberExact) {
  double max_re = 0;
  const std::vector<double> w = ModeFrequencies(Neutral(Material::kRubber, 1.52, 10), kAxial, &max_re);
  ASSERT_GE(w.size(), 3u);
  EXPECT_NEAR(w[0] / 1.68073716, 1.0, 2e-8);
  EXPECT_NEAR(w[1] / 28.2783159, 1.0, 2e-8);
  EXPECT_LT(max_re, 1e-9 * w.back());  // undamped at rest: a purely imaginary spectrum
}

TEST(AxialModes, ThirdModeConvergesSpectrally) {
  // model.md §6(c): mode-3 error 4.8e-3, 2e-5, 3e-8 at N = 6, 8, 10 (relative).
  const double exact = 56.4051532;
  const int nodes[] = {6, 8, 10};
  const double reference[] = {4.8e-3, 2e-5, 3e-8};
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> w = ModeFrequencies(Neutral(Material::kRubber, 1.52, nodes[k]), kAxial);
    const double err = std::fabs(w[2] / exact - 1.0);
    EXPECT_LT(err, 2.0 * reference[k]) << nodes[k];
    EXPECT_GT(err, reference[k] / 5.0) << nodes[k];
  }
}

TEST(AxialModes, NeutralNylonExact) {
  const std::vector<double> w = ModeFrequencies(Neutral(Material::kNylon, 16.7, 12), kAxial);
  EXPECT_NEAR(w[0] / 10.3117295, 1.0, 2e-8);
  EXPECT_NEAR(w[1] / 141.659014, 1.0, 2e-8);
  EXPECT_NEAR(w[2] / 282.173520, 1.0, 1e-7);
}

// Real (non-neutral) parameters against the shooting references; N = 16 resolves them to
// better than their 8-9 printed digits.
TEST(AxialModes, RealParameters) {
  const std::vector<double> rubber = ModeFrequencies(VerificationCase(Material::kRubber, 1.52, 16), kAxial);
  EXPECT_NEAR(rubber[0] / 1.67765836, 1.0, 3e-8);
  EXPECT_NEAR(rubber[1] / 27.3219326, 1.0, 3e-8);
  EXPECT_NEAR(rubber[2] / 54.4873147, 1.0, 3e-8);
  const std::vector<double> nylon = ModeFrequencies(VerificationCase(Material::kNylon, 16.7, 16), kAxial);
  EXPECT_NEAR(nylon[0] / 10.342732, 1.0, 1e-7);
  EXPECT_NEAR(nylon[1] / 173.05503, 1.0, 1e-7);
}

// model.md's "nylon 1.8 m" modes hang the common 1-D load (Ws = 4.369 N) on 1.8 m of
// nylon: only that gives its 31.67 rad/s (sqrt(EA/(lambda Mx)) = 31.8 for Mx = 0.548 kg);
// the 0.54 N buoy would ring at ~107 rad/s.
CaseSpec ShortNylon(int nodes) { return VerificationCase(Material::kNylon, 1.8, nodes); }

TEST(AxialModes, ShortNylon) {
  const std::vector<double> w = ModeFrequencies(ShortNylon(16), kAxial);
  EXPECT_NEAR(w[0] / 31.670137, 1.0, 1e-7);
}

TEST(TransverseModes, NeutralCables) {
  const std::vector<double> rubber = ModeFrequencies(Neutral(Material::kRubber, 1.52, 16), kTransverse);
  EXPECT_NEAR(rubber[0] / 1.62309914, 1.0, 3e-8);
  EXPECT_NEAR(rubber[1] / 19.4924548, 1.0, 3e-8);
  EXPECT_NEAR(rubber[2] / 38.7777696, 1.0, 3e-8);
  const std::vector<double> nylon = ModeFrequencies(Neutral(Material::kNylon, 16.7, 16), kTransverse);
  EXPECT_NEAR(nylon[0] / 0.67711045, 1.0, 3e-8);
  EXPECT_NEAR(nylon[1] / 6.67113590, 1.0, 3e-8);
  EXPECT_NEAR(nylon[2] / 13.2357962, 1.0, 3e-8);
}

TEST(TransverseModes, RealParameters) {
  const std::vector<double> rubber = ModeFrequencies(VerificationCase(Material::kRubber, 1.52, 16), kTransverse);
  EXPECT_NEAR(rubber[0] / 1.62251547, 1.0, 3e-8);
  EXPECT_NEAR(rubber[1] / 19.1713335, 1.0, 3e-8);
  EXPECT_NEAR(rubber[2] / 38.1320706, 1.0, 3e-8);
  const std::vector<double> nylon = ModeFrequencies(VerificationCase(Material::kNylon, 16.7, 16), kTransverse);
  EXPECT_NEAR(nylon[0] / 0.67529131, 1.0, 3e-8);
  EXPECT_NEAR(nylon[1] / 7.25283256, 1.0, 3e-8);
  EXPECT_NEAR(nylon[2] / 14.4082363, 1.0, 3e-8);
  const std::vector<double> buoy = ModeFrequencies(ShortNylon(16), kTransverse);
  EXPECT_NEAR(buoy[0] / 2.0947476, 1.0, 1e-7);
}

}  // namespace modes_test
}  // namespace cablefit
