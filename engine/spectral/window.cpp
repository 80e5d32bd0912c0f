#include "spectral/window.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"

namespace ambstudio::spectral {
namespace {

double cosine_sum(Window w, double phase) {  // phase = 2π k / (N − 1) or 2π k / N
  switch (w) {
    case Window::Rectangular: return 1.0;
    case Window::Hann: return 0.5 - 0.5 * std::cos(phase);
    case Window::Hamming: return 0.54 - 0.46 * std::cos(phase);
    case Window::Blackman: return 0.42 - 0.5 * std::cos(phase) + 0.08 * std::cos(2 * phase);
  }
  return 1.0;
}

}  // namespace

Eigen::VectorXd make_window(Window w, Eigen::Index n) {
  require(n > 0, "window", "length must be positive");
  Eigen::VectorXd v(n);
  for (Eigen::Index k = 0; k < n; ++k) v(k) = n == 1 ? 1.0 : cosine_sum(w, 2 * std::numbers::pi * k / double(n - 1));
  return v;
}

Eigen::VectorXd make_periodic_window(Window w, Eigen::Index n) {
  require(n > 0, "window", "length must be positive");
  Eigen::VectorXd v(n);
  for (Eigen::Index k = 0; k < n; ++k) v(k) = cosine_sum(w, 2 * std::numbers::pi * k / double(n));
  return v;
}

Window window_from_name(const std::string& name) {
  if (name == "rectangular" || name == "boxcar") return Window::Rectangular;
  if (name == "hann" || name == "hanning") return Window::Hann;
  if (name == "hamming") return Window::Hamming;
  if (name == "blackman") return Window::Blackman;
  throw InvalidInput("window '" + name + "': expected rectangular, hann, hamming or blackman");
}

}  // namespace ambstudio::spectral
