#include "lti/frequency_response.hpp"

#include <cmath>
#include <numbers>

#include "core/errors.hpp"
#include "lti/analysis.hpp"

namespace ambstudio::lti {
namespace {

// Solves (point·I − H) X = R in place for upper-Hessenberg H: Gaussian elimination with pivoting between
// adjacent rows only (the only rows with a nonzero in the pivot column), then back substitution.
void hessenberg_solve(Eigen::MatrixXcd& M, Eigen::MatrixXcd& R) {
  const Eigen::Index n = M.rows();
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (std::abs(M(k + 1, k)) > std::abs(M(k, k))) {
      M.row(k).tail(n - k).swap(M.row(k + 1).tail(n - k));
      R.row(k).swap(R.row(k + 1));
    }
    if (M(k, k) == 0.0) throw NumericalFailure("frequency response: evaluation point is a pole of the system");
    const std::complex<double> l = M(k + 1, k) / M(k, k);
    if (l != 0.0) {
      M.row(k + 1).tail(n - k) -= l * M.row(k).tail(n - k);
      R.row(k + 1) -= l * R.row(k);
    }
  }
  if (n > 0 && M(n - 1, n - 1) == 0.0)
    throw NumericalFailure("frequency response: evaluation point is a pole of the system");
  M.triangularView<Eigen::Upper>().solveInPlace(R);
}

}  // namespace

TransferMatrixEvaluator::TransferMatrixEvaluator(const StateSpace& sys) : D_(sys.D()), Ts_(sys.Ts()) {
  if (sys.num_states() == 0) {
    H_.resize(0, 0);
    QtB_.resize(0, sys.num_inputs());
    CQ_.resize(sys.num_outputs(), 0);
    return;
  }
  // Balanced first: the orthogonal Hessenberg reduction of a badly scaled A (metres beside 1e5 A/m) spreads
  // its round-off over every channel and loses the small cross-couplings (analysis.hpp).
  const StateSpace b = balanced_realization(sys);
  Eigen::HessenbergDecomposition<Eigen::MatrixXd> hess(b.A());
  H_ = hess.matrixH();
  const Eigen::MatrixXd Q = hess.matrixQ();
  QtB_ = Q.transpose() * b.B();
  CQ_ = b.C() * Q;
}

Eigen::MatrixXcd TransferMatrixEvaluator::at(std::complex<double> point) const {
  Eigen::MatrixXcd G = D_.cast<std::complex<double>>();
  if (H_.rows() == 0) return G;
  Eigen::MatrixXcd M = -H_.cast<std::complex<double>>();
  M.diagonal().array() += point;
  Eigen::MatrixXcd X = QtB_.cast<std::complex<double>>();
  hessenberg_solve(M, X);
  G.noalias() += CQ_.cast<std::complex<double>>() * X;
  return G;
}

Eigen::MatrixXcd TransferMatrixEvaluator::at_frequency(double f_hz) const {
  const double w = 2.0 * std::numbers::pi * f_hz;
  const std::complex<double> point = Ts_ > 0 ? std::polar(1.0, w * Ts_) : std::complex<double>(0.0, w);
  return at(point);
}

FrequencyResponse frequency_response(const StateSpace& sys, const std::vector<double>& frequencies_hz) {
  for (double f : frequencies_hz)
    require(std::isfinite(f) && f >= 0.0, "frequency_response", "frequencies must be finite and non-negative (Hz)");
  TransferMatrixEvaluator eval(sys);
  FrequencyResponse r;
  r.frequencies_hz = frequencies_hz;
  r.values.reserve(frequencies_hz.size());
  for (double f : frequencies_hz) r.values.push_back(eval.at_frequency(f));
  return r;
}

std::vector<double> logspace_hz(double fmin_hz, double fmax_hz, int n) {
  require(fmin_hz > 0 && fmax_hz > fmin_hz && n >= 2, "logspace_hz", "need 0 < fmin < fmax and n >= 2");
  std::vector<double> f(n);
  const double a = std::log10(fmin_hz), b = std::log10(fmax_hz);
  for (int i = 0; i < n; ++i) f[i] = std::pow(10.0, a + (b - a) * i / (n - 1));
  f.back() = fmax_hz;
  return f;
}

}  // namespace ambstudio::lti
