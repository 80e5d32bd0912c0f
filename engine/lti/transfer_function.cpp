#include "lti/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "lti/analysis.hpp"
#include "lti/frequency_response.hpp"
#include "lti/interconnect.hpp"

namespace ambstudio::lti {
namespace {

std::complex<double> polyval(const std::vector<double>& c, std::complex<double> x) {
  std::complex<double> v = 0.0;
  for (double a : c) v = v * x + a;
  return v;
}

std::vector<double> trim_leading_zeros(std::vector<double> c, double tol) {
  while (c.size() > 1 && std::abs(c.front()) <= tol) c.erase(c.begin());
  return c;
}

// A real factor of a polynomial: s + c0 (degree 1) or s² + c1 s + c0 (degree 2).
struct RealFactor {
  int degree = 1;
  double c1 = 0.0, c0 = 0.0;
};

// The real factors of the monic polynomial with these roots: a conjugate pair gives one quadratic, and the
// real roots are paired into quadratics too (in ascending order), leaving at most one linear factor.
std::vector<RealFactor> real_factors(const std::vector<std::complex<double>>& roots, const std::string& what) {
  std::vector<double> real;
  std::vector<std::complex<double>> upper, lower;
  for (const auto r : roots) {
    require(std::isfinite(r.real()) && std::isfinite(r.imag()), "zero-pole-gain", what + " must be finite");
    if (r.imag() == 0.0) real.push_back(r.real());
    else (r.imag() > 0 ? upper : lower).push_back(r);
  }
  std::vector<RealFactor> factors;
  for (const auto r : upper) {
    const auto partner = std::find_if(lower.begin(), lower.end(), [r](std::complex<double> q) {
      return std::abs(q - std::conj(r)) <= 1e-9 * std::max(1.0, std::abs(r));
    });
    require(partner != lower.end(), "zero-pole-gain",
            what + " " + format_number(r.real()) + "+" + format_number(r.imag()) +
                "j has no complex conjugate (a real system needs both)");
    lower.erase(partner);
    factors.push_back({2, -2 * r.real(), std::norm(r)});
  }
  require(lower.empty(), "zero-pole-gain", what + " with negative imaginary part have no complex conjugate");
  std::sort(real.begin(), real.end());
  for (std::size_t k = 0; k + 1 < real.size(); k += 2) factors.push_back({2, -(real[k] + real[k + 1]), real[k] * real[k + 1]});
  if (real.size() % 2 == 1) factors.push_back({1, 0.0, -real.back()});
  return factors;
}

// √|c0| (second order) or |c0| (first order); 1 for a root at 0.
double natural_frequency(const RealFactor& f) {
  return f.c0 == 0.0 ? 1.0 : f.degree == 1 ? std::abs(f.c0) : std::sqrt(std::abs(f.c0));
}

// The section num(s)/den(s) / scale with a monic den of degree 1 or 2 and a monic num of lower or equal
// degree (none: num = 1), where scale = |num/den| at the natural frequency w of den (√|a0|, or |a0| for
// first order; 1 for a root at 0): every section has unit gain there, so that the signals between sections
// stay of the order of the input whatever the spread of the roots (the gain takes the product of the
// scales). Second order: x1' = w x2, x2' = −(a0/w) x1 − a1 x2 + w u, whose entries scale with w rather than
// with a0 = w², as in the controllable canonical form; first order x' = −a0 x + w u. Below w the states are
// of the order of the input.
StateSpace section(const RealFactor& den, const RealFactor* num, double& scale) {
  const double b2 = num && num->degree == 2 ? 1.0 : 0.0;
  const double b1 = !num ? 0.0 : num->degree == 2 ? num->c1 : 1.0, b0 = num ? num->c0 : 1.0;
  const double w = natural_frequency(den);
  const std::complex<double> s(0.0, w);
  const std::complex<double> den_at = den.degree == 1 ? s + den.c0 : s * s + den.c1 * s + den.c0;
  scale = std::abs((b2 * s * s + b1 * s + b0) / den_at);
  if (!(scale > 0.0 && std::isfinite(scale))) scale = 1.0;  // a zero at w (a notch): no normalization
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(den.degree, 1), D(1, 1);
  B(den.degree - 1, 0) = w;
  if (den.degree == 1) {
    D(0, 0) = b1 / scale;
    return StateSpace(Eigen::MatrixXd::Constant(1, 1, -den.c0), B,
                      Eigen::MatrixXd::Constant(1, 1, (b0 - b1 * den.c0) / w / scale), D);
  }
  Eigen::MatrixXd A(2, 2), C(1, 2);
  A << 0.0, w, -den.c0 / w, -den.c1;
  C << (b0 - b2 * den.c0) / (w * w) / scale, (b1 - b2 * den.c1) / w / scale;
  D(0, 0) = b2 / scale;
  return StateSpace(A, B, C, D);
}

bool stable_point(std::complex<double> p, bool discrete) { return discrete ? std::abs(p) < 1.0 : p.real() < 0.0; }

// Compares a converted SISO model with the state-space channel on a log grid spanning its dynamics.
template <class F>
ConversionQuality assess(const StateSpace& channel, F&& converted, const std::vector<std::complex<double>>& new_poles) {
  ConversionQuality q;
  const bool disc = channel.is_discrete();
  int stable_ss = 0, stable_new = 0;
  for (auto p : poles(channel)) stable_ss += stable_point(p, disc);
  for (auto p : new_poles) stable_new += stable_point(p, disc);
  q.stability_preserved = stable_ss == stable_new;

  // Grid from a decade below the slowest to a decade above the fastest pole; poles at the origin
  // (integrators, |p| at rounding level) set no lower limit.
  std::vector<double> rates;
  for (auto p : poles(channel))
    rates.push_back(disc ? std::abs(std::log(std::abs(p) > 0 ? p : 1e-300)) / channel.Ts() : std::abs(p));
  double fastest = 1.0;
  for (double w : rates) fastest = std::max(fastest, w);
  double wmin = 1e-3, wmax = 1e3;
  for (double w : rates)
    if (w > 1e-9 * fastest) wmin = std::min(wmin, w / 10), wmax = std::max(wmax, w * 10);
  if (disc) wmax = std::min(wmax, 0.999 * std::numbers::pi / channel.Ts()), wmin = std::min(wmin, wmax / 1e3);
  const TransferMatrixEvaluator G(channel);
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const double w = wmin * std::pow(wmax / wmin, double(k) / (n - 1));
    const std::complex<double> pt = disc ? std::polar(1.0, w * channel.Ts()) : std::complex<double>(0, w);
    std::complex<double> ref;
    try {
      ref = G.at(pt)(0, 0);
    } catch (const NumericalFailure&) {
      continue;  // a pole on the grid: neither form has a finite value there
    }
    const double err = std::abs(converted(pt) - ref) / std::max(std::abs(ref), 1e-300);
    q.max_relative_error = std::max(q.max_relative_error, err);
  }
  std::ostringstream w;
  if (!q.stability_preserved)
    w << "the converted model's poles are not on the same side of the stability boundary as the state-space "
         "model's (reference section 3.7.2): use the state-space model for analysis. ";
  if (q.max_relative_error > 1e-6)
    w << "ill-conditioned conversion: frequency response differs from the state-space model by up to "
      << q.max_relative_error * 100 << " %.";
  q.warning = w.str();
  return q;
}

}  // namespace

