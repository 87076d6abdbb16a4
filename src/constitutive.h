// Constitutive laws for the effective tension Te(e), e = |dr/ds| the stretch
// (model.md §1.1, §5), templated on the scalar so that Jets pass through.
//   law P (paper, default): Te = EA (1 - 1/e)    (Breslin–Goodman with Poisson 1/2)
//   law L (linear):         Te = EA (e - 1)
// Compression (e < 1 gives Te < 0, an ill-posed transverse problem):
//   allow:  Te as above;  zero: EA max(0, eps);
//   smooth: EA delta softplus(eps / delta), exact to exp(-eps/delta) when taut.
// Strain energy W(e) = int_1^e Te de: EA (e - 1 - ln e) (P) or EA (e - 1)^2 / 2 (L), of
// the elastic law without compression handling (the energy tests run taut or with allow).
#pragma once

#include <cmath>

#include "src/case_spec.h"
#include "src/ode.h"

namespace cablefit {

// The law's strain measure eps_T with Te = EA eps_T before compression handling, from the
// stretch e and its reciprocal (which the kernel has already computed for the tangent).
template <typename S>
S LawStrain(const S& e, const S& inverse_e, ConstitutiveLaw law) {
  return law == ConstitutiveLaw::kPaper ? S(1.0) - inverse_e : e - 1.0;
}

// softplus(x) = log(1 + exp(x)), overflow-free for either sign.
template <typename S>
S Softplus(const S& x) {
  using std::exp;
  using std::log;
  if (ValueOf(x) > 0.0) return x + log(1.0 + exp(-x));
  return log(1.0 + exp(x));
}

// Compression handling applied to a strain measure eps (Te = EA eps before handling).
template <typename S>
S CompressionHandled(const S& eps, Compression compression, double delta) {
  switch (compression) {
    case Compression::kAllow:
      return eps;
    case Compression::kZero:
      return ValueOf(eps) > 0.0 ? eps : S(0.0);
    case Compression::kSmooth:
      break;
  }
  // Far above delta the softplus equals its argument to double precision: skip exp/log.
  if (ValueOf(eps) > 40.0 * delta) return eps;
  return delta * Softplus<S>(S(eps * (1.0 / delta)));  // as a Jet divides (src/distributed_loads.h, Tanh)
}

// dTe/de, the axial stiffness that sets the axial wave speed sqrt(K/m) (double only).
inline double AxialStiffness(double e, double EA, ConstitutiveLaw law) {
  return law == ConstitutiveLaw::kPaper ? EA / (e * e) : EA;
}

// Strain energy per unstretched length of the elastic law (without compression handling).
inline double StrainEnergy(double e, double EA, ConstitutiveLaw law) {
  return law == ConstitutiveLaw::kPaper ? EA * (e - 1.0 - std::log(e))
                                        : 0.5 * EA * (e - 1.0) * (e - 1.0);
}

// The stretch at which the law gives effective tension te > 0 (inverse of the elastic law).
// Law P saturates at EA: returns NaN when te >= EA.
inline double StretchForTension(double te, double EA, ConstitutiveLaw law) {
  if (law == ConstitutiveLaw::kPaper) return te < EA ? EA / (EA - te) : kNotGiven;
  return 1.0 + te / EA;
}

}  // namespace cablefit
