#pragma once

#include <string>

#include "campaign/campaign.h"

namespace dasr {

/// What `dasr run CAMPAIGN --dry-run` prints: the campaign, its design, the input space (d, each
/// input's block of u, law, unit and support) and trial 0's point u with its as-applied values.
/// Runs no trial and writes nothing.
std::string FormatDryRun(const Campaign& campaign);

}  // namespace dasr