std::complex<double> TransferFunction::operator()(std::complex<double> x) const {
  return polyval(num, x) / polyval(den, x);
}

std::complex<double> ZeroPoleGain::operator()(std::complex<double> x) const {
  std::complex<double> v = gain;
  for (auto z : zeros) v *= (x - z);
  for (auto p : poles) v /= (x - p);
  return v;
}

std::vector<double> poly_from_roots(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<double>> c{1.0};
  for (auto r : roots) {
    c.push_back(0.0);
    for (size_t k = c.size() - 1; k > 0; --k) c[k] -= r * c[k - 1];
  }
  std::vector<double> out;
  for (auto a : c) out.push_back(a.real());
  return out;
}

std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& coefficients) {
  const auto c = trim_leading_zeros(coefficients, 0.0);
  require(!c.empty() && c.front() != 0.0, "polynomial_roots", "the polynomial is zero");
  const int n = static_cast<int>(c.size()) - 1;
  if (n == 0) return {};
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) M(0, j) = -c[j + 1] / c[0];
  for (int i = 1; i < n; ++i) M(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(M, false);
  return {es.eigenvalues().begin(), es.eigenvalues().end()};
}

Converted<TransferFunction> to_transfer_function(const StateSpace& sys, int output, int input) {
  const StateSpace ch = sys.select({output}, {input});
  const auto p = poles(ch);
  TransferFunction tf;
  tf.Ts = sys.Ts();
  tf.den = poly_from_roots(p);
  // C(sI − A)⁻¹B = det(sI − A + B C) − det(sI − A) for rank-one B C (matrix determinant lemma).
  const StateSpace closed(ch.A() - ch.B() * ch.C(), ch.B(), ch.C(), ch.D(), ch.Ts());
  const auto q = poly_from_roots(poles(closed));
  tf.num.resize(tf.den.size());
  for (size_t k = 0; k < tf.den.size(); ++k) tf.num[k] = q[k] - tf.den[k] + ch.D()(0, 0) * tf.den[k];
  const double scale = *std::max_element(tf.num.begin(), tf.num.end(), [](double a, double b) {
    return std::abs(a) < std::abs(b);
  });
  tf.num = trim_leading_zeros(tf.num, 1e-12 * std::abs(scale));
  Converted<TransferFunction> r{tf, {}};
  r.quality = assess(ch, [&](std::complex<double> x) { return r.value(x); }, polynomial_roots(tf.den));
  return r;
}

