#pragma once

// What the fuzz targets share: the input as text, and the one filter on it.

#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>

namespace dasr::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

/// False when the text, as TOML, names a file by absolute path under one of `keys` (a robot or
/// scenario file): the reader would open it from the disk, and /dev/zero or /dev/stdin would read
/// forever. Relative names resolve against the built-in source the targets parse as, so they stay
/// among the built-in files and the fuzzing is hermetic. Such inputs are left out of the corpus.
inline bool StaysBuiltin(const std::string& text, std::initializer_list<const char*> keys) {
  toml::table parsed;  // Debian's toml++ is built with exceptions: parse throws on bad TOML
  try {
    parsed = toml::parse(text);
  } catch (const toml::parse_error&) {
    return true;  // the reader rejects it before opening anything
  }
  for (const char* key : keys) {
    const std::optional<std::string> name = parsed[key].value<std::string>();
    if (name && !name->empty() && name->front() == '/') return false;
  }
  return true;
}

}  // namespace dasr::fuzz
