#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dasr {

/// What MergeShards did.
struct MergeSummary {
  std::string path;                  ///< OUT/campaign.sqlite
  std::vector<std::int64_t> added;   ///< rows each shard added, in the order given
  std::int64_t recorded = 0;         ///< rows the merged ledger holds
  std::int64_t trials = 0;           ///< the campaign's trial count
};

/// Joins the ledgers of shards of one campaign (dasr run --shard i/n) into OUT/campaign.sqlite, with
/// OUT's own rows if it has a ledger already. Built in OUT/.merging (as its only writer: OUT's
/// FolderLock) and renamed into place only when every shard has merged, so a shard that is refused
/// (another campaign, disagreeing rows: InputError) leaves OUT as it was.
MergeSummary MergeShards(const std::string& out, const std::vector<std::string>& shards);

}  // namespace dasr
