// libFuzzer target: the requirement parser on arbitrary text, as a campaign's requirement and as
// the requirement its early stop proves: the input is the string, quoted into a minimal campaign
// over the built-in S1 (every byte escaped, so the TOML around it stays valid).
#include <cstdio>

#include "campaign/campaign.h"
#include "common/input_error.h"
#include "fuzz_input.h"

namespace {

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", u);
      out += escape;
    } else {
      out += c;  // invalid UTF-8 is the TOML parser's to reject
    }
  }
  return out + "\"";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string requirement = Quoted(dasr::fuzz::Text(data, size));
  const std::string text = "name = \"fuzz\"\nscenario = \"scenarios/S1.toml\"\ntrials = 10\nseed = 1\nrequirements = [" +
                           requirement + "]\n[early_stop]\nrequirement = " + requirement + "\nat_least = 0.5\n";
  try {
    const dasr::Campaign c = dasr::ParseCampaign(text, "builtin:campaigns/fuzz.toml");
    if (c.requirements.size() != 1 || c.early_stop.requirement != 0) __builtin_trap();  // parsed, but not as written
  } catch (const dasr::InputError&) {
    // rejected with a message: the contract; anything else escapes and is a finding
  }
  return 0;
}
