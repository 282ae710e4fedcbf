#pragma once

#include <cstdint>

namespace smclab::core {

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Counter-based uniform number in [0, 1): a pure function of (seed, stream, counter), so a
/// sample does not depend on how many were drawn before it, on the thread that draws it, or on
/// the standard library (std::uniform_real_distribution is implementation-defined).
constexpr double UniformAt(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  const std::uint64_t h = Mix64(Mix64(seed ^ Mix64(stream)) + counter);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace smclab::core
