#include "stats/fit_measures.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "stats/moments.hpp"

namespace ambstudio::stats {
namespace {

void check_pair(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const char* what) {
  require(a.rows() == b.rows() && a.cols() == b.cols(), what, "data and model output differ in size");
  require(a.rows() >= 2, what, "needs at least two samples");
  require(a.allFinite() && b.allFinite(), what, "values contain NaN or Inf");
}

double spread(const Eigen::VectorXd& x, bool robust) {
  return robust ? interquartile_range(x) : std::sqrt(variance(x));
}

}  // namespace

double r_squared(const Eigen::MatrixXd& y, const Eigen::MatrixXd& yh) {
  check_pair(y, yh, "r_squared");
  const Eigen::RowVectorXd ybar = y.colwise().mean();
  const double total = (y.rowwise() - ybar).squaredNorm();
  if (total == 0) throw NumericalFailure("r_squared: the measured output is constant");
  return (total - (y - yh).squaredNorm()) / total;
}

Eigen::VectorXd fit_percent(const Eigen::MatrixXd& y, const Eigen::MatrixXd& yh) {
  check_pair(y, yh, "fit_percent");
  Eigen::VectorXd f(y.cols());
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    const double d = (y.col(c).array() - y.col(c).mean()).matrix().norm();
    if (d == 0) throw NumericalFailure("fit_percent: output " + std::to_string(c + 1) + " is constant");
    f(c) = 100.0 * (1.0 - (y.col(c) - yh.col(c)).norm() / d);
  }
  return f;
}

double gain_measure(const Eigen::VectorXd& y, const Eigen::VectorXd& yh, bool robust) {
  check_pair(y, yh, "gain_measure");
  const double s = spread(yh, robust);
  if (s == 0) throw NumericalFailure("gain_measure: the model output has zero spread");
  return spread(y, robust) / s;
}

Eigen::VectorXd windowed_gain(const Eigen::VectorXd& u, const Eigen::VectorXd& y, Eigen::Index window, bool robust) {
  check_pair(u, y, "windowed_gain");
  require(window >= 8 && window <= u.size(), "windowed_gain", "window must be 8 samples or more and fit the record");
  const Eigen::Index n = u.size() / window;
  Eigen::VectorXd g(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double su = spread(u.segment(k * window, window), robust);
    if (su == 0) throw NumericalFailure("windowed_gain: the input is constant in window " + std::to_string(k + 1));
    g(k) = spread(y.segment(k * window, window), robust) / su;
  }
  return g;
}

Hyperplane fit_hyperplane(const Eigen::MatrixXd& U, const Eigen::MatrixXd& Y, bool with_intercept) {
  require(U.rows() == Y.rows(), "fit_hyperplane", "inputs and outputs differ in number of samples");
  require(U.rows() > U.cols() + 1, "fit_hyperplane", "needs more samples than dimensions (an overdetermined problem)");
  require(U.allFinite() && Y.allFinite(), "fit_hyperplane", "values contain NaN or Inf");
  Eigen::MatrixXd X = U;
  if (with_intercept) {
    X.conservativeResize(Eigen::NoChange, U.cols() + 1);
    X.col(U.cols()).setOnes();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < X.cols()) throw NumericalFailure("fit_hyperplane: the inputs are linearly dependent");
  const Eigen::MatrixXd Ct = qr.solve(Y);  // (3.2): Ĉᵀ = U⁺ Y
  Hyperplane h;
  h.C = Ct.topRows(U.cols()).transpose();
  h.intercept = with_intercept ? Eigen::VectorXd(Ct.row(U.cols()).transpose()) : Eigen::VectorXd::Zero(Y.cols());
  h.r_squared = r_squared(Y, X * Ct);
  return h;
}

}  // namespace ambstudio::stats
