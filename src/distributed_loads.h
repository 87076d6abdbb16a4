// The distributed loads on the cable at one node, per unit unstretched length (model.md
// §1.3, (E1) without the tension term; mooring.md §3-5), as a list of terms:
//   f = (rho A_b phi - m) g j                                  WeightAndBuoyancy
//     + phi Cn rho (d0/2) s_d |u_n| u_n n                      NormalDrag
//     + phi Ct rho (pi d0/2) s_d |u_t| u_t t                   TangentialDrag
//     - phi m_a s_m (dt/dt . n) u_t n                          AddedMassRotation
//     + (k delta_+ - c v_y [delta > 0]) j
//       - mu k delta_+ tanh(v_x / v_c) i                       SeabedContact
// where u = C - r_t is the flow relative to the node (the current C, uniform and steady:
// dC/dt = 0), u_n = u . n, u_t = u . t; phi(y) the submerged fraction (1 without a water
// surface); s_d, s_m how the drag's diameter and the added mass per length follow the
// stretch e (sqrt(e) and 1 for a volume-conserving cable, d = d0 e^-1/2; e and e for a
// constant diameter); delta = y_b - y the penetration of the floor, delta_+ and the
// indicator smoothed (C1) over eps so that Newton and the Jets see a smooth force.
// With phi = s_m = 1, s_d = sqrt(e) and no floor this is model.md's (E1) exactly (the
// factors of 1 are exact in floating point). The added mass's inertia, m_a phi s_m on the
// normal acceleration, belongs to the node's mass matrix (the kernel,
// src/cable_model_impl.h), not to the loads. A new load is one more struct with
// Add(node, &force), listed in DistributedLoads.
//
// Templated on the scalar T of the coefficients and S of the state (T, or an AutoDiff
// scalar over double for the model's Jacobian); vectors are fixed-size Eigen vectors of
// the spatial dimension (src/spatial_vector.h).
#pragma once

#include <cmath>
#include <numbers>
#include <tuple>

#include "src/cable_system.h"
#include "src/ode.h"
#include "src/spatial_vector.h"

namespace cablefit {

// What a load may depend on at one node: its kinematics and the flow around it.
template <typename S>
struct NodeKinematics {
  SpatialVector<S> position, velocity;
  SpatialVector<S> tangent, normal;  // unit tangent t and normal n = (t_y, -t_x)
  S stretch, sqrt_stretch;           // e, sqrt(e)
  // plain: a thinning cable, wholly submerged, no floor (every case before the mooring line): phi = 1,
  // s_d = sqrt(e), s_m = 1, and the three below are not set. The terms then do the
  // arithmetic they always did, without copies or products by exact 1s.
  bool plain = true;
  S submerged;                       // phi(y)
  S drag_factor;                     // s_d phi: sqrt(e) phi (thinning), e phi (constant diameter)
  S added_mass_factor;               // s_m phi: phi (thinning), e phi (constant diameter)
  const S& DragFactor() const { return plain ? sqrt_stretch : drag_factor; }
  S tangent_rate_normal;             // (dt/dt) . n (the rotation of the tangent)
  SpatialVector<S> flow;             // u = C - r_t
  S flow_normal, flow_tangential;    // u . n, u . t
};

// The submerged fraction phi of a node at height y (mooring.md §5): 1 without a surface;
// across one, a C1 smoothstep from 1 at y_w - b/2 to 0 at y_w + b/2. b is the height of
// the node's share of the line, b^2 = d0^2 + (l e t_y)^2 with l = lambda W_j its
// unstretched length: the share's own submerged fraction, to first order, where the
// share is longer than the diameter. Smoothing over the diameter alone (mooring.md's
// suggestion) samples a load that jumps at the surface at the nodes; over the share, the
// Lindahl fairlead's static tension is within 3e-4 N of the continuum at K = 24 and 48
// (p = 4) instead of 3e-2 and 2e-3 N (docs/mooring.md, "Statics").
template <typename S>
S SubmergedFraction(const CableSystem& sys, const S& y, const S& band) {
  if (!sys.has_surface) return S(1.0);
  const S lo = sys.surface_y - 0.5 * band;
  if (ValueOf(y) <= ValueOf(lo)) return S(1.0);
  if (ValueOf(y) >= ValueOf(lo + band)) return S(0.0);
  const S u = (y - lo) * S(1.0 / band);  // products with reciprocals: see Tanh
  return 1.0 - u * u * (3.0 - 2.0 * u);
}

// The weight in water per unstretched length, (rho A_b phi - m) g upward.
struct WeightAndBuoyancy {
  double weight;      // m g, N/m
  double buoyancy;    // rho A_b g, N/m
  double wet_weight;  // (rho A_b - m) g: the plain nodes' sum, once, as it always was
  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    if (k.plain) {
      (*force)[1] += wet_weight;
    } else {
      (*force)[1] += buoyancy * k.submerged - weight;
    }
  }
};

// Morison normal drag: phi Cn rho (d0/2) s_d |u_n| u_n n.
template <typename T>
struct NormalDrag {
  T scale;  // Cn rho d0 / 2
  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    using std::abs;
    const S magnitude = scale * k.DragFactor() * abs(k.flow_normal) * k.flow_normal;
    *force += magnitude * k.normal;
  }
};

