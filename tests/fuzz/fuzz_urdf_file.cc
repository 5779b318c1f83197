// libFuzzer target: the URDF robot reader (ParseUrdfRobot, urdfdom underneath) on arbitrary text,
// with the shipped paper robot's sidecar.
#include "common/builtin_files.h"
#include "common/input_error.h"
#include "fuzz_input.h"
#include "robot/urdf_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string sidecar = dasr::ReadSource("builtin:campaigns/robots/paper.dasr.toml");
  try {
    dasr::ParseUrdfRobot(dasr::fuzz::Text(data, size), sidecar, "fuzz.urdf", "fuzz.dasr.toml");
  } catch (const dasr::InputError&) {
    // rejected with a message: the contract; anything else escapes and is a finding
  }
  return 0;
}
