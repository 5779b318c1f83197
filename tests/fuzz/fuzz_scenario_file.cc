// libFuzzer target: the scenario file reader (ParseScenario) on arbitrary text. It parses as a
// built-in scenario, so `robot = "../robots/paper.toml"` names the built-in robot.
#include "common/input_error.h"
#include "fuzz_input.h"
#include "scenario/scenario_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = dasr::fuzz::Text(data, size);
  if (!dasr::fuzz::StaysBuiltin(text, {"robot", "plant_robot"})) return -1;
  try {
    dasr::ParseScenario(text, "builtin:campaigns/scenarios/fuzz.toml");
  } catch (const dasr::InputError&) {
    // rejected with a message: the contract; anything else escapes and is a finding
  }
  return 0;
}
