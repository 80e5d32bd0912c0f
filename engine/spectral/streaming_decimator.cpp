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
    taps_ = filter_.taps.size();
    reversed_taps_ = filter_.taps.reverse();
    history_.setZero(2 * taps_, channels_);
    // Output n (at input index n·factor) is complete once input n·factor + delay has arrived.
    until_output_ = filter_.delay() + 1;
  }
}

void StreamingDecimator::pass_through(const double* row) {
  emit_(row);
  ++written_;
}

// The history before the first sample repeats it.
void StreamingDecimator::repeat_first(const double* row) {
  history_.rowwise() = Eigen::Map<const Eigen::RowVectorXd>(row, channels_);
}

void StreamingDecimator::emit_output() {
  until_output_ = factor_;
  // The window oldest → newest is rows slot_ + 1 … slot_ + taps.
  out_.noalias() = history_.middleRows(slot_ + 1, taps_).transpose() * reversed_taps_;
  emit_(out_.data());
  ++written_;
}

void StreamingDecimator::finish() {
  if (factor_ == 1 || pushed_ == 0) return;
  const long inputs = pushed_;
  const Eigen::RowVectorXd last = history_.row(slot_);
  while (written_ * factor_ < inputs) push(last.data());
}

}  // namespace ambstudio::spectral
