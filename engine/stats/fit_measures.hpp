#pragma once
// Model-based linearity measures (reference section 3.1.3).
#include <Eigen/Dense>

namespace ambstudio::stats {

/// Coefficient of determination (3.6) for one output, or its multivariate form (3.7) over the columns of
/// y and y_model (samples × outputs): 1 − Σ‖y − ŷ‖² / Σ‖y − ȳ‖².
double r_squared(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_model);

/// MATLAB's compare() fit: 100 · (1 − ‖y − ŷ‖ / ‖y − ȳ‖) per output column, in percent.
Eigen::VectorXd fit_percent(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_model);

/// Gain-based measure (3.8): spread(y) / spread(ŷ), with the standard deviation as the spread
/// (robust = true uses the interquartile range). 1 for a linear system matched by its model.
double gain_measure(const Eigen::VectorXd& y, const Eigen::VectorXd& y_model, bool robust = false);

/// Instantaneous gain (3.9) over consecutive windows of `window` samples: spread(y)/spread(u) per window.
Eigen::VectorXd windowed_gain(const Eigen::VectorXd& u, const Eigen::VectorXd& y, Eigen::Index window,
                              bool robust = false);

/// Least-squares hyperplane y = C u of (3.1)–(3.3) fitted to samples (rows) of U and Y, solved by a
/// column-pivoting QR (numerically the same as Ĉᵀ = U⁺ Y without forming (UᵀU)⁻¹).
struct Hyperplane {
  Eigen::MatrixXd C;          ///< outputs × inputs
  Eigen::VectorXd intercept;  ///< per output (zero unless fitted)
  double r_squared = 0;       ///< (3.7) of the fit: the fraction of output variance it explains
};
Hyperplane fit_hyperplane(const Eigen::MatrixXd& U, const Eigen::MatrixXd& Y, bool with_intercept = true);

}  // namespace ambstudio::stats
