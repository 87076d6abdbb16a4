// Verification cases of model.md §6 built in code (no case file), shared by the tests.
// Common: g = 9.81, rho = 1000, sphere R = 0.0254 m with M - rho Vs = 0.4454 kg,
// CLm = CD = 0.5; rubber m = 0.0137 kg/m, a = 1.28189547e-5 m^2, EA = 9 N, Ct = 0;
// nylon m = 1.18e-3 kg/m, a = 1.76714587e-6 m^2, EA = 1000 N, Ct = 0.01; Cn 1.35, Cm 1.
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "src/case_spec.h"
#include "src/collocation.h"

namespace cablefit::testing {

enum class Material { kRubber, kNylon };

inline double SphereVolume(double radius) { return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius; }
inline double DiameterForArea(double a) { return std::sqrt(4.0 * a / std::numbers::pi); }

inline CaseSpec VerificationCase(Material material, double lambda, int nodes) {
  CaseSpec c;
  c.name = material == Material::kRubber ? "rubber" : "nylon";
  const bool rubber = material == Material::kRubber;
  c.cable.diameter_m = DiameterForArea(rubber ? 1.28189547e-5 : 1.76714587e-6);
  c.cable.mass_per_length_kg_m = rubber ? 0.0137 : 1.18e-3;
  c.cable.EA_N = rubber ? 9.0 : 1000.0;
  c.cable.Cn = 1.35;
  c.cable.Ct = rubber ? 0.0 : 0.01;
  c.cable.Cm = 1.0;
  c.sphere.diameter_m = 0.0508;
  c.sphere.mass_kg = 0.4454 + 1000.0 * SphereVolume(0.0254);
  c.sphere.CD = 0.5;
  c.sphere.CLm = 0.5;
  c.winch.initial_length_m = lambda;
  c.winch.kind = WinchKind::kFixed;
  c.top.position_m = {0.0, 0.0};
  c.initial.kind = InitialKind::kStatic;
  c.model.compression = Compression::kAllow;  // the pure law of the reference formulas
  c.numerics.nodes = nodes;
  c.numerics.duration_s = 5.0;
  c.output.sample_interval_s = 0.01;
  return c;
}

// model.md §6(b), case B: lambda = 10 m, m = 0.1 kg/m, a = 2e-5 m^2, EA = 500 N,
// R = 0.1 m, M - rho Vs = 0.5 kg, uniform current C = (1, 0) m/s, Cn = Ct = 0.
inline CaseSpec CaseB(int nodes, ConstitutiveLaw law) {
  CaseSpec c = VerificationCase(Material::kRubber, 10.0, nodes);
  c.cable.diameter_m = DiameterForArea(2e-5);
  c.cable.mass_per_length_kg_m = 0.1;
  c.cable.EA_N = 500.0;
  c.cable.Cn = 0.0;
  c.cable.Ct = 0.0;
  c.sphere.diameter_m = 0.2;
  c.sphere.mass_kg = 0.5 + 1000.0 * SphereVolume(0.1);
  c.water.current_m_s = {1.0, 0.0};
  c.model.law = law;
  return c;
}

// Barycentric Lagrange interpolation of nodal values f at sigma (exact for degree <= n).
inline double Interpolate(const Collocation& col, const double* f, int stride, double sigma) {
  const int n = col.n;
  double num = 0, den = 0;
  for (int j = 0; j <= n; ++j) {
    if (sigma == col.sigma[j]) return f[j * stride];
    double b = 1.0;
    for (int k = 0; k <= n; ++k)
      if (k != j) b /= (col.sigma[j] - col.sigma[k]);
    num += b / (sigma - col.sigma[j]) * f[j * stride];
    den += b / (sigma - col.sigma[j]);
  }
  return num / den;
}

inline std::string DataPath(const std::string& relative) { return std::string(CABLEFIT_SOURCE_DIR) + "/" + relative; }

}  // namespace cablefit::testing