// Skin friction on the wetted surface: phi Ct rho (pi d0/2) s_d |u_t| u_t t.
template <typename T>
struct TangentialDrag {
  T scale;  // Ct rho pi d0 / 2
  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    using std::abs;
    const S magnitude = scale * k.DragFactor() * abs(k.flow_tangential) * k.flow_tangential;
    *force += magnitude * k.tangent;
  }
};

// The added-mass force of the rotating tangent, -phi m_a s_m ((dt/dt) . n) u_t n (model.md
// §1.3; ModelOptions::rotation_term switches it off, as the paper's printed equations omit it).
template <typename T>
struct AddedMassRotation {
  T added_mass;  // m_a = Cm rho A_m
  bool enabled;
  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    if (!enabled) return;
    S magnitude = -(added_mass * k.tangent_rate_normal * k.flow_tangential);
    if (!k.plain) magnitude *= k.added_mass_factor;
    *force += magnitude * k.normal;
  }
};

// The floor y = y_b (mooring.md §4): a spring-damper on the penetration delta = y_b - y and
// regularised Coulomb friction on the spring's force. delta_+ is C1-smoothed over eps,
// (delta + eps)^2 / (4 eps) on |delta| < eps, and the damper's indicator is its derivative,
// so the force and its Jacobian are continuous. At rest the friction vanishes (statics are
// frictionless); it acts on the spring's force only, so a damper that pulls a rising node
// never turns it into a push along the motion.
// tanh(x) = sign(x) (1 - e) / (1 + e), e = exp(-2 |x|): one exp where glibc's tanh costs
// an expm1 and more (6.5% of the Lindahl run). Its absolute error, ~1e-16, is round-off
// in the friction force; the same arithmetic on every scalar, so a Jet's value part is
// the double result bit for bit (and its derivative 4 e / (1 + e)^2 = 1 - tanh^2). As in
// the whole kernel, a division is a product with a reciprocal: ceres::Jet divides so, and
// a double quotient would round differently from a Jet's value part.
template <typename S>
S Tanh(const S& x) {
  using std::abs;
  using std::exp;
  const S e = exp(-2.0 * abs(x));
  const S magnitude = (1.0 - e) * S(1.0 / (1.0 + e));
  return ValueOf(x) < 0.0 ? S(-magnitude) : magnitude;
}

template <typename T>
struct SeabedContact {
  static constexpr bool kMooringOnly = true;  // not in a plain node's list (below)
  CableSystem::Seabed bed;
  T friction;  // mu, a coefficient a fit may free
  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    if (!bed.present) return;
    const S delta = bed.y - k.position[1];
    const double eps = bed.smoothing;
    if (!(ValueOf(delta) > -eps)) return;  // clear of the floor
    S penetration, contact;
    if (ValueOf(delta) >= eps) {
      penetration = delta;
      contact = S(1.0);
    } else {
      const S u = delta + eps;
      penetration = u * u * (1.0 / (4.0 * eps));
      contact = u * (1.0 / (2.0 * eps));
    }
    const S spring = bed.stiffness * penetration;
    (*force)[1] += spring - bed.damping * contact * k.velocity[1];
    // Also at mu = 0, where a fit that frees mu needs its derivative (the force is then
    // exactly unchanged: x - 0 = x).
    (*force)[0] -= friction * spring * Tanh(S(k.velocity[0] * (1.0 / bed.friction_velocity)));
  }
  // The contact's potential energy per unit length, int pen(delta) d delta (energy checks).
  double Energy(double y) const {
    if (!bed.present) return 0.0;
    const double delta = bed.y - y, eps = bed.smoothing;
    if (delta <= -eps) return 0.0;
    if (delta < eps) return bed.stiffness * (delta + eps) * (delta + eps) * (delta + eps) / (12.0 * eps);
    return bed.stiffness * (2.0 * eps * eps / 3.0 + 0.5 * (delta * delta - eps * eps));
  }
};

// The list of terms, summed in order.
template <typename T>
class DistributedLoads {
 public:
  DistributedLoads(const CableSystem& sys, const Coefficients<T>& c)
      : terms_(WeightAndBuoyancy{sys.m * sys.g, sys.rho * sys.a_displaced * sys.g,
                                 (sys.rho * sys.a_displaced - sys.m) * sys.g},
               NormalDrag<T>{c.Cn * (sys.rho * std::sqrt(sys.a / std::numbers::pi))},
               TangentialDrag<T>{c.Ct * (sys.rho * std::sqrt(std::numbers::pi * sys.a))},
               AddedMassRotation<T>{c.Cm * (sys.rho * sys.a_added_mass), sys.options.rotation_term},
               SeabedContact<T>{sys.seabed, c.friction}) {}

  // A plain node (a thinning line, wholly submerged, no floor: NodeKinematics::plain) skips
  // the terms marked kMooringOnly at compile time, so that their presence costs the cases
  // without them nothing (callgrind: the seabed's test alone was 2.5% of the double kernel).
  template <bool kPlain, typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    std::apply([&](const auto&... term) { (AddTerm<kPlain>(term, k, force), ...); }, terms_);
  }

 private:
  template <bool kPlain, typename Term, typename S>
  static void AddTerm(const Term& term, const NodeKinematics<S>& k, SpatialVector<S>* force) {
    if constexpr (requires { Term::kMooringOnly; }) {
      if constexpr (kPlain) return;
    }
    term.Add(k, force);
  }
  std::tuple<WeightAndBuoyancy, NormalDrag<T>, TangentialDrag<T>, AddedMassRotation<T>, SeabedContact<T>> terms_;
};

}  // namespace cablefit
