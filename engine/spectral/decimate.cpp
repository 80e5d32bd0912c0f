#include "spectral/decimate.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "spectral/fir_filter.hpp"
#include "spectral/streaming_decimator.hpp"
#include "stats/moments.hpp"

namespace ambstudio::spectral {

double rescale_to(const Eigen::VectorXd& x, Eigen::VectorXd& y, Rescaling how) {
  if (how == Rescaling::None) return 1.0;
  const double spread_x = how == Rescaling::Range ? x.maxCoeff() - x.minCoeff() : stats::interquartile_range(x);
  const double spread_y = how == Rescaling::Range ? y.maxCoeff() - y.minCoeff() : stats::interquartile_range(y);
  if (spread_y <= 0) return 1.0;  // a constant signal keeps its value
  const double alpha = spread_x / spread_y;
  y = ((y.array() - y.mean()) * alpha + x.mean()).matrix();
  return alpha;
}

DecimationResult decimate(const Eigen::MatrixXd& x, double fs, int factor, const DecimationOptions& o) {
  require(factor >= 1, "decimate", "factor must be a positive integer");
  require(std::isfinite(fs) && fs > 0, "decimate", "sampling rate must be positive");
  require(x.allFinite(), "decimate", "signal contains NaN or Inf");
  DecimationResult r;
  r.sample_rate_hz = fs / factor;
  r.alpha = Eigen::VectorXd::Ones(x.cols());
  if (factor == 1) {
    r.values = x;
    return r;
  }
  const int order = o.filter_order > 0 ? o.filter_order : automatic_filter_order(factor);
  const FirFilter h = design_lowpass(0.8 * r.sample_rate_hz / 2, fs, order);
  const Eigen::Index d = h.delay(), N = x.rows();
  // Output samples n·factor whose filter span [n·factor − d, n·factor + d] lies inside the record.
  Eigen::Index first = 0, last = N - 1;
  if (o.discard_transients) {
    first = (d + factor - 1) / factor * factor;
    last = N - 1 - d;
  }
  require(last >= first, "decimate", "record too short for the anti-alias filter (" + std::to_string(N) +
                                         " samples, filter order " + std::to_string(order) + ")");
  const Eigen::Index count = (last - first) / factor + 1;
  r.first_sample = first;
  r.values.resize(count, x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const Eigen::VectorXd filtered = apply_zero_phase(h, x.col(c));
    Eigen::VectorXd y(count);
    for (Eigen::Index i = 0; i < count; ++i) y(i) = filtered(first + i * factor);
    r.alpha(c) = rescale_to(x.col(c), y, o.rescaling);
    r.values.col(c) = y;
  }
  return r;
}

}  // namespace ambstudio::spectral
