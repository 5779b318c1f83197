// libFuzzer target: the robot file reader (ParseRobot) on arbitrary text.
#include "common/input_error.h"
#include "fuzz_input.h"
#include "robot/robot_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    dasr::ParseRobot(dasr::fuzz::Text(data, size), "builtin:campaigns/robots/fuzz.toml");
  } catch (const dasr::InputError&) {
    // rejected with a message: the contract; anything else escapes and is a finding
  }
  return 0;
}
