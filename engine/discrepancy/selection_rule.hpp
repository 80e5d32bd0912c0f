#pragma once
// The errors a model is scored by and the rule that accepts an effect (issue 12, step 5), shared by the LTI
// analysis (discrepancy_analysis.hpp) and the simulator-backed one (engine/pipeline): an effect is kept when it
//   - explains more of the validation output than its mean (combined NRMSE < 1),
//   - lowers Akaike's criterion N_v log V + 2k (V the mean over outputs of the squared validation NRMSE, k all
//     parameters added so far): a parameter must pay for itself,
//   - and cuts the validation NRMSE by at least `min_improvement`, so that a parameter that fits noise is not
//     kept for a criterion gain alone.
#include <Eigen/Dense>
#include <string>

namespace ambstudio::discrepancy {

struct ErrorMeasures {
  Eigen::VectorXd nrmse;  ///< per output ‖y − ŷ‖/‖y − ȳ‖ (a fraction; fit % = 100 (1 − nrmse))
  Eigen::VectorXd r2;     ///< (3.6) per output
  Eigen::VectorXd rms;    ///< per output, output units
  double combined = 0;    ///< √(mean nrmse²): what `gain` compares
};

/// The errors of y_model against y (samples × outputs), the first `skip` samples not scored.
ErrorMeasures error_measures(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_model, Eigen::Index skip);

/// N log V + 2k over `samples` scored samples.
double information_criterion(const ErrorMeasures& e, Eigen::Index samples, int parameters);

/// Why an effect that takes the errors from `before` to `after` with `added` parameters (on top of
/// `parameters`) cannot be accepted, or "" if it can.
std::string rejection(const ErrorMeasures& before, const ErrorMeasures& after, Eigen::Index samples, int parameters,
                      int added, double min_improvement);

}  // namespace ambstudio::discrepancy
