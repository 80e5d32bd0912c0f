#pragma once
// Frequency response G(jω) = C (jωI − A)⁻¹ B + D (continuous) or G(e^{jωTs}) (discrete), reference (3.25).
// A is reduced to upper Hessenberg form once (A = Q H Qᵀ); each frequency then costs one O(n²) Hessenberg
// solve instead of an O(n³) LU, which is what makes 1,000+ frequencies of a 50-state model cheap.
#include <complex>
#include <vector>

#include "lti/state_space.hpp"

namespace ambstudio::lti {

struct FrequencyResponse {
  std::vector<double> frequencies_hz;
  std::vector<Eigen::MatrixXcd> values;  ///< one outputs×inputs matrix per frequency
};

/// Precomputed Hessenberg form of a system, for evaluating its transfer matrix at many complex points.
class TransferMatrixEvaluator {
 public:
  explicit TransferMatrixEvaluator(const StateSpace& sys);
  /// G at the complex point s (continuous) or z (discrete). Throws NumericalFailure if the point is a pole.
  Eigen::MatrixXcd at(std::complex<double> point) const;
  /// G at frequency f in hertz: s = j2πf, or z = e^{j2πf·Ts}.
  Eigen::MatrixXcd at_frequency(double f_hz) const;

 private:
  Eigen::MatrixXd H_, QtB_, CQ_, D_;
  double Ts_;
};

FrequencyResponse frequency_response(const StateSpace& sys, const std::vector<double>& frequencies_hz);

/// n logarithmically spaced frequencies from fmin to fmax (hertz), both included.
std::vector<double> logspace_hz(double fmin_hz, double fmax_hz, int n);

}  // namespace ambstudio::lti
