#pragma once

#include <string>

#include "smclab/core/config.hpp"

namespace smclab::core {

/// One tunable parameter: a named gene bound to a configuration key (or one component of a
/// two-joint key), searched on a linear or a log scale between bounds that must lie inside the
/// parameter's domain.
struct GeneSpec {
  std::string name;   ///< "Kv1", "phi2", "eps", ...
  std::string key;    ///< Configuration key it sets, "controller.Kv".
  int component{-1};  ///< 0 or 1 for a per-joint key, −1 for a scalar key.
  double lo{0.0};     ///< Default lower bound.
  double hi{1.0};     ///< Default upper bound.
  bool log{false};    ///< Search log(x) uniformly (needs lo > 0).
  Range domain;       ///< What the parameter allows, e.g. φ ∈ (0, 1).

  /// x for a unit-space coordinate u ∈ [0, 1].
  double Decode(double u) const;
  /// Inverse of Decode, clamped to [0, 1].
  double Encode(double x) const;
};

}  // namespace smclab::core
