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

/// An integer field of a checkpoint as a long: refused (core::InputError naming the field)
/// unless it is a JSON integer in [lo, hi]. nlohmann's get<int>() converts a float or a literal
/// too large for 64 bits (read as a float) with undefined behaviour — found by fuzz_checkpoint
/// ("generation": 1333…532), kept in fuzz/corpus/checkpoint/regression-huge-generation.json.
long CheckpointInteger(const nlohmann::ordered_json& value, const std::string& field,
                       const std::string& path, long lo, long hi);

}  // namespace smclab::exp