Converted<ZeroPoleGain> to_zero_pole_gain(const StateSpace& sys, int output, int input) {
  const StateSpace ch = sys.select({output}, {input});
  ZeroPoleGain z;
  z.Ts = sys.Ts();
  z.poles = poles(ch);
  z.zeros = transmission_zeros(ch);
  // The gain follows from one evaluation at a point that is neither a pole nor a zero.
  const TransferMatrixEvaluator G(ch);
  double radius = 1.0;
  for (auto v : z.poles) radius = std::max(radius, 2.0 * std::abs(v) + 1.0);
  for (auto v : z.zeros) radius = std::max(radius, 2.0 * std::abs(v) + 1.0);
  const std::complex<double> pt = std::polar(radius, 0.7);
  z.gain = 1.0;
  z.gain = (G.at(pt)(0, 0) / z(pt)).real();
  Converted<ZeroPoleGain> r{z, {}};
  r.quality = assess(ch, [&](std::complex<double> x) { return r.value(x); }, z.poles);
  return r;
}

StateSpace to_state_space(const ZeroPoleGain& zpk) {
  require(zpk.Ts == 0.0, "zero-pole-gain", "only continuous models are realized as sections (Ts = 0)");
  std::string counts = "improper: ";
  counts += std::to_string(zpk.zeros.size());
  counts += " zeros and ";
  counts += std::to_string(zpk.poles.size());
  require(zpk.zeros.size() <= zpk.poles.size(), "zero-pole-gain", counts + " poles");
  require(std::isfinite(zpk.gain), "zero-pole-gain", "the gain must be finite");
  std::vector<RealFactor> dens = real_factors(zpk.poles, "poles"), nums = real_factors(zpk.zeros, "zeros");
  // Each numerator factor goes with the free denominator factor nearest to it in natural frequency (as
  // scipy's zpk2sos pairs roots), so that a section's own zeros and poles largely compensate and no section
  // attenuates what the next must restore. Quadratic numerators first, with quadratic denominators (there are
  // never fewer of those: the zeros are at most as many as the poles and at most one factor of each is
  // linear), then the linear one, with any free denominator.
  std::stable_sort(nums.begin(), nums.end(), [](const RealFactor& a, const RealFactor& b) { return a.degree > b.degree; });
  std::vector<const RealFactor*> num_of(dens.size(), nullptr);
  for (const RealFactor& n : nums) {
    std::size_t best = dens.size();
    for (std::size_t d = 0; d < dens.size(); ++d) {
      if (num_of[d] != nullptr || dens[d].degree < n.degree) continue;
      if (best == dens.size() || std::abs(std::log(natural_frequency(dens[d]) / natural_frequency(n))) <
                                     std::abs(std::log(natural_frequency(dens[best]) / natural_frequency(n))))
        best = d;
    }
    num_of[best] = &n;
  }
  double gain = zpk.gain;
  StateSpace sys = StateSpace::gain(Eigen::MatrixXd::Constant(1, 1, 1.0));
  for (std::size_t d = 0; d < dens.size(); ++d) {
    double scale = 1.0;
    sys = series(sys, section(dens[d], num_of[d], scale));
    gain *= scale;
  }
  require(std::isfinite(gain), "zero-pole-gain", "the gain of the normalized sections overflows");
  return series(sys, StateSpace::gain(Eigen::MatrixXd::Constant(1, 1, gain)));
}

StateSpace to_state_space(const TransferFunction& tf) {
  const auto den = trim_leading_zeros(tf.den, 0.0);
  const auto num = trim_leading_zeros(tf.num, 0.0);
  require(!den.empty() && den.front() != 0.0, "transfer function", "denominator is zero");
  require(num.size() <= den.size(), "transfer function", "improper (numerator degree exceeds denominator degree)");
  const int n = static_cast<int>(den.size()) - 1;
  std::vector<double> a(n + 1), b(n + 1, 0.0);
  for (int k = 0; k <= n; ++k) a[k] = den[k] / den[0];
  for (size_t k = 0; k < num.size(); ++k) b[n + 1 - num.size() + k] = num[k] / den[0];
  // Observable canonical form: x' = A x + B u, y = x1 + b0 u, with B_k = b_k − b0·a_k.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B(n, 1), C = Eigen::MatrixXd::Zero(1, n), D(1, 1);
  for (int i = 0; i < n; ++i) {
    A(i, 0) = -a[i + 1];
    if (i + 1 < n) A(i, i + 1) = 1.0;
    B(i, 0) = b[i + 1] - b[0] * a[i + 1];
  }
  if (n > 0) C(0, 0) = 1.0;
  D(0, 0) = b[0];
  return StateSpace(A, B, C, D, tf.Ts);
}

}  // namespace ambstudio::lti
