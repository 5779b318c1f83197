// libFuzzer target: the campaign file reader (ParseCampaign: header, dispersions bound to their
// parameters, requirements, retention, early stop, sampling design) on arbitrary text. It parses as
// a built-in campaign, so `scenario = "scenarios/S1.toml"` names the built-in S1.
#include "campaign/campaign.h"
#include "common/input_error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = dasr::fuzz::Text(data, size);
  if (!dasr::fuzz::StaysBuiltin(text, {"scenario"})) return -1;
  try {
    dasr::ParseCampaign(text, "builtin:campaigns/fuzz.toml");
  } catch (const dasr::InputError&) {
    // rejected with a message: the contract; anything else escapes and is a finding
  }
  return 0;
}
