#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace dasr::testing {

/// One malformed-input case: the shipped file with `from` (which must occur exactly once) replaced
/// by `to`, and the substrings its error message must hold.
struct MalformedCase {
  std::string name, from, to;
  std::vector<std::string> expected;
};
inline void PrintTo(const MalformedCase& c, std::ostream* os) { *os << c.name; }

/// `text` with the case's edit applied; a `from` that is missing or not unique fails the test.
inline std::string EditOnce(std::string text, const MalformedCase& c) {
  const std::size_t at = text.find(c.from);
  EXPECT_NE(at, std::string::npos) << c.from;
  EXPECT_EQ(text.find(c.from, at + 1), std::string::npos) << "not unique: " << c.from;
  if (at != std::string::npos) text.replace(at, c.from.size(), c.to);
  return text;
}

/// Expects `load` to throw InputError whose message contains `path` and every one of `expected`
/// (the key, the problem, the value); prints the message so that test logs show what users see.
inline void ExpectInputError(const std::function<void()>& load, const std::string& label, const std::string& path,
                             const std::vector<std::string>& expected) {
  try {
    load();
    ADD_FAILURE() << "accepted malformed input (" << label << ")";
  } catch (const InputError& e) {
    const std::string message = e.what();
    std::cout << "  " << label << ": " << message << "\n";
    EXPECT_NE(message.find(path), std::string::npos) << message;
    for (const std::string& s : expected) EXPECT_NE(message.find(s), std::string::npos) << "'" << s << "' not in: " << message;
  }
}

/// Writes `text` (a malformed file) to `path`, expects `load(path)` to reject it as ExpectInputError
/// says, and removes the file.
inline void ExpectFileRejected(const std::string& path, const std::string& text,
                               const std::function<void(const std::string&)>& load, const MalformedCase& c) {
  std::ofstream(path) << text;
  ExpectInputError([&] { load(path); }, c.name, path, c.expected);
  std::filesystem::remove(path);
}

}  // namespace dasr::testing
