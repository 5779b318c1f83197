#pragma once

#include <stdexcept>
#include <string>

namespace dasr {

/// Thrown for anything a user can get wrong in a file or on the command line. The message names
/// the source, the key and the offending value: "robot.toml: base.mass_kg: must be > 0 (got -1)".
/// The command line maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace dasr
