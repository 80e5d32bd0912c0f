#pragma once
// Signals scaled to unit spread, so that identification does not depend on the units of the data.
//
// Why: the estimators' rank decisions are relative — the persistence-of-excitation test and the minimum-norm
// solves of the subspace projections, the order's singular-value floor, the pivoting threshold of every
// least-squares regression (ARX, B/D, the state sequence), the Riccati equation's test of the noise
// covariance, PEM's local coordinates. A position in metres (≈ 10⁻⁶) beside a current in amperes (≈ 1) would
// count as zero in them. So subspace_identify, pem_refine and arx run on u σu⁻¹ and y σy⁻¹ (σ the standard
// deviation of each column about its mean; the mean itself stays, detrending is the user's choice) and return
// the model in the signals' units: then poles, fit % and R² per output are the same in any units.
//
// A column whose spread is zero or not finite keeps the scale 1: the data checks then report a constant
// input, a NaN or an Inf as before. So does a column whose spread is at the rounding level of its own values
// (≤ 10⁻¹³ of its largest magnitude): scaling would turn rounding noise into a unit-variance "excitation".
#include <Eigen/Dense>

#include "ident/innovations_model.hpp"

namespace ambstudio::ident {

/// The standard deviation of each column of `x` (1 for a constant, non-finite or rounding-level column).
Eigen::VectorXd column_spreads(const Eigen::MatrixXd& x);

struct SignalScaling {
  Eigen::VectorXd u;  ///< σ of each input column
  Eigen::VectorXd y;  ///< σ of each output column

  /// The spreads of the estimation data's columns.
  static SignalScaling of(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y);

  Eigen::MatrixXd scaled_inputs(const Eigen::MatrixXd& u_signal) const;   ///< u σu⁻¹
  Eigen::MatrixXd scaled_outputs(const Eigen::MatrixXd& y_signal) const;  ///< y σy⁻¹

  /// A model of the scaled signals in the signals' units: B σu⁻¹, σy C, σy D σu⁻¹, K σy⁻¹, σy Λ σy (same
  /// state, so A, poles and initial states are unchanged). Names, units and meta are kept.
  InnovationsModel to_signal_units(const InnovationsModel& scaled) const;
  /// The inverse: a model of the signals as a model of the scaled signals (e.g. PEM's start).
  InnovationsModel to_scaled_units(const InnovationsModel& model) const;
};

}  // namespace ambstudio::ident
