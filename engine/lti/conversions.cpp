#include "lti/conversions.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/errors.hpp"
#include "lti/analysis.hpp"

namespace ambstudio::lti {
namespace {

using Eigen::MatrixXd;

double tustin_constant(double Ts, double prewarp_hz) {
  require(prewarp_hz >= 0.0 && std::isfinite(prewarp_hz), "Tustin prewarp", "must be a non-negative frequency in Hz");
  if (prewarp_hz == 0.0) return 2.0 / Ts;
  const double w = 2.0 * std::numbers::pi * prewarp_hz;
  require(w * Ts < std::numbers::pi, "Tustin prewarp", "frequency must lie below the Nyquist frequency");
  return w / std::tan(w * Ts / 2.0);
}

StateSpace with_signals_of(const StateSpace& src, MatrixXd A, MatrixXd B, MatrixXd C, MatrixXd D, double Ts) {
  StateSpace s(std::move(A), std::move(B), std::move(C), std::move(D), Ts);
  s.set_inputs(src.inputs());
  s.set_outputs(src.outputs());
  s.set_states(src.states());
  s.meta = src.meta;
  return s;
}

// s = c (z − 1)/(z + 1) applied to (A, B, C, D): with M = (cI − A)⁻¹,
// Ad = M (cI + A), Bd = √(2c) M B, Cd = √(2c) C M, Dd = D + C M B (the symmetric balanced form).
StateSpace bilinear(const StateSpace& sys, double c, double Ts_out) {
  const Eigen::Index n = sys.num_states();
  const MatrixXd I = MatrixXd::Identity(n, n);
  Eigen::PartialPivLU<MatrixXd> lu(c * I - sys.A());
  if (n > 0 && std::abs(lu.determinant()) < 1e-300)
    throw NumericalFailure("Tustin: the system has a pole at s = 2/Ts; the transform is undefined");
  const double r = std::sqrt(2.0 * c);
  const MatrixXd M = lu.inverse();
  const MatrixXd MB = M * sys.B();
  return with_signals_of(sys, M * (c * I + sys.A()), r * MB, r * sys.C() * M, sys.D() + sys.C() * MB, Ts_out);
}

// Inverse: z = (c + s)/(c − s), with N = (I + Ad)⁻¹: A = c N (Ad − I), B = √(2c) N Bd,
// C = √(2c) Cd N, D = Dd − Cd N Bd.
StateSpace inverse_bilinear(const StateSpace& sys, double c) {
  const Eigen::Index n = sys.num_states();
  const MatrixXd I = MatrixXd::Identity(n, n);
  // Singular when a pole sits at z = −1, judged on the (balanced) poles: a rank test of I + Ad by its pivots
  // calls a badly scaled but regular matrix singular (a loop of metres and gains of 1e5 A/m).
  for (const auto& p : poles(sys))
    if (std::abs(p + 1.0) < 1e-10)
      throw NumericalFailure("inverse Tustin: the system has a pole at z = -1; it has no continuous equivalent");
  Eigen::PartialPivLU<MatrixXd> lu(I + sys.A());
  const double r = std::sqrt(2.0 * c);
  const MatrixXd N = lu.inverse();
  const MatrixXd NB = N * sys.B();
  return with_signals_of(sys, c * N * (sys.A() - I), r * NB, r * sys.C() * N, sys.D() - sys.C() * NB, 0.0);
}

}  // namespace

StateSpace c2d(const StateSpace& sys, double Ts, const ConversionOptions& options) {
  require(!sys.is_discrete(), "c2d", "the system is already discrete (Ts = " + std::to_string(sys.Ts()) + " s)");
  require(std::isfinite(Ts) && Ts > 0.0, "c2d", "sampling period must be positive (seconds)");
  if (options.method == Discretization::Tustin) return bilinear(sys, tustin_constant(Ts, options.prewarp_hz), Ts);
  const Eigen::Index n = sys.num_states(), m = sys.num_inputs();
  MatrixXd M = MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = sys.A() * Ts;
  M.topRightCorner(n, m) = sys.B() * Ts;
  const MatrixXd E = M.exp();
  return with_signals_of(sys, E.topLeftCorner(n, n), E.topRightCorner(n, m), sys.C(), sys.D(), Ts);
}

StateSpace d2c(const StateSpace& sys, const ConversionOptions& options) {
  require(sys.is_discrete(), "d2c", "the system is already continuous");
  const double Ts = sys.Ts();
  if (options.method == Discretization::Tustin) return inverse_bilinear(sys, tustin_constant(Ts, options.prewarp_hz));
  for (auto p : poles(sys)) {
    if (std::abs(p.imag()) <= 1e-12 * std::max(1.0, std::abs(p)) && p.real() <= 0.0) {
      std::ostringstream msg;
      msg << "d2c (zero-order hold): pole at z = " << p.real()
          << " lies on the closed negative real axis, which no continuous pole maps to (z = e^{sTs}); "
             "use Tustin or a higher sampling rate";
      throw NumericalFailure(msg.str());
    }
  }
  const Eigen::Index n = sys.num_states(), m = sys.num_inputs();
  MatrixXd M = MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = sys.A();
  M.topRightCorner(n, m) = sys.B();
  M.bottomRightCorner(m, m).setIdentity();
  const MatrixXd L = M.log() / Ts;
  return with_signals_of(sys, L.topLeftCorner(n, n), L.topRightCorner(n, m), sys.C(), sys.D(), 0.0);
}

}  // namespace ambstudio::lti
