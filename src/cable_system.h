// The physical parameters of one cable system, derived from a CaseSpec (model.md §0):
//   a = pi d0^2 / 4 (unstretched area), m = mass per unstretched length (printed, or the
//   saturated-braid mass m_dry + rho (a - m_dry / rho_fibre), model.md §8),
//   Vs = 4/3 pi R^3, Mx = M + CLm rho Vs, Ws = (M - rho Vs) g, w = (m - rho a) g,
//   kd = CD rho pi R^2 / 2, m_a = Cm rho a.
// The coefficients that may be fitted (EA, Cn, Ct, Cm, CD, CLm, the seabed's friction) are
// Coefficients<T>;
// everything else is double data.
#pragma once

#include <algorithm>
#include <cassert>
#include <string>
#include <utility>
#include <vector>

#include "src/case_spec.h"
#include "src/schedules.h"

namespace cablefit {

// How many coefficients a fit may free: the members of Coefficients<T>, in their order
// (fit/coefficient_table.h names them).
inline constexpr int kNumCoefficients = 7;

template <typename T>
struct Coefficients {
  T EA;   // axial stiffness, N
  T Cn;   // cable normal drag
  T Ct;   // cable tangential drag, surface-area convention
  T Cm;   // cable normal added mass
  T CD;   // sphere drag
  T CLm;  // sphere added mass
  // Coulomb friction of the cable on the seabed, mu (mooring.md §4); 0 without one, and
  // so by default: the six of a case without a floor need not name it.
  T friction = T(0.0);

  // The k-th, 0 <= k < kNumCoefficients, in the order above.
  T& operator[](int k) { return const_cast<T&>(std::as_const(*this)[k]); }
  const T& operator[](int k) const {
    assert(k >= 0 && k < kNumCoefficients);
    switch (k) {
      case 0: return EA;
      case 1: return Cn;
      case 2: return Ct;
      case 3: return Cm;
      case 4: return CD;
      case 5: return CLm;
      default: return friction;
    }
  }

  template <typename S>
  Coefficients<S> Cast() const {
    return {S(EA), S(Cn), S(Ct), S(Cm), S(CD), S(CLm), S(friction)};
  }
};

struct CableSystem {
  // Water.
  double rho = 1000.0, g = 9.81;
  Vec2 current = {0.0, 0.0};
  // Cable: d0 the (hydrodynamic) diameter, a = pi d0^2 / 4, m per unstretched length; the
  // displaced area A_b (buoyancy), Cm's reference area and the thinning (mooring.md §3;
  // both areas are a unless the case file says otherwise).
  double d0 = 0.0, a = 0.0, m = 0.0;
  double a_displaced = 0.0, a_added_mass = 0.0;
  Thinning thinning = Thinning::kPoisson;
  // The still-water level, where the line may leave the water (mooring.md §5).
  bool has_surface = false;
  double surface_y = 0.0;
  // The floor, per unit unstretched length (mooring.md §4, src/distributed_loads.h).
  struct Seabed {
    bool present = false;
    double y = 0.0;
    double stiffness = 0.0;  // k_b d0, N/m per m
    double damping = 0.0;    // c, N s/m per m (its friction mu is Coefficients::friction)
    double friction_velocity = 0.01;  // v_c, m/s
    double smoothing = 0.0;  // eps, m
  } seabed;
  // The s = 0 end: a sphere, or an anchor (no mass, volume or drag).
  EndKind end0 = EndKind::kSphere;
  double radius = 0.0, volume = 0.0, mass = 0.0;
  Vec2 anchor = {0.0, 0.0};
  // Options.
  ModelOptions options;
  double smooth_delta = 0.0;  // resolved smooth_strain_scale
  LengthReference speed_reference = LengthReference::kUnstretched;
  // The coefficients given in the case file (the start of any fit).
  Coefficients<double> coefficients;
  // Prescribed motion.
  WinchSchedule winch{WinchSpec{}};
  TopMotion top{TopMotionSpec{}};

  double SphereWetWeight() const { return (mass - rho * volume) * g; }   // Ws
  double CableWetWeight() const { return (m - rho * a_displaced) * g; }  // w, per length
  // The wall tension from the effective one at a node at height y and stretch e:
  // Tw = Te - p A, p = rho g (y_w - y) the pressure at the node (0 in air), A the
  // cross-section (a / e thinning, A_b for a constant one; model.md §1.1, §3 "Outputs").
  double WallTension(double te, double y, double e) const {
    const bool thin = thinning == Thinning::kPoisson;
    // The surface at y = 0 (model.md §0), in the order of operations it always had.
    if (!has_surface) return thin ? te + rho * g * a_displaced * y / e : te + rho * g * a_displaced * y;
    return te - rho * g * std::max(surface_y - y, 0.0) * (thin ? a_displaced / e : a_displaced);
  }
};

// Derives the system from a validated case. Throws InputError (naming the keys) where the
// case is physically inconsistent: e.g. a winch schedule that reels in all the cable
// before numerics.duration_s, or law P asked to carry a tension above EA.
CableSystem MakeCableSystem(const CaseSpec& spec);

// The case file's coefficients, in the order of Coefficients<T>; those of an end without a
// sphere and of a line without a floor are 0.
Coefficients<double> CaseCoefficients(const CaseSpec& spec);

// Where the case keeps the k-th coefficient (cable.EA_N, ..., seabed.friction).
double* CaseCoefficientField(CaseSpec* spec, int k);

}  // namespace cablefit
