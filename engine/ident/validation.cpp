#include "ident/validation.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "ident/compressed_data.hpp"
#include "ident/signal_scaling.hpp"
#include "lti/simulate.hpp"
#include "stats/fit_measures.hpp"

namespace ambstudio::ident {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

void check_sizes(const lti::StateSpace& sys, const MatrixXd& u, const MatrixXd& y) {
  require(u.cols() == sys.num_inputs() && y.cols() == sys.num_outputs(), "validation",
          "the data have " + std::to_string(u.cols()) + " inputs and " + std::to_string(y.cols()) +
              " outputs, the model " + std::to_string(sys.num_inputs()) + " and " + std::to_string(sys.num_outputs()));
  require(u.rows() == y.rows() && y.rows() >= 2, "validation", "needs at least two samples of inputs and outputs");
  require(u.allFinite() && y.allFinite(), "validation", "the data contain NaN or Inf");
}

MatrixXd simulate_from(const lti::StateSpace& sys, const MatrixXd& u, const VectorXd& x0) {
  lti::SimulationOptions so;
  so.x0 = x0;
  return lti::lsim(sys, u, so).y;
}

VectorXd r2_per_output(const MatrixXd& y, const MatrixXd& yh) {
  VectorXd r(y.cols());
  for (Index c = 0; c < y.cols(); ++c) r(c) = stats::r_squared(y.col(c), yh.col(c));
  return r;
}

VectorXd normalised_xcorr(const VectorXd& a, const VectorXd& b, int max_lag, bool two_sided) {
  const VectorXd x = a.array() - a.mean(), z = b.array() - b.mean();
  const double scale = std::sqrt(x.squaredNorm() * z.squaredNorm());
  const Index N = x.size();
  VectorXd r(two_sided ? 2 * max_lag + 1 : max_lag + 1);
  for (int lag = two_sided ? -max_lag : 0; lag <= max_lag; ++lag) {
    const Index k = std::abs(lag), len = N - k;
    // Σ_t x[t + lag] z[t]
    const double sum = lag >= 0 ? x.tail(len).dot(z.head(len)) : x.head(len).dot(z.tail(len));
    r(two_sided ? lag + max_lag : lag) = scale > 0 ? sum / scale : 0.0;
  }
  return r;
}

// 99 % quantile of χ²(k) by the Wilson–Hilferty approximation (relative error below 1 % for k ≥ 5).
double chi2_99(int k) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1 - a + 2.3263 * std::sqrt(a), 3);
}

}  // namespace

VectorXd estimate_initial_state(const lti::StateSpace& sys, const MatrixXd& u, const MatrixXd& y) {
  check_sizes(sys, u, y);
  const Index n = sys.num_states(), p = sys.num_outputs();
  if (n == 0) return VectorXd(0);
  const MatrixXd e = y - simulate_from(sys, u, VectorXd::Zero(n));
  // Each output's rows weighted by 1/σ of that output: x0 then fits every output alike, whatever its unit, and
  // the fit % of one output does not depend on the units of another (SignalScaling).
  const VectorXd w = column_spreads(y).cwiseInverse();
  CompressedData acc(n + 1);
  const Index chunk = std::max<Index>(1, 4096 / p);
  MatrixXd rows(chunk * p, n + 1);
  MatrixXd CAk = w.asDiagonal() * sys.C();  // W C Aᵏ
  const double limit = 1e12 * std::max(1.0, CAk.norm());
  bool diverged = false;
  for (Index k0 = 0; k0 < y.rows() && !diverged; k0 += chunk) {
    Index c = 0;
    for (; c < chunk && k0 + c < y.rows() && !diverged; ++c) {
      rows.block(c * p, 0, p, n) = CAk;
      rows.block(c * p, n, p, 1) = w.asDiagonal() * e.row(k0 + c).transpose();
      CAk = (CAk * sys.A()).eval();
      diverged = !(CAk.norm() < limit);  // later rows would only add the rounding of a diverging response
    }
    acc.add_rows(rows.topRows(c * p));
  }
  // Minimum-norm solution: a non-minimal model (e.g. ARX's realisation) has unobservable directions of x0.
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(acc.R().leftCols(n));
  cod.setThreshold(1e-10);
  return cod.solve(acc.R().rightCols(1));
}

