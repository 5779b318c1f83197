#include "scenario/decay_window.h"

#include <algorithm>

namespace dasr {

DecayWindow::DecayWindow(const Options& options)
    : options_(options), pending_(static_cast<std::size_t>(std::max(1, options.span_samples))) {}

void DecayWindow::Event(double t, double settle_s) {
  excited_ = true;
  earliest_ = t + settle_s;
  peak_ = 0.0;
  closed_ = nullptr;
  sampled_ = false;
  current_ = Segment{};
  best_ = Segment{};
  ClearPending();
}

void DecayWindow::FinishSegment(const char* reason) {
  current_.ended_by = reason;
  current_.valid = current_.slope.n >= options_.min_samples && current_.slope.Rate() > 0;
  if (current_.valid && (!best_.valid || current_.Decay() > best_.Decay())) best_ = current_;
  current_ = Segment{};
}

void DecayWindow::End(const char* reason) {
  if (!excited_ || closed_ != nullptr) return;
  closed_ = reason;
  FinishSegment(reason);
}

void DecayWindow::Add(double t, double e) {
  if (!excited_ || closed_ != nullptr || !std::isfinite(e)) return;
  // A new peak before any segment is long enough: the decay starts from here. Later, a rising error
  // is the decay departing (the base no longer held), not a new start.
  if (e >= peak_ && !best_.valid && current_.slope.n < options_.min_samples) {
    peak_ = e;
    current_ = Segment{};
    best_ = Segment{};
    ClearPending();
  }
  if (t < earliest_) return;
  if (e <= options_.floor_margin * options_.floor) {
    if (sampled_) End("floor");  // before any sample: the error never rose above its floor
    return;
  }
  sampled_ = true;
  const int capacity = static_cast<int>(pending_.size());
  pending_[(pending_begin_ + pending_size_) % capacity] = {t, std::log(e)};
  if (++pending_size_ < capacity) return;
  // The oldest pending sample has its span after it: the local log-slope over the span against the segment's.
  const auto [t_old, log_old] = pending_[pending_begin_];
  pending_begin_ = (pending_begin_ + 1) % capacity;
  --pending_size_;
  const double local = -(std::log(e) - log_old) / (t - t_old);
  if (current_.slope.n >= options_.min_samples) {
    const double rate = current_.slope.Rate();
    if (std::abs(local - rate) > options_.departure * std::abs(rate)) FinishSegment("departure");
  }
  if (current_.slope.n == 0) current_.start = t_old;
  current_.slope.AddLog(t_old, log_old);
  current_.end = t_old;
}

DecayWindow::Segment DecayWindow::Best() const {
  if (!excited_) return Segment{};
  Segment current = current_;  // still being taken: ended by the end of the run ("horizon")
  current.valid = closed_ == nullptr && current.slope.n >= options_.min_samples && current.slope.Rate() > 0;
  return current.valid && (!best_.valid || current.Decay() > best_.Decay()) ? current : best_;
}

const char* DecayWindow::Reason() const {
  if (!excited_) return "no_event";
  const Segment best = Best();
  if (best.valid) return best.ended_by;
  if (!sampled_ && peak_ <= options_.floor_margin * options_.floor) return "at_floor";
  return "too_short";
}

}  // namespace dasr
