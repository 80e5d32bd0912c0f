#pragma once
// Model validation on data (MATLAB's compare and resid; reference (3.6), (3.7)):
//   fit % per output = 100 (1 − ‖y − ŷ‖ / ‖y − ȳ‖) (NRMSE fit, stats::fit_percent),
//   R² per output (3.6) and over all outputs (3.7) (stats::r_squared),
// with the initial state estimated from the validation data by least squares (compare's default) and with
// x0 = 0 beside it — for a lightly damped system the unknown initial state alone can cost several points.
// For unstable models a k-step-ahead prediction replaces the simulation (horizon k); the residual tests use
// the one-step prediction errors.
#include <Eigen/Dense>
#include <vector>

#include "ident/innovations_model.hpp"

namespace ambstudio::ident {

/// Least-squares x0 of y ≈ C Aᵏ x0 + (response to u from x0 = 0) over the whole record, each output weighted by
/// 1/σ of its samples (column_spreads: the estimate, and so every output's fit, is the same in any units),
/// accumulated in chunks (CompressedData). For a model that diverges (|λ| > 1), rows are used until ‖W C Aᵏ‖
/// passes 1e12 ‖W C‖.
/// Directions of x0 the output does not see (a non-minimal model) get the minimum-norm solution (zero).
Eigen::VectorXd estimate_initial_state(const lti::StateSpace& sys, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y);

struct CompareOptions {
  /// 0 = simulation (infinite horizon); k ≥ 1 = k-step-ahead prediction through the innovations gain.
  int horizon = 0;
};

struct CompareResult {
  Eigen::MatrixXd y_model;                 ///< samples × outputs, with the estimated initial state
  Eigen::VectorXd x0;                      ///< the estimated initial state (of the plant, or the predictor for k ≥ 1)
  Eigen::VectorXd fit_percent;             ///< per output, estimated x0
  Eigen::VectorXd fit_percent_zero_state;  ///< per output, x0 = 0
  Eigen::VectorXd r2;                      ///< (3.6) per output, estimated x0 (a fraction, 1 = perfect)
  Eigen::VectorXd r2_zero_state;
  double r2_all = 0;                       ///< (3.7) over all outputs, estimated x0
  int horizon = 0;
};

/// Simulated (or k-step predicted) output of `model` for the data and its fit measures.
CompareResult compare(const InnovationsModel& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                      const CompareOptions& options = {});

/// ŷ[t | t − k]: the one-step predictor up to t − k, then the plant alone for k − 1 steps. x0 is the
/// predictor's state at sample 0.
Eigen::MatrixXd predict(const InnovationsModel& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, int horizon,
                        const Eigen::VectorXd& x0);

struct ResidualAnalysis {
  Eigen::MatrixXd residuals;  ///< one-step prediction errors, samples × outputs (x0 estimated)
  int max_lag = 0;
  /// autocorrelation[i](τ), τ = 0 … max_lag, of output i's residual, normalised (τ = 0 gives 1)
  std::vector<Eigen::VectorXd> autocorrelation;
  /// cross_correlation[i][j](τ + max_lag), τ = −max_lag … max_lag: residual i at t + τ with input j at t,
  /// normalised by the two standard deviations
  std::vector<std::vector<Eigen::VectorXd>> cross_correlation;
  double band = 0;  ///< 99 % band 2.5758/√N of each lag under whiteness and independence (for plots)
  /// Per output: the portmanteau test N Σ_{τ=1}^{M} r(τ)² < χ²₀.₉₉(M) (Ljung, System Identification, 16.6),
  /// one verdict over all lags (41 lags each inside a 99 % band would fail a third of white records).
  std::vector<bool> white;
  /// [output][input]: N Σ_τ r_eu(τ)² < χ²₀.₉₉(2M + 1), exact for a white input (else a guide, as resid's plot).
  std::vector<std::vector<bool>> independent;
};

/// MATLAB's resid: whiteness of the one-step prediction errors and their independence of the inputs.
ResidualAnalysis analyse_residuals(const InnovationsModel& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                                   int max_lag = 25);

}  // namespace ambstudio::ident
