#include "lti/norms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "lti/frequency_response.hpp"
#include "lti/lyapunov.hpp"

namespace ambstudio::lti {
namespace {

using Eigen::MatrixXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

double sigma_max(const Eigen::MatrixXcd& G) {
  if (G.size() == 0) return 0.0;
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(G);
  return svd.singularValues()(0);
}

double sigma_max(const MatrixXd& G) {
  if (G.size() == 0) return 0.0;
  Eigen::JacobiSVD<MatrixXd> svd(G);
  return svd.singularValues()(0);
}

// Hamiltonian whose imaginary eigenvalues jω are exactly the frequencies where σ(G(jω)) = γ
// (Boyd, Balakrishnan & Kabamba 1989; Bruinsma & Steinbuch 1990). Needs γ > σ_max(D).
MatrixXd hamiltonian(const StateSpace& s, double g) {
  const Eigen::Index n = s.num_states(), m = s.num_inputs(), p = s.num_outputs();
  const MatrixXd &A = s.A(), &B = s.B(), &C = s.C(), &D = s.D();
  const MatrixXd R = D.transpose() * D - g * g * MatrixXd::Identity(m, m);
  const MatrixXd S = D * D.transpose() - g * g * MatrixXd::Identity(p, p);
  Eigen::LDLT<MatrixXd> Rf(R), Sf(S);
  const MatrixXd RiDtC = Rf.solve(D.transpose() * C);
  const MatrixXd RiBt = Rf.solve(B.transpose());
  MatrixXd H(2 * n, 2 * n);
  H.topLeftCorner(n, n) = A - B * RiDtC;
  H.topRightCorner(n, n) = -g * B * RiBt;
  H.bottomLeftCorner(n, n) = g * C.transpose() * Sf.solve(C);
  H.bottomRightCorner(n, n) = -A.transpose() + C.transpose() * D * RiBt;
  return H;
}

// Positive frequencies (rad/s) of the purely imaginary eigenvalues of H, sorted.
std::vector<double> imaginary_crossings(const MatrixXd& H) {
  Eigen::EigenSolver<MatrixXd> es(H, false);
  if (es.info() != Eigen::Success) throw NumericalFailure("peak_gain: Hamiltonian eigenvalues did not converge");
  std::vector<double> w;
  const double scale = std::max(1.0, H.cwiseAbs().maxCoeff());
  for (auto l : es.eigenvalues())
    if (std::abs(l.real()) <= 1e-8 * std::max(scale, std::abs(l)) && l.imag() >= 0) w.push_back(l.imag());
  std::sort(w.begin(), w.end());
  return w;
}

PeakGain continuous_peak_gain(const StateSpace& s, const PeakGainOptions& o) {
  PeakGain r;
  r.method = "Hamiltonian level-set iteration (Bruinsma-Steinbuch)";
  const TransferMatrixEvaluator G(s);
  const auto p = poles(s);
  for (auto z : p)
    if (std::abs(z.real()) <= 1e-12 * std::max(1.0, std::abs(z))) {
      r.value = r.upper_bound = kInf;
      r.peak_frequency_hz = std::abs(z.imag()) / (2 * std::numbers::pi);
      r.method = "pole on the imaginary axis";
      return r;
    }
  // Lower bound from the candidate frequencies: infinity (D), zero and the pole frequencies.
  double lb = sigma_max(s.D()), w_peak = kInf;
  auto probe = [&](double w) {
    const double v = sigma_max(G.at({0.0, w}));
    if (v > lb) lb = v, w_peak = w;
  };
  probe(0.0);
  for (auto z : p) {
    probe(std::abs(z.imag()));
    probe(std::abs(z));
  }
  if (s.num_states() == 0) {
    r.value = r.upper_bound = lb;
    r.method = "static gain";
    return r;
  }
  for (r.iterations = 0; r.iterations < o.max_iterations;) {
    const double level = (1.0 + 2.0 * o.relative_tolerance) * lb;
    if (level == 0.0) break;
    ++r.iterations;
    const auto w = imaginary_crossings(hamiltonian(s, level));
    if (w.empty()) {
      r.upper_bound = level;
      break;
    }
    // Between consecutive crossings σ_max exceeds the level somewhere; the midpoints raise the bound.
    std::vector<double> mids;
    for (size_t i = 0; i + 1 < w.size(); ++i) mids.push_back(0.5 * (w[i] + w[i + 1]));
    if (w.size() == 1) mids.push_back(w[0]);
    for (double m : mids) probe(m);
  }
  if (r.upper_bound == 0) throw NumericalFailure("peak_gain: level-set iteration did not converge");
  r.value = lb;
  r.peak_frequency_hz = w_peak / (2 * std::numbers::pi);
  return r;
}

}  // namespace

PeakGain peak_gain(const StateSpace& sys, const PeakGainOptions& options) {
  require(options.relative_tolerance > 0 && options.max_iterations > 0, "PeakGainOptions", "must be positive");
  if (!sys.is_discrete()) return continuous_peak_gain(sys, options);
  for (auto z : poles(sys))
    if (std::abs(std::abs(z) - 1.0) <= 1e-12) {
      PeakGain r;
      r.value = r.upper_bound = kInf;
      r.peak_frequency_hz = std::abs(std::arg(z)) / (2 * std::numbers::pi * sys.Ts());
      r.method = "pole on the unit circle";
      return r;
    }
  // z = (1 + s)/(1 − s) maps the unit circle onto the imaginary axis: e^{jθ} ↔ s = j tan(θ/2).
  ConversionOptions o;
  o.method = Discretization::Tustin;
  StateSpace unit(sys.A(), sys.B(), sys.C(), sys.D(), 2.0);
  PeakGain r = continuous_peak_gain(d2c(unit, o), options);
  const double w = 2 * std::numbers::pi * r.peak_frequency_hz;
  const double theta = std::isinf(w) ? std::numbers::pi : 2.0 * std::atan(w);
  r.peak_frequency_hz = theta / (2 * std::numbers::pi * sys.Ts());
  r.method += " on the bilinear image of the unit circle";
  return r;
}

PeakGain hinf_norm(const StateSpace& sys, const PeakGainOptions& options) {
  if (!is_stable(sys)) {
    PeakGain r;
    r.value = r.upper_bound = kInf;
    r.method = "unstable system: the H-infinity norm is infinite (use peak_gain for the L-infinity norm)";
    return r;
  }
  return peak_gain(sys, options);
}

double h2_norm(const StateSpace& sys) {
  if (!is_stable(sys)) return kInf;
  const MatrixXd BBt = sys.B() * sys.B().transpose();
  if (!sys.is_discrete()) {
    if (sys.D().cwiseAbs().maxCoeff() > 0.0) return kInf;
    const MatrixXd P = solve_continuous_lyapunov(sys.A(), BBt);
    return std::sqrt(std::max(0.0, (sys.C() * P * sys.C().transpose()).trace()));
  }
  const MatrixXd P = solve_discrete_lyapunov(sys.A(), BBt);
  return std::sqrt(std::max(0.0, (sys.C() * P * sys.C().transpose() + sys.D() * sys.D().transpose()).trace()));
}

}  // namespace ambstudio::lti
