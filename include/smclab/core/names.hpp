#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smclab/core/error.hpp"
#include "smclab/core/suggest.hpp"

namespace smclab::core {

/// One name per value of an enum, after Ceres' types.cc: the table next to the enum is the only
/// place its text lives. NameOf writes a value, ParseName reads one and, for any other text,
/// throws the "must be one of ..." ConfigError listing the table in its order.
template <typename E>
struct NamedValue {
  E value;
  const char* name;
};

template <typename E, std::size_t N>
using NameTable = std::array<NamedValue<E>, N>;

template <typename E, std::size_t N>
constexpr const char* NameOf(const NameTable<E, N>& table, E value) {
  for (const NamedValue<E>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

template <typename E, std::size_t N>
std::optional<E> FindName(const NameTable<E, N>& table, std::string_view name) {
  for (const NamedValue<E>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

/// "a, b, c": the table's names in order, leaving out `except`.
template <typename E, std::size_t N>
std::string JoinNames(const NameTable<E, N>& table, std::initializer_list<E> except = {}) {
  std::string out;
  for (const NamedValue<E>& entry : table) {
    bool skip = false;
    for (E e : except) skip = skip || e == entry.value;
    if (skip) continue;
    out += (out.empty() ? "" : ", ") + std::string(entry.name);
  }
  return out;
}

/// The value named `name`; else ConfigError(key, name, "must be one of <names>").
template <typename E, std::size_t N>
E ParseName(const NameTable<E, N>& table, const std::string& key, const std::string& name) {
  if (const std::optional<E> v = FindName(table, name)) return *v;
  std::vector<std::string> names;
  for (const NamedValue<E>& entry : table) names.push_back(entry.name);
  throw ConfigError(key, name, "must be one of " + JoinNames(table) + DidYouMean(name, names));
}

}  // namespace smclab::core
