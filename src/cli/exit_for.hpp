#pragma once
// What every command does with what its work throws: one line on stderr and the exit code
// (docs/reliability.md). Call ExitForCurrentException from inside a catch block.

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "request_args.hpp"
#include "signals.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"

namespace smclab::cli {

/// Bad input (ConfigError, InputError, FieldError worded as the option in `fields`, any
/// std::invalid_argument) → 2; stopped by a signal (core::Interrupted) → 128 + the signal; an
/// output that could not be written → 4; anything else → 1, an internal error.
inline int ExitForCurrentException(const std::string& command,
                                   const std::vector<core::FieldInfo>& fields = {}) {
  try {
    throw;
  } catch (const core::FieldError& e) {
    std::cerr << "smclab " << command << ": error: " << OptionWords(e, fields) << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "smclab " << command << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const core::Interrupted& e) {
    std::cerr << "smclab " << command << ": " << StopSignalName() << ": " << e.what() << "\n";
    return InterruptedExitCode();
  } catch (const core::WriteError& e) {
    std::cerr << "smclab " << command << ": error: " << e.what() << "\n";
    return kExitWriteFailed;
  } catch (const std::exception& e) {
    std::cerr << "smclab " << command << ": error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace smclab::cli
