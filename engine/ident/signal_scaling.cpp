#include "ident/signal_scaling.hpp"

#include <cmath>

namespace ambstudio::ident {
namespace {

InnovationsModel rescaled(const InnovationsModel& m, const Eigen::VectorXd& su, const Eigen::VectorXd& sy) {
  const lti::StateSpace& p = m.plant;
  const Eigen::VectorXd su_inv = su.cwiseInverse(), sy_inv = sy.cwiseInverse();
  lti::StateSpace g(p.A(), p.B() * su_inv.asDiagonal(), sy.asDiagonal() * p.C(),
                    sy.asDiagonal() * p.D() * su_inv.asDiagonal(), p.Ts());
  g.set_inputs(p.inputs());
  g.set_outputs(p.outputs());
  g.set_states(p.states());
  g.meta = p.meta;
  InnovationsModel r{g, m.K, m.noise_covariance};
  if (r.K.size() > 0) r.K = m.K * sy_inv.asDiagonal();
  if (r.noise_covariance.size() > 0) r.noise_covariance = sy.asDiagonal() * m.noise_covariance * sy.asDiagonal();
  return r;
}

}  // namespace

Eigen::VectorXd column_spreads(const Eigen::MatrixXd& x) {
  Eigen::VectorXd s(x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const auto col = x.col(c);
    const double sd = x.rows() > 0 ? std::sqrt((col.array() - col.mean()).square().mean()) : 0.0;
    const double size = x.rows() > 0 ? col.cwiseAbs().maxCoeff() : 0.0;
    s(c) = std::isfinite(sd) && sd > 1e-13 * size ? sd : 1.0;
  }
  return s;
}

SignalScaling SignalScaling::of(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
  return {column_spreads(u), column_spreads(y)};
}

Eigen::MatrixXd SignalScaling::scaled_inputs(const Eigen::MatrixXd& u_signal) const {
  return u_signal * u.cwiseInverse().asDiagonal();
}

Eigen::MatrixXd SignalScaling::scaled_outputs(const Eigen::MatrixXd& y_signal) const {
  return y_signal * y.cwiseInverse().asDiagonal();
}

InnovationsModel SignalScaling::to_signal_units(const InnovationsModel& scaled) const { return rescaled(scaled, u, y); }

InnovationsModel SignalScaling::to_scaled_units(const InnovationsModel& model) const {
  return rescaled(model, u.cwiseInverse(), y.cwiseInverse());
}

}  // namespace ambstudio::ident
