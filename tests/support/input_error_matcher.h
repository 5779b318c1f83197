#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace dasr::testing {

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

}  // namespace dasr::testing
