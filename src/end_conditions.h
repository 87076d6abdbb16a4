// The conditions at the two ends of the cable (model.md §1.3):
//   PrescribedEnd (s = lambda, the top; (E2)): r = U(t); the material there moves at
//     V_n = dU/dt - lambda_dot Q_n (the pay-out carries material through the fixed point);
//   AnchorEnd (s = 0): r = r_A, at rest; carries no state;
//   SphereEnd (s = 0; (E3)): Mx A_0 = Te t + (rho Vs - M) g j + kd |u| u, in the weak (SEM)
//     form [(Mx + w0 m) I + w0 m_a n n^T] A_0 = f_s + w0 f_0 with w0 = lambda W_0, the node's
//     share of the cable (model.md §3.2), or in the paper's strong form A_0 = f_s / Mx.
// Templated on the scalar T of the coefficients; the state's scalar S is T or an AutoDiff
// scalar over double (the model's Jacobian).
#pragma once

#include <cmath>
#include <numbers>

#include "src/cable_system.h"
#include "src/distributed_loads.h"
#include "src/spatial_vector.h"

namespace cablefit {

class PrescribedEnd {
 public:
  explicit PrescribedEnd(const TopMotion& motion) : motion_(motion) {}
  template <typename S>
  SpatialVector<S> Position(double t) const {
    return ToSpatial<S>(motion_.Position(t));
  }
  // dU/dt - lambda_dot Q_n, Q_n = dr/ds at the end.
  template <typename S>
  SpatialVector<S> MaterialVelocity(double t, const S& lambda_dot, const SpatialVector<S>& q) const {
    return ToSpatial<S>(motion_.Velocity(t)) - lambda_dot * q;
  }

 private:
  const TopMotion& motion_;
};

struct AnchorEnd {
  Vec2 position;
  template <typename S>
  SpatialVector<S> Position() const {
    return ToSpatial<S>(position);
  }
};

template <typename T>
class SphereEnd {
 public:
  SphereEnd(const CableSystem& sys, const Coefficients<T>& c)
      : sys_(sys),
        virtual_mass_(sys.mass + c.CLm * (sys.rho * sys.volume)),
        drag_(0.5 * c.CD * sys.rho * std::numbers::pi * sys.radius * sys.radius) {}

  // A_0 from the flux Te t at s = 0 (flux), the cable's force density there (cable_force:
  // divergence and distributed loads), the node's kinematics, its share of the cable
  // w0 = lambda W_0 and the cable's normal added mass m_a.
  template <typename S>
  SpatialVector<S> Acceleration(const SpatialVector<S>& flux, const SpatialVector<S>& cable_force,
                                const NodeKinematics<S>& node, const S& share, const S& added_mass) const {
    using std::sqrt;
    const S uu = node.flow.squaredNorm();
    // |u| has an infinite derivative at u = 0 while |u| u does not: branch on the value.
    const S speed = ValueOf(uu) > 0.0 ? S(sqrt(uu)) : S(0.0);
    SpatialVector<S> force = flux + (drag_ * speed) * node.flow;
    force[1] += (sys_.rho * sys_.volume - sys_.mass) * sys_.g;
    // Divisions as products with reciprocals: a Jet divides so (ceres::Jet's operator/),
    // and the double kernel must round as a Jet's value part does.
    if (sys_.options.sphere_node == SphereNode::kStrong) return force * S(1.0 / S(virtual_mass_));
    // (alpha I + beta n n^T) A = r: A = (r - (beta / (alpha + beta)) (r . n) n) / alpha.
    const S alpha = virtual_mass_ + share * sys_.m, beta = share * added_mass;
    const SpatialVector<S> r = force + share * cable_force;
    const S rn = r.dot(node.normal) * (beta * S(1.0 / (alpha + beta)));
    return (r - rn * node.normal) * S(1.0 / alpha);
  }

 private:
  const CableSystem& sys_;
  T virtual_mass_;  // Mx = M + CLm rho Vs
  T drag_;          // kd = CD rho pi R^2 / 2
};

}  // namespace cablefit
