#pragma once
// Streaming decimation of multichannel samples (section 3.5) for records too long to hold in memory: the
// same anti-alias low-pass as decimate() (cutoff 0.8 × the new Nyquist frequency, linear phase, group delay
// compensated), applied as samples arrive; every factor-th filtered sample is emitted. Before the first
// sample the history holds copies of it (no artificial start-up step); the last filter_order/2 input
// samples emit nothing, since their filter window lacks future samples.
#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "spectral/fir_filter.hpp"

namespace ambstudio::spectral {

class StreamingDecimator {
 public:
  using Emit = std::function<void(const double* row)>;
  /// factor 1 passes samples straight through.
  StreamingDecimator(int channels, double fs_hz, int factor, Emit emit, int filter_order = 60);

  void push(const double* row);
  /// Ends the stream (nothing more is emitted: the trailing outputs lack their future samples).
  void finish() {}
  long written() const { return written_; }

 private:
  int channels_, factor_;
  Emit emit_;
  FirFilter filter_;
  std::vector<double> history_;  ///< ring buffer: taps × channels
  long pushed_ = 0, written_ = 0;
  std::vector<double> out_;
};

}  // namespace ambstudio::spectral
