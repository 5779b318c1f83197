#pragma once

#include <oneapi/tbb/concurrent_queue.h>
#include <oneapi/tbb/parallel_pipeline.h>
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include "campaign/ledger.h"

namespace dasr {

/// What one computed trial sends to the ledger: its row, and its retained series (CSV, every
/// stride-th sample) when it was run for retention.
struct TrialOutput {
  Ledger::Row row;
  std::string series;
};

/// Runs trial `index` of `campaign`: the row, and with `record_series` the retained series.
TrialOutput ComputeTrial(const Campaign& campaign, std::int64_t index, bool record_series);

/// Whether a pipeline records trial `index`'s series as it computes it; called from any thread.
using SeriesWanted = std::function<bool(std::int64_t index)>;

/// Computes trials on `arena`, at most `in_flight` at once: indices come from `next` (called
/// serially; it may block; std::nullopt ends the stream), each is computed by ComputeTrial in
/// parallel (with its series where `series_wanted` says so), and each output goes to `emit`
/// (called serially, in completion order). Returns when `next` has ended and every output is emitted. Trials of unequal cost balance themselves: a
/// thread takes the next index as soon as it is free.
inline void RunTrialPipeline(tbb::task_arena& arena, int in_flight, const Campaign& campaign, const SeriesWanted& series_wanted,
                             const std::function<std::optional<std::int64_t>()>& next,
                             const std::function<void(TrialOutput&&)>& emit) {
  arena.execute([&] {
    tbb::parallel_pipeline(
        static_cast<std::size_t>(in_flight),
        tbb::make_filter<void, std::int64_t>(tbb::filter_mode::serial_in_order,
                                             [&](tbb::flow_control& fc) -> std::int64_t {
                                               const std::optional<std::int64_t> i = next();
                                               if (!i) fc.stop();
                                               return i.value_or(-1);
                                             }) &
            tbb::make_filter<std::int64_t, TrialOutput>(
                tbb::filter_mode::parallel,
                [&](std::int64_t index) { return ComputeTrial(campaign, index, series_wanted(index)); }) &
            tbb::make_filter<TrialOutput, void>(tbb::filter_mode::serial_out_of_order,
                                                [&](TrialOutput output) { emit(std::move(output)); }));
  });
}

/// RunTrialPipeline on a background thread, its outputs in a bounded queue that the owning thread
/// drains (memory stays flat however many trials there are). The destructor (also when the owner
/// leaves early, by an exception) stops taking indices, discards what is still coming, and waits
/// for the thread.
class BackgroundTrials {
 public:
  BackgroundTrials(tbb::task_arena& arena, int in_flight, const Campaign& campaign, SeriesWanted series_wanted,
                   std::function<std::optional<std::int64_t>()> next);
  ~BackgroundTrials();
  BackgroundTrials(const BackgroundTrials&) = delete;
  BackgroundTrials& operator=(const BackgroundTrials&) = delete;
  /// Waits for the next output; false once every output has been taken. An exception thrown while
  /// computing is rethrown here, after the outputs that came before it.
  bool Pop(TrialOutput* out);
  enum class Poll { kGot, kNoneYet, kAllTaken };
  /// The next output if one is ready.
  Poll TryPop(TrialOutput* out);

 private:
  /// One item from the queue: the output, or the end (rethrowing a computing error); false at the end.
  bool Take(std::optional<TrialOutput>&& item, TrialOutput* out);
  SeriesWanted series_wanted_;
  std::function<std::optional<std::int64_t>()> next_;
  std::atomic<bool> stopping_{false};
  std::exception_ptr error_;  ///< set by the thread before it pushes the end
  tbb::concurrent_bounded_queue<std::optional<TrialOutput>> queue_;
  bool ended_ = false;
  std::thread thread_;
};

}  // namespace dasr
