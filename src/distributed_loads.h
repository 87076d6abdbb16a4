// The distributed loads on the cable at one node, per unit unstretched length (model.md
// §1.3, (E1) without the tension term), as a list of terms:
//   f = (rho a - m) g j                                     WeightAndBuoyancy
//     + Cn rho sqrt(a e / pi) |u_n| u_n n                   NormalDrag
//     + Ct rho sqrt(pi a e) |u_t| u_t t                     TangentialDrag
//     - m_a (dt/dt . n) u_t n                               AddedMassRotation
// where u = C - r_t is the flow relative to the node (the current C, uniform and steady:
// dC/dt = 0) and u_n = u . n, u_t = u . t. The added mass's inertia, m_a on the normal
// acceleration, belongs to the node's mass matrix (the kernel, src/cable_model_impl.h), not
// to the loads. A new load (seabed contact, emergence) is one more struct with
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
#include "src/spatial_vector.h"

namespace cablefit {

// What a load may depend on at one node: its kinematics and the flow around it.
template <typename S>
struct NodeKinematics {
  SpatialVector<S> position, velocity;
  SpatialVector<S> tangent, normal;  // unit tangent t and normal n = (t_y, -t_x)
  S stretch, sqrt_stretch;           // e, sqrt(e) (both drags scale with it)
  S tangent_rate_normal;             // (dt/dt) . n (the rotation of the tangent)
  SpatialVector<S> flow;             // u = C - r_t
  S flow_normal, flow_tangential;    // u . n, u . t
};

// The submerged weight of the cable per unstretched length, (rho a - m) g upward.
struct WeightAndBuoyancy {
  double per_length;  // (rho a - m) g, N/m
  template <typename S>
  void Add(const NodeKinematics<S>&, SpatialVector<S>* force) const {
    (*force)[1] += per_length;
  }
};

// Morison normal drag on the stretched diameter: Cn rho sqrt(a e / pi) |u_n| u_n n.
template <typename T>
struct NormalDrag {
  T scale;  // Cn rho sqrt(a / pi)
  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    using std::abs;
    const S magnitude = scale * k.sqrt_stretch * abs(k.flow_normal) * k.flow_normal;
    *force += magnitude * k.normal;
  }
};

// Skin friction on the stretched surface: Ct rho sqrt(pi a e) |u_t| u_t t.
template <typename T>
struct TangentialDrag {
  T scale;  // Ct rho sqrt(pi a)
  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    using std::abs;
    const S magnitude = scale * k.sqrt_stretch * abs(k.flow_tangential) * k.flow_tangential;
    *force += magnitude * k.tangent;
  }
};

// The added-mass force of the rotating tangent, -m_a ((dt/dt) . n) u_t n (model.md §1.3;
// ModelOptions::rotation_term switches it off, as the paper's printed equations omit it).
template <typename T>
struct AddedMassRotation {
  T added_mass;  // m_a = Cm rho a
  bool enabled;
  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    if (!enabled) return;
    const S magnitude = -(added_mass * k.tangent_rate_normal * k.flow_tangential);
    *force += magnitude * k.normal;
  }
};

// The list of terms, summed in order.
template <typename T>
class DistributedLoads {
 public:
  DistributedLoads(const CableSystem& sys, const Coefficients<T>& c)
      : terms_(WeightAndBuoyancy{(sys.rho * sys.a - sys.m) * sys.g},
               NormalDrag<T>{c.Cn * (sys.rho * std::sqrt(sys.a / std::numbers::pi))},
               TangentialDrag<T>{c.Ct * (sys.rho * std::sqrt(std::numbers::pi * sys.a))},
               AddedMassRotation<T>{c.Cm * (sys.rho * sys.a), sys.options.rotation_term}) {}

  template <typename S>
  void Add(const NodeKinematics<S>& k, SpatialVector<S>* force) const {
    std::apply([&](const auto&... term) { (term.Add(k, force), ...); }, terms_);
  }

 private:
  std::tuple<WeightAndBuoyancy, NormalDrag<T>, TangentialDrag<T>, AddedMassRotation<T>> terms_;
};

}  // namespace cablefit
