#pragma once
// Transfer-function and zero-pole-gain views of a StateSpace, for display and for fitting weights.
// Reference section 3.7.2: the conversion through (3.25) can be badly conditioned for AMB models (a stable
// state-space model may get an unstable transfer function); every conversion therefore reports how well the
// result reproduces the state-space frequency response, and warns when it does not.
#include <complex>
#include <string>
#include <vector>

#include "lti/state_space.hpp"

namespace ambstudio::lti {

/// SISO rational function num(s)/den(s) (or of z when Ts > 0); coefficients in descending powers.
struct TransferFunction {
  std::vector<double> num;
  std::vector<double> den;
  double Ts = 0.0;
  std::complex<double> operator()(std::complex<double> point) const;
};

/// SISO k · Π(s − zᵢ) / Π(s − pᵢ).
struct ZeroPoleGain {
  std::vector<std::complex<double>> zeros;
  std::vector<std::complex<double>> poles;
  double gain = 0.0;
  double Ts = 0.0;
  std::complex<double> operator()(std::complex<double> point) const;
};

struct ConversionQuality {
  /// max over a log grid spanning the pole/zero frequencies of |G_conv − G_ss| / max(|G_ss|, tiny).
  double max_relative_error = 0.0;
  bool stability_preserved = true;  ///< poles of the result on the same side of the boundary as eig(A)
  std::string warning;              ///< empty when the conversion is trustworthy
};

template <class T>
struct Converted {
  T value;
  ConversionQuality quality;
};

/// Channel (output i, input j). den = det(sI − A); num = det(sI − A + b_j c_i) − det(sI − A) + d_ij·den.
Converted<TransferFunction> to_transfer_function(const StateSpace& sys, int output = 0, int input = 0);
/// Channel (output i, input j): zeros = transmission zeros of the channel, poles = eig(A).
Converted<ZeroPoleGain> to_zero_pole_gain(const StateSpace& sys, int output = 0, int input = 0);

/// Observable canonical realization of a proper SISO transfer function. Throws InvalidInput if improper.
StateSpace to_state_space(const TransferFunction& tf);
/// Realization of a proper real zero-pole-gain model as a cascade of first- and second-order sections
/// (conjugate pairs and pairs of real roots as quadratics), without expanding the polynomials: well
/// conditioned for dozens of poles spread over decades (section 3.7.2, footnote 14 of section 4.4.3).
/// Continuous only. Throws InvalidInput if improper, discrete, or a complex root lacks its conjugate.
StateSpace to_state_space(const ZeroPoleGain& zpk);

/// Monic polynomial with the given roots (complex-conjugate pairs give real coefficients).
std::vector<double> poly_from_roots(const std::vector<std::complex<double>>& roots);
/// Roots of a polynomial (descending coefficients) as eigenvalues of its companion matrix.
std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& coefficients);

}  // namespace ambstudio::lti
