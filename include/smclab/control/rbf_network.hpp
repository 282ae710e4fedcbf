#pragma once

#include <Eigen/Core>
#include <vector>

#include "smclab/core/types.hpp"

namespace smclab::control {

/// Largest neuron count. Vectors of neuron values live on the stack with this capacity, so the
/// right-hand side never allocates.
inline constexpr int kMaxNeurons = 64;

using NeuronVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNeurons, 1>;
using CentreMatrix = Eigen::Matrix<double, 10, Eigen::Dynamic, 0, 10, kMaxNeurons>;

/// Gaussian radial-basis network, paper (13)–(15): φ_i(X) = exp(−‖X − c_i‖² / σ_i²),
/// X = [q̈_d, ė, q̇_d, e, q_d] ∈ R¹⁰. The output Ŵᵀφ(X) needs the weights, which are ODE states
/// and so are not held here. Immutable.
class RbfNetwork {
 public:
  /// Centres as columns (10 × n) and widths σ_i > 0 (n). Throws core::ConfigError when n is out
  /// of [1, kMaxNeurons] or a width is not > 0.
  RbfNetwork(const CentreMatrix& centres, const NeuronVector& widths);

  /// The layout of Liu's RBF examples: neuron i has the same level in every input,
  /// c_i = l_i·1 with l_i evenly spaced on [−spread, spread] (l = 0 for one neuron), σ_i = width.
  static RbfNetwork Uniform(int neurons, double spread, double width);
  /// The levels of Uniform(): l_i = spread·(−1 + 2i/(n−1)), or {0} for n = 1.
  static std::vector<double> UniformLevels(int neurons, double spread);
  /// Per-neuron levels c_i = l_i·1 and widths σ_i (one width, or one per neuron).
  static RbfNetwork FromLevels(const std::vector<double>& levels,
                               const std::vector<double>& widths);

  int size() const { return static_cast<int>(widths_.size()); }
  const CentreMatrix& centres() const { return centres_; }
  const NeuronVector& widths() const { return widths_; }

  /// φ(X), (14)–(15).
  NeuronVector Eval(const Vec10& X) const;

 private:
  CentreMatrix centres_;
  NeuronVector widths_;
  NeuronVector inv_width_sq_;  // 1/σ_i²
};

}  // namespace smclab::control
