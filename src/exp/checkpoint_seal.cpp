#include "smclab/exp/checkpoint_seal.hpp"

#include <cstdint>
#include <cstdio>

#include "smclab/core/error.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/random.hpp"

namespace smclab::exp {

namespace {

/// Over the compact dump, which a parse and a dump reproduce exactly (shortest round-trip
/// doubles, integers as integers, keys in file order).
std::string Checksum(const nlohmann::ordered_json& body, const std::string& fingerprint) {
  const std::string text = fingerprint + "\n" + core::JsonText(body);
  std::uint64_t h = 0x9E3779B97F4A7C15ULL;
  for (unsigned char c : text) h = core::Mix64(h ^ c);
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

std::string SealedJson(nlohmann::ordered_json body, const std::string& fingerprint) {
  const std::string sum = Checksum(body, fingerprint);
  body["checksum"] = sum;
  return core::JsonText(body, 1) + "\n";
}

void CheckSeal(const nlohmann::ordered_json& parsed, const std::string& fingerprint,
               const std::string& path) {
  if (!parsed.is_object() || !parsed.contains("checksum") || !parsed["checksum"].is_string()) {
    throw core::InputError("checkpoint '" + path +
                           "': no checksum (written by an older smclab, or not by smclab); "
                           "delete it to start afresh");
  }
  nlohmann::ordered_json body = parsed;
  const std::string stored = body["checksum"].get<std::string>();
  body.erase("checksum");
  if (stored != Checksum(body, fingerprint)) {
    throw core::InputError("checkpoint '" + path +
                           "': checksum does not match its content (edited by hand or damaged); "
                           "delete it to start afresh");
  }
}

long CheckpointInteger(const nlohmann::ordered_json& value, const std::string& field,
                       const std::string& path, long lo, long hi) {
  const auto refuse = [&] {
    throw core::InputError("checkpoint '" + path + "': field '" + field + "' is " + value.dump() +
                           " (an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                           "] allowed)");
  };
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi)) refuse();
    return static_cast<long>(u);
  }
  if (!value.is_number_integer()) refuse();
  const auto x = value.get<std::int64_t>();
  if (x < lo || x > hi) refuse();
  return static_cast<long>(x);
}

}  // namespace smclab::exp
