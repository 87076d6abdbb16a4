// Vectors in the plane of the cable: fixed-size Eigen vectors of the kernel's scalar, so
// that the per-node physics (src/distributed_loads.h, src/end_conditions.h) is written
// once for any dimension. The model is 2-D (x horizontal, y up); a 3-D model would set
// kSpatialDim = 3 and give the normal plane two directions.
#pragma once

#include <Eigen/Core>
#include <array>

namespace cablefit {

inline constexpr int kSpatialDim = 2;

template <typename S>
using SpatialVector = Eigen::Matrix<S, kSpatialDim, 1>;

// A double point of the case's data (std::array, as in src/case_spec.h) on scalar S.
template <typename S>
SpatialVector<S> ToSpatial(const std::array<double, kSpatialDim>& p) {
  return SpatialVector<S>(S(p[0]), S(p[1]));
}

}  // namespace cablefit
