#include "lti/simulate.hpp"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/errors.hpp"
#include "lti/conversions.hpp"

namespace ambstudio::lti {
namespace {

using Eigen::MatrixXd;

// x[k+1] = Φ x[k] + G0 u[k] + G1 u[k+1] for a first-order hold, from
// exp([A B 0; 0 0 I/dt; 0 0 0]·dt) = [Φ Γ1 Γ2; …] with G0 = Γ1 − Γ2, G1 = Γ2.
struct FohDiscretization {
  MatrixXd Phi, G0, G1;
};

FohDiscretization foh(const StateSpace& s, double dt) {
  const Eigen::Index n = s.num_states(), m = s.num_inputs();
  MatrixXd M = MatrixXd::Zero(n + 2 * m, n + 2 * m);
  M.topLeftCorner(n, n) = s.A() * dt;
  M.block(0, n, n, m) = s.B() * dt;
  M.block(n, n + m, m, m).setIdentity();
  const MatrixXd E = M.exp();
  const MatrixXd G1 = E.block(0, n, n, m), G2 = E.block(0, n + m, n, m);
  return {E.topLeftCorner(n, n), G1 - G2, G2};
}

}  // namespace

SimulationResult lsim(const StateSpace& sys, const MatrixXd& u, const SimulationOptions& o) {
  const Eigen::Index n = sys.num_states(), m = sys.num_inputs(), p = sys.num_outputs(), N = u.rows();
  require(u.cols() == m, "lsim input", std::to_string(u.cols()) + " columns, expected " + std::to_string(m) + " (one per input)");
  require(u.allFinite(), "lsim input", "contains NaN or Inf");
  require(o.x0.size() == 0 || o.x0.size() == n, "lsim x0", "length " + std::to_string(o.x0.size()) + ", expected " + std::to_string(n));
  double dt = o.dt;
  if (sys.is_discrete()) {
    require(dt == 0.0 || std::abs(dt - sys.Ts()) <= 1e-12 * sys.Ts(), "lsim dt", "must equal the system's Ts");
    dt = sys.Ts();
  } else {
    require(std::isfinite(dt) && dt > 0.0, "lsim dt", "a continuous system needs a positive sample spacing");
  }

  MatrixXd Phi, G0, G1;
  if (sys.is_discrete()) {
    Phi = sys.A(), G0 = sys.B(), G1 = MatrixXd::Zero(n, m);
  } else if (o.hold == InputHold::ZeroOrderHold) {
    const StateSpace d = c2d(sys, dt);
    Phi = d.A(), G0 = d.B(), G1 = MatrixXd::Zero(n, m);
  } else {
    auto f = foh(sys, dt);
    Phi = f.Phi, G0 = f.G0, G1 = f.G1;
  }
  const bool has_g1 = !sys.is_discrete() && o.hold == InputHold::FirstOrderHold;

  // One product per step: [x⁺; y] = [Φ G0; C D] [x; u], on sample-contiguous columns (inputs × samples).
  MatrixXd S(n + p, n + m);
  S << Phi, G0, sys.C(), sys.D();
  const MatrixXd ut = u.transpose();
  MatrixXd yt(p, N), xt;
  if (o.keep_states) xt.resize(n, N);
  Eigen::VectorXd z(n + m), w(n + p);
  z.head(n) = o.x0.size() ? o.x0 : Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < N; ++k) {
    if (o.keep_states) xt.col(k) = z.head(n);
    z.tail(m) = ut.col(k);
    w.noalias() = S * z;
    if (has_g1 && k + 1 < N) w.head(n).noalias() += G1 * ut.col(k + 1);
    yt.col(k) = w.tail(p);
    z.head(n) = w.head(n);
  }
  SimulationResult r;
  r.y = yt.transpose();
  if (o.keep_states) r.x = xt.transpose();
  r.dt = dt;
  return r;
}

}  // namespace ambstudio::lti
