#pragma once

#include <Eigen/Core>

namespace smclab {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

/// Input vector of the RBF network, X = [q̈_d, ė, q̇_d, e, q_d] ∈ R¹⁰ (paper, after (23)).
using Vec10 = Eigen::Matrix<double, 10, 1>;

}  // namespace smclab
