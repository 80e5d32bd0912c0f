#include "discrepancy/selection_rule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/message_text.hpp"

namespace ambstudio::discrepancy {

ErrorMeasures error_measures(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_model, Eigen::Index skip) {
  const Eigen::Index n = y.rows() - skip;
  ErrorMeasures e;
  e.nrmse.resize(y.cols()), e.r2.resize(y.cols()), e.rms.resize(y.cols());
  for (Eigen::Index i = 0; i < y.cols(); ++i) {
    const Eigen::VectorXd yi = y.col(i).tail(n), err = yi - y_model.col(i).tail(n);
    const double spread = (yi.array() - yi.mean()).matrix().norm();
    e.nrmse[i] = spread > 0 ? err.norm() / spread : std::numeric_limits<double>::infinity();
    e.r2[i] = 1 - e.nrmse[i] * e.nrmse[i];
    e.rms[i] = err.norm() / std::sqrt(static_cast<double>(n));
  }
  e.combined = std::sqrt(e.nrmse.squaredNorm() / static_cast<double>(y.cols()));
  return e;
}

double information_criterion(const ErrorMeasures& e, Eigen::Index samples, int parameters) {
  return static_cast<double>(samples) * std::log(std::max(e.combined * e.combined, 1e-300)) + 2.0 * parameters;
}

std::string rejection(const ErrorMeasures& before, const ErrorMeasures& after, Eigen::Index samples, int parameters,
                      int added, double min_improvement) {
  if (!(after.combined < 1)) return "rejected: explains no more of the output than its mean (NRMSE ≥ 1)";
  const double change =
      information_criterion(after, samples, parameters + added) - information_criterion(before, samples, parameters);
  if (change >= 0) return "rejected: the criterion does not improve (ΔAIC " + format_number(change, 4) + ")";
  if (after.combined / before.combined > 1 - min_improvement)
    return "rejected: cuts the validation NRMSE by less than " + format_number(100 * min_improvement, 3) + " %";
  return "";
}

}  // namespace ambstudio::discrepancy
