#pragma once
// Streaming decimation of multichannel samples (section 3.5) for records too long to hold in memory: the
// same anti-alias low-pass as decimate() (cutoff 0.8 × the new Nyquist frequency, linear phase, group delay
// compensated), applied as samples arrive; every factor-th filtered sample is emitted. Before the first
// sample and after the last, the filter sees copies of them (no artificial steps at the ends).
#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "spectral/fir_filter.hpp"

namespace ambstudio::spectral {

/// Anti-alias FIR order for decimation by `factor`: 8·factor (at least 60). A Hamming-window FIR of N taps
/// has a transition band ≈ 3.3·fs/N wide, so with the cutoff at 0.4·fs_new everything that would alias
/// into [0, 0.4·fs_new] is attenuated by the window's ≥ 53 dB.
int automatic_filter_order(int factor);

class StreamingDecimator {
 public:
  using Emit = std::function<void(const double* row)>;
  /// factor 1 passes samples straight through. filter_order 0 = automatic_filter_order(factor).
  StreamingDecimator(int channels, double fs_hz, int factor, Emit emit, int filter_order = 0);

  /// Inline: at 1 MHz the call alone would cost as much as storing the sample.
  void push(const double* row) {
    if (factor_ == 1) return pass_through(row);
    if (pushed_ == 0) repeat_first(row);
    slot_ = slot_ + 1 == taps_ ? 0 : slot_ + 1;
    double* column = history_.data() + slot_;
    for (int c = 0; c < channels_; ++c, column += 2 * taps_) column[0] = column[taps_] = row[c];
    ++pushed_;
    if (--until_output_ == 0) emit_output();
  }
  /// Ends the stream: the outputs still waiting for future samples are completed with copies of the
  /// last sample, so every input sample n·factor has its output (ceil(N / factor) in all).
  void finish();
  long written() const { return written_; }

 private:
  void pass_through(const double* row);
  void repeat_first(const double* row);
  void emit_output();

  int channels_, factor_;
  Emit emit_;
  FirFilter filter_;
  Eigen::VectorXd reversed_taps_;  ///< oldest sample's tap first
  /// Ring buffer of the last `taps` samples, one row each, stored twice (rows s and s + taps), so that the
  /// window ending at the newest sample is always one block, each channel's part of it contiguous: the
  /// output is one dot product per channel.
  Eigen::MatrixXd history_;
  long taps_ = 0, slot_ = -1;   ///< slot_: the newest sample's column
  long until_output_ = 0;       ///< samples still to push before the next output is complete
  long pushed_ = 0, written_ = 0;
  Eigen::VectorXd out_;
};

}  // namespace ambstudio::spectral
