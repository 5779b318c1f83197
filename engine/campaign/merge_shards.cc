#include "campaign/merge_shards.h"

#include <SQLiteCpp/SQLiteCpp.h>

#include <filesystem>

#include "campaign/campaign.h"
#include "campaign/folder_lock.h"
#include "campaign/ledger.h"
#include "common/input_error.h"

namespace dasr {

namespace fs = std::filesystem;

MergeSummary MergeShards(const std::string& out, const std::vector<std::string>& shards) {
  if (shards.empty()) throw InputError("dasr merge: no shard folders given");
  const bool created = !fs::exists(out);
  const FolderLock lock(out, "merge");
  const fs::path target = fs::path(out) / Ledger::kFileName, building = fs::path(out) / ".merging";
  std::error_code ec;
  fs::remove_all(building, ec);  // left by a merge that was killed
  MergeSummary summary;
  summary.path = target.string();
  const auto discard = [&] {
    fs::remove_all(building, ec);
    if (created) fs::remove_all(out, ec);
  };
  try {
    Campaign campaign;
    {
      const Ledger first(shards.front());
      campaign = ParseCampaign(first.Manifest("campaign_text"), first.Manifest("campaign_source"));
    }
    fs::create_directories(building);
    if (fs::exists(target)) {
      // OUT's rows start the merge: a consistent copy (with what its WAL holds) taken under OUT's lock.
      SQLite::Database existing(target.string(), SQLite::OPEN_READWRITE);
      existing.exec("PRAGMA wal_checkpoint(TRUNCATE)");
      const std::string hash = existing.execAndGet("SELECT value FROM manifest WHERE key = 'campaign_hash'").getString();
      if (hash != campaign.hash) {
        throw InputError(target.string() + ": holds another campaign (hash " + hash + ") than the shards' (" + campaign.hash + ")");
      }
      SQLite::Statement copy(existing, "VACUUM INTO ?");
      copy.bind(1, (building / Ledger::kFileName).string());
      copy.exec();
    }
    {
      Ledger merged(building.string(), campaign, /*fresh=*/false);
      for (const std::string& shard : shards) summary.added.push_back(merged.MergeFrom(shard));
      summary.recorded = static_cast<std::int64_t>(merged.DoneTrials().size());
      summary.trials = campaign.trials;
    }  // closed: its WAL checkpointed into the file and removed
    for (const char* suffix : {"-wal", "-shm"}) fs::remove(target.string() + suffix, ec);
    fs::rename(building / Ledger::kFileName, target);
    fs::remove_all(building, ec);
  } catch (const InputError&) {
    discard();
    throw;
  } catch (const std::exception& e) {  // SQLite and file-system errors
    discard();
    throw InputError(target.string() + ": cannot merge (" + e.what() + ")");
  }
  return summary;
}

}  // namespace dasr
