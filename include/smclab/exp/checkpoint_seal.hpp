#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace smclab::exp {

/// Checkpoints are untrusted input: a file can be edited by hand, cut short by a full disk or
/// copied from another run. Each one is sealed with a checksum of its fingerprint and its body,
/// so a stored cost or gene that was changed after smclab wrote it is refused instead of being
/// carried into a result. Not a defence against someone who recomputes the checksum — a
/// checksum, not a signature — but every field is also checked against the run on reading.
///
/// The body as written, with "checksum" (16 hex digits) appended.
std::string SealedJson(nlohmann::ordered_json body, const std::string& fingerprint);

/// Throws core::InputError "checkpoint 'PATH': ..." when `parsed` has no checksum or one that
/// does not match its other fields and `fingerprint`.
void CheckSeal(const nlohmann::ordered_json& parsed, const std::string& fingerprint,
               const std::string& path);

}  // namespace smclab::exp
