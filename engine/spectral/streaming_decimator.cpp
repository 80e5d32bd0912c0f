#include "spectral/streaming_decimator.hpp"

#include <algorithm>

#include "core/errors.hpp"

namespace ambstudio::spectral {

int automatic_filter_order(int factor) { return std::max(60, 8 * factor); }

StreamingDecimator::StreamingDecimator(int channels, double fs, int factor, Emit emit, int order)
    : channels_(channels), factor_(factor), emit_(std::move(emit)), out_(channels) {
  require(channels > 0 && factor >= 1, "StreamingDecimator", "needs channels > 0 and factor >= 1");
  if (factor_ > 1) {
    filter_ = design_lowpass(0.8 * fs / factor / 2, fs, order > 0 ? order : automatic_filter_order(factor));
    history_.assign(filter_.taps.size() * channels_, 0.0);
  }
}

void StreamingDecimator::push(const double* row) {
  if (factor_ == 1) {
    emit_(row);
    ++written_;
    return;
  }
  const long taps = filter_.taps.size(), d = filter_.delay();
  if (pushed_ == 0)  // history before the first sample repeats it (no artificial start-up step)
    for (long k = 0; k < taps; ++k) std::copy(row, row + channels_, history_.begin() + k * channels_);
  const long newest_slot = pushed_ % taps;
  std::copy(row, row + channels_, history_.begin() + newest_slot * channels_);
  ++pushed_;
  // Output n (at input index n·factor) is complete once input n·factor + d has arrived.
  const long centre = pushed_ - 1 - d;
  if (centre < 0 || centre % factor_ != 0) return;
  std::fill(out_.begin(), out_.end(), 0.0);
  // Tap k multiplies the sample k steps back: slots newest, newest − 1, …, wrapping once.
  auto accumulate = [&](long k, long slot) {
    const double h = filter_.taps(k);
    const double* x = history_.data() + slot * channels_;
    for (int c = 0; c < channels_; ++c) out_[c] += h * x[c];
  };
  for (long k = 0; k <= newest_slot; ++k) accumulate(k, newest_slot - k);
  for (long k = newest_slot + 1; k < taps; ++k) accumulate(k, newest_slot - k + taps);
  emit_(out_.data());
  ++written_;
}

void StreamingDecimator::finish() {
  if (factor_ == 1 || pushed_ == 0) return;
  const long inputs = pushed_, taps = filter_.taps.size();
  const auto newest = history_.begin() + ((pushed_ - 1) % taps) * channels_;
  const std::vector<double> last(newest, newest + channels_);
  while (written_ * factor_ < inputs) push(last.data());
}

}  // namespace ambstudio::spectral
