#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace dasr {

/// Least-squares slope of ln y against t over the samples added, kept as running sums.
struct LogSlope {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  void Reset() { *this = LogSlope{}; }
  void Add(double t, double y) { AddLog(t, std::log(y)); }
  /// A sample given by its logarithm l = ln y.
  void AddLog(double t, double l) { n += 1, st += t, sy += l, stt += t * t, sty += t * l; }
  /// Minus the slope (a decay rate) [1/s]; NaN with fewer than two samples.
  double Rate() const {
    if (n < 2) return std::numeric_limits<double>::quiet_NaN();
    return -(n * sty - st * sy) / (n * stt - st * st);
  }
};

/// Where the decay of one error channel is identified (issue 14), found from the signal as the run
/// goes, in fixed memory. After the last event that excites the channel (a disturbance pulse, a period
/// in the singular region or of the path moving: Event()), samples count from the later of the
/// error's peak and `settle_s` after the event. They form segments of one exponential: a segment ends
/// where the log-slope over the next `span_samples` samples differs from the segment's by more than
/// `departure` (relative; a new segment starts there), and the last one at the earliest of: the error
/// reaching its floor (within `floor_margin` x `floor`: sensor noise or round-off), an event that ends
/// the decay the loop can show (End(): the balance arm in its singular region), or the end of the
/// run; the next exciting event discards them all and starts over. The window is the segment with
/// the largest decay (log-slope x duration) of at least `min_samples` samples: the exponential the
/// loop shows once transients have died out (the rise from the peak, a faster mode) and before it
/// is lost (a holding floor, the balance arm no longer able to hold the base). A sample joins a
/// segment only once the span after it has been checked. The running estimate is minus the
/// log-slope over the window; the Ceres fit of a retained series (analysis/campaign_rates.h) reads
/// the window back from the trial's row, so both use this one definition.
class DecayWindow {
 public:
  struct Options {
    double floor = 1e-13;       ///< the error's floor: round-off, or the sensor noise [channel unit]
    double floor_margin = 100;  ///< samples end once the error is below floor_margin x floor
    int min_samples = 200;      ///< a window has at least this many samples (one span), else "too_short"
    int span_samples = 200;     ///< the span of the local log-slope (0.2 s at 1 kHz)
    double departure = 0.03;    ///< relative difference of the local and the segment's log-slopes that ends it
  };

  explicit DecayWindow(const Options& options);

  /// An event at time t [s] that excites the channel; samples before t + settle_s are not used.
  void Event(double t, double settle_s = 0.0);
  /// Ends the samples, if they are being taken, because of `reason` (a string literal); samples
  /// until the next Event() are not used.
  void End(const char* reason);
  /// The error's norm e >= 0 at time t [s], in time order, after the period's Event() or End() if any.
  void Add(double t, double e);

  /// The window [first, last sample time] [s], or NaN when there is none.
  double start() const { return Best().valid ? Best().start : std::numeric_limits<double>::quiet_NaN(); }
  double end() const { return Best().valid ? Best().end : std::numeric_limits<double>::quiet_NaN(); }
  /// Minus the log-slope of the error over the window [1/s], or NaN when there is none.
  double Rate() const { return Best().valid ? Best().slope.Rate() : std::numeric_limits<double>::quiet_NaN(); }
  /// What ended the window ("floor", "departure", "horizon" or End()'s reason), or why there is none:
  /// "no_event" (nothing excited the channel), "at_floor" (the error never rose above its floor after
  /// the last event), "too_short" (no segment of min_samples samples).
  const char* Reason() const;

 private:
  struct Segment {
    LogSlope slope;
    double start = 0.0, end = 0.0;
    const char* ended_by = "horizon";
    bool valid = false;  // enough samples and a decay
    double Decay() const { return slope.Rate() * (end - start); }
  };
  // The chosen window: the finished best or the segment being taken, whichever decays more.
  Segment Best() const;
  // Finishes the current segment (ended by `reason`), keeps it if it beats the best, starts a new one.
  void FinishSegment(const char* reason);
  // Drops the samples not yet checked.
  void ClearPending() { pending_begin_ = pending_size_ = 0; }

  Options options_;
  std::vector<std::pair<double, double>> pending_;  // ring of (t, ln e) waiting for their span's check
  int pending_begin_ = 0, pending_size_ = 0;
  bool excited_ = false;     // an event has happened
  double earliest_ = 0.0;    // the last event's time plus its settle
  double peak_ = 0.0;        // the largest error since the last event
  const char* closed_ = nullptr;  // what ended the samples: "floor" or End()'s reason
  bool sampled_ = false;     // a sample has been taken since the last event
  Segment current_, best_;
};

}  // namespace dasr
