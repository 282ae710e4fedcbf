#include "smclab/control/rbf_network.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"

namespace smclab::control {

RbfNetwork::RbfNetwork(const CentreMatrix& centres, const NeuronVector& widths)
    : centres_(centres), widths_(widths) {
  const int n = static_cast<int>(widths.size());
  if (n < 1 || n > kMaxNeurons || centres.cols() != n || centres.rows() % 5 != 0 ||
      centres.rows() < 5) {
    throw core::ConfigError("controller.neurons", std::to_string(n),
                            "must be an integer in [1, " + std::to_string(kMaxNeurons) +
                                "], with one centre and width per neuron");
  }
  inv_width_sq_.resize(n);
  for (int i = 0; i < n; ++i) {
    if (!(widths[i] > 0.0) || !std::isfinite(widths[i])) {
      throw core::ConfigError("controller.width", core::ShortestNumber(widths[i]),
                              "every RBF width sigma_i must be a finite number > 0");
    }
    inv_width_sq_[i] = 1.0 / (widths[i] * widths[i]);
  }
}

RbfNetwork RbfNetwork::Uniform(int neurons, double spread, double width, int joints) {
  if (neurons < 1 || neurons > kMaxNeurons) {
    throw core::ConfigError("controller.neurons", std::to_string(neurons),
                            "must be an integer in [1, " + std::to_string(kMaxNeurons) + "]");
  }
  return FromLevels(UniformLevels(neurons, spread), {width}, joints);
}

std::vector<double> RbfNetwork::UniformLevels(int neurons, double spread) {
  std::vector<double> levels(std::max(neurons, 0), 0.0);
  for (int i = 0; i < neurons && neurons > 1; ++i) {
    levels[i] = spread * (-1.0 + 2.0 * i / (neurons - 1));
  }
  return levels;
}

RbfNetwork RbfNetwork::FromLevels(const std::vector<double>& levels,
                                  const std::vector<double>& widths, int joints) {
  const int n = static_cast<int>(levels.size());
  if (n < 1 || n > kMaxNeurons) {
    throw core::ConfigError("controller.centres", std::to_string(n) + " levels",
                            "must give 1 to " + std::to_string(kMaxNeurons) + " levels");
  }
  if (widths.size() != 1 && static_cast<int>(widths.size()) != n) {
    throw core::ConfigError("controller.widths", std::to_string(widths.size()) + " values",
                            "must give one width or one per neuron (" + std::to_string(n) + ")");
  }
  CentreMatrix c(5 * joints, n);
  NeuronVector w(n);
  for (int i = 0; i < n; ++i) {
    c.col(i).setConstant(levels[i]);
    w[i] = widths.size() == 1 ? widths[0] : widths[i];
  }
  return RbfNetwork(c, w);
}

NeuronVector RbfNetwork::Eval(const Vec10& X) const {
  const int n = size();
  NeuronVector phi(n);
  for (int i = 0; i < n; ++i) {
    const double d2 = (X - centres_.block<10, 1>(0, i)).squaredNorm();
    phi[i] = std::exp(-d2 * inv_width_sq_[i]);  // (15)
  }
  return phi;
}

NeuronVector RbfNetwork::Eval(const VecX& X) const {
  const int n = size();
  NeuronVector phi(n);
  if (inputs() == 10) return Eval(Vec10(X));
  for (int i = 0; i < n; ++i) {
    phi[i] = std::exp(-(X - centres_.col(i)).squaredNorm() * inv_width_sq_[i]);  // (15)
  }
  return phi;
}

}  // namespace smclab::control
