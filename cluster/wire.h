#pragma once

#include <map>
#include <string>
#include <vector>

#include "campaign/trial_pipeline.h"

namespace dasr::cluster {

/// Finished trials as the bytes of one MPI message, and back. Doubles travel as their bit patterns,
/// so a row written by rank 0 is bit-identical to the row the computing rank produced. Decoding
/// throws std::runtime_error for a truncated or malformed message.
std::string EncodeBatch(const std::vector<TrialOutput>& outputs);
std::vector<TrialOutput> DecodeBatch(const std::string& bytes);

/// Named texts (source -> file text) as bytes, and back.
std::string EncodeTexts(const std::map<std::string, std::string>& texts);
std::map<std::string, std::string> DecodeTexts(const std::string& bytes);

}  // namespace dasr::cluster