MatrixXd predict(const InnovationsModel& model, const MatrixXd& u, const MatrixXd& y, int horizon, const VectorXd& x0) {
  require(horizon >= 1, "predict", "the horizon must be ≥ 1 sample");
  const lti::StateSpace& g = model.plant;
  check_sizes(g, u, y);
  const Index N = y.rows(), n = g.num_states();
  const MatrixXd Abar = g.A() - model.K * g.C(), Bbar = g.B() - model.K * g.D();
  // filtered[t] = x̂[t | t − 1], the one-step predictor's state.
  MatrixXd filtered(n, N);
  VectorXd x = x0.size() == n ? x0 : VectorXd::Zero(n);
  for (Index t = 0; t < N; ++t) {
    filtered.col(t) = x;
    x = Abar * x + Bbar * u.row(t).transpose() + model.K * y.row(t).transpose();
  }
  MatrixXd yh(N, g.num_outputs());
  for (Index t = 0; t < N; ++t) {
    // x̂[t | t − k]: from x̂[t0 | t0 − 1] with t0 = t − k + 1 (or the start), then k − 1 plant steps.
    const Index t0 = std::max<Index>(0, t - horizon + 1);
    VectorXd xs = filtered.col(t0);
    for (Index j = t0; j < t; ++j) xs = g.A() * xs + g.B() * u.row(j).transpose();
    yh.row(t) = (g.C() * xs + g.D() * u.row(t).transpose()).transpose();
  }
  return yh;
}

CompareResult compare(const InnovationsModel& model, const MatrixXd& u, const MatrixXd& y, const CompareOptions& o) {
  require(o.horizon >= 0, "compare", "the horizon must be ≥ 0 (0 = simulation)");
  const lti::StateSpace& g = model.plant;
  check_sizes(g, u, y);
  CompareResult r;
  r.horizon = o.horizon;
  MatrixXd y0;
  if (o.horizon == 0) {
    r.x0 = estimate_initial_state(g, u, y);
    r.y_model = simulate_from(g, u, r.x0);
    y0 = simulate_from(g, u, VectorXd::Zero(g.num_states()));
  } else {
    MatrixXd uy(u.rows(), u.cols() + y.cols());
    uy << u, y;
    r.x0 = estimate_initial_state(model.predictor(), uy, y);
    r.y_model = predict(model, u, y, o.horizon, r.x0);
    y0 = predict(model, u, y, o.horizon, VectorXd::Zero(g.num_states()));
  }
  if (!r.y_model.allFinite() || !y0.allFinite())
    throw NumericalFailure("compare: the model's response is not finite over the validation data (unstable model: use a "
                           "k-step prediction horizon)");
  r.fit_percent = stats::fit_percent(y, r.y_model);
  r.fit_percent_zero_state = stats::fit_percent(y, y0);
  r.r2 = r2_per_output(y, r.y_model);
  r.r2_zero_state = r2_per_output(y, y0);
  r.r2_all = stats::r_squared(y, r.y_model);
  return r;
}

ResidualAnalysis analyse_residuals(const InnovationsModel& model, const MatrixXd& u, const MatrixXd& y, int max_lag) {
  check_sizes(model.plant, u, y);
  require(max_lag >= 1 && max_lag < y.rows() / 2, "residual analysis", "the lag count must be ≥ 1 and below half the samples");
  MatrixXd uy(u.rows(), u.cols() + y.cols());
  uy << u, y;
  const VectorXd x0 = estimate_initial_state(model.predictor(), uy, y);
  ResidualAnalysis a;
  a.residuals = y - predict(model, u, y, 1, x0);
  a.max_lag = max_lag;
  a.band = 2.5758 / std::sqrt(double(y.rows()));
  for (Index i = 0; i < y.cols(); ++i) {
    a.autocorrelation.push_back(normalised_xcorr(a.residuals.col(i), a.residuals.col(i), max_lag, false));
    const double N = double(y.rows());
    a.white.push_back(N * a.autocorrelation.back().tail(max_lag).squaredNorm() < chi2_99(max_lag));
    a.cross_correlation.emplace_back();
    a.independent.emplace_back();
    for (Index j = 0; j < u.cols(); ++j) {
      a.cross_correlation.back().push_back(normalised_xcorr(a.residuals.col(i), u.col(j), max_lag, true));
      a.independent.back().push_back(N * a.cross_correlation.back().back().squaredNorm() < chi2_99(2 * max_lag + 1));
    }
  }
  return a;
}

}  // namespace ambstudio::ident
