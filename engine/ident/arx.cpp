#include "ident/arx.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "ident/compressed_data.hpp"
#include "ident/identification_data.hpp"
#include "ident/signal_scaling.hpp"

namespace ambstudio::ident {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

void check_orders(const ArxOrders& o, Index p, Index m) {
  require(o.na.rows() == p && o.na.cols() == p && o.nb.rows() == p && o.nb.cols() == m && o.nk.rows() == p &&
              o.nk.cols() == m,
          "ARX orders", "na must be outputs × outputs, nb and nk outputs × inputs");
  require(o.na.minCoeff() >= 0 && o.nb.minCoeff() >= 0 && o.nk.minCoeff() >= 0, "ARX orders",
          "orders and delays must be ≥ 0");
  for (Index i = 0; i < p; ++i)
    require(o.na.row(i).sum() + o.nb.row(i).sum() > 0, "ARX orders",
            "the equation of output " + std::to_string(i + 1) + " has no regressor");
}

Index max_lag(const ArxOrders& o) {
  Index lag = o.na.maxCoeff();
  for (Index i = 0; i < o.nb.rows(); ++i)
    for (Index j = 0; j < o.nb.cols(); ++j)
      if (o.nb(i, j) > 0) lag = std::max<Index>(lag, o.nk(i, j) + o.nb(i, j) - 1);
  return lag;
}

// Regressor row of output i's equation at time t: −y_j[t−k] (k = 1 … na_ij), then u_j[t−nk−k] (k = 0 … nb_ij−1).
void regressors(const ArxOrders& o, Index i, const MatrixXd& u, const MatrixXd& y, Index t, Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) {
  Index c = 0;
  for (Index j = 0; j < y.cols(); ++j)
    for (Index k = 1; k <= o.na(i, j); ++k) row(c++) = -y(t - k, j);
  for (Index j = 0; j < u.cols(); ++j)
    for (Index k = 0; k < o.nb(i, j); ++k) row(c++) = u(t - o.nk(i, j) - k, j);
}

// arx on signals of unit spread (SignalScaling): the regression's rank test is relative to its largest column.
ArxModel arx_scaled(const MatrixXd& u, const MatrixXd& y, const ArxOrders& o, double Ts) {
  const Index p = y.cols(), m = u.cols();
  const Index lag = max_lag(o);
  const Index widest = (o.na.rowwise().sum() + o.nb.rowwise().sum()).maxCoeff();
  check_identification_data({u, y, Ts, {}, {}}, lag + widest + 1, "ARX");
  const Index N = y.rows(), chunk = 4096;
  ArxModel model{o, std::vector<MatrixXd>(o.na.maxCoeff(), MatrixXd::Zero(p, p)),
                 std::vector<MatrixXd>(lag + 1, MatrixXd::Zero(p, m)), MatrixXd::Zero(p, p), Ts};
  MatrixXd errors(N - lag, p);
  for (Index i = 0; i < p; ++i) {
    const Index q = o.na.row(i).sum() + o.nb.row(i).sum();
    CompressedData acc(q + 1);
    MatrixXd rows(chunk, q + 1);
    for (Index t0 = lag; t0 < N; t0 += chunk) {
      const Index c = std::min(chunk, N - t0);
      for (Index r = 0; r < c; ++r) {
        regressors(o, i, u, y, t0 + r, rows.row(r).head(q));
        rows(r, q) = y(t0 + r, i);
      }
      acc.add_rows(rows.topRows(c));
    }
    const Eigen::VectorXd theta = solve_least_squares(acc.R().leftCols(q), acc.R().col(q), "ARX regression");
    Index c = 0;
    for (Index j = 0; j < p; ++j)
      for (Index k = 1; k <= o.na(i, j); ++k) model.a[k - 1](i, j) = theta(c++);
    for (Index j = 0; j < m; ++j)
      for (Index k = 0; k < o.nb(i, j); ++k) model.b[o.nk(i, j) + k](i, j) = theta(c++);
    Eigen::RowVectorXd row(q);
    for (Index t = lag; t < N; ++t) {
      regressors(o, i, u, y, t, row);
      errors(t - lag, i) = y(t, i) - row.dot(theta);
    }
  }
  model.noise_covariance = errors.transpose() * errors / double(errors.rows());
  return model;
}

}  // namespace

ArxOrders ArxOrders::uniform(int outputs, int inputs, int na, int nb, int nk) {
  return {Eigen::MatrixXi::Constant(outputs, outputs, na), Eigen::MatrixXi::Constant(outputs, inputs, nb),
          Eigen::MatrixXi::Constant(outputs, inputs, nk)};
}

ArxModel arx(const MatrixXd& u, const MatrixXd& y, const ArxOrders& o, double Ts) {
  check_orders(o, y.cols(), u.cols());
  const SignalScaling sc = SignalScaling::of(u, y);
  ArxModel model = arx_scaled(sc.scaled_inputs(u), sc.scaled_outputs(y), o, Ts);
  // y_i/σ_i + Σ a'_ij y_j/σ_j = Σ b'_ij u_j/σu_j:  a_ij = σ_i a'_ij / σ_j, b_ij = σ_i b'_ij / σu_j.
  const Eigen::VectorXd su_inv = sc.u.cwiseInverse(), sy_inv = sc.y.cwiseInverse();
  for (auto& a : model.a) a = sc.y.asDiagonal() * a * sy_inv.asDiagonal();
  for (auto& b : model.b) b = sc.y.asDiagonal() * b * su_inv.asDiagonal();
  model.noise_covariance = sc.y.asDiagonal() * model.noise_covariance * sc.y.asDiagonal();
  return model;
}

InnovationsModel ArxModel::to_innovations_model() const {
  const Index p = noise_covariance.rows(), m = b.front().cols();
  const Index ly = static_cast<Index>(a.size()), lu = static_cast<Index>(b.size()) - 1;
  const Index n = p * ly + m * lu;
  // x[t] = [y[t−1]; …; y[t−ly]; u[t−1]; …; u[t−lu]];  y[t] = C x[t] + b₀ u[t] + e[t].
  MatrixXd C(p, n);
  for (Index k = 0; k < ly; ++k) C.middleCols(k * p, p) = -a[k];
  for (Index k = 1; k <= lu; ++k) C.middleCols(p * ly + (k - 1) * m, m) = b[k];
  MatrixXd A = MatrixXd::Zero(n, n), B = MatrixXd::Zero(n, m), K = MatrixXd::Zero(n, p);
  if (ly > 0) {
    A.topRows(p) = C;
    B.topRows(p) = b[0];
    K.topRows(p).setIdentity();
    A.block(p, 0, p * (ly - 1), p * (ly - 1)).setIdentity();
  }
  if (lu > 0) {
    B.middleRows(p * ly, m).setIdentity();
    A.block(p * ly + m, p * ly, m * (lu - 1), m * (lu - 1)).setIdentity();
  }
  return {lti::StateSpace(A, B, C, b[0], Ts), K, noise_covariance};
}

}  // namespace ambstudio::ident
