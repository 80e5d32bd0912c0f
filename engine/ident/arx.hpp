#pragma once
// MIMO ARX by linear least squares (Ljung, System Identification, (4.7), (7.34); MATLAB's arx), with orders
// and delays per channel:
//   y_i[t] + Σ_j Σ_{k=1}^{na_ij} a_ijk y_j[t−k] = Σ_j Σ_{k=0}^{nb_ij−1} b_ijk u_j[t − nk_ij − k] + e_i[t]
// Each output's equation is its own regression, accumulated in chunks (CompressedData). ARX is the
// reference's choice for direct closed-loop identification of unstable plants (section 3.6): its predictor
// is a finite impulse response, stable whatever the plant. The regressions run on the signals scaled to unit
// spread (signal_scaling.hpp: the rank test is relative to the largest regressor); the coefficients are
// returned in the signals' units.
#include <Eigen/Dense>
#include <vector>

#include "ident/innovations_model.hpp"

namespace ambstudio::ident {

struct ArxOrders {
  Eigen::MatrixXi na;  ///< outputs × outputs: lags of y_j in the equation of y_i
  Eigen::MatrixXi nb;  ///< outputs × inputs: number of u_j coefficients (0 = u_j absent)
  Eigen::MatrixXi nk;  ///< outputs × inputs: delay of u_j in samples (0 = direct feedthrough)
  /// The same na, nb, nk for every channel (MATLAB's arx(data, [na nb nk]) with scalars).
  static ArxOrders uniform(int outputs, int inputs, int na, int nb, int nk);
};

struct ArxModel {
  ArxOrders orders;
  /// a[k − 1](i, j) = a_ijk, k = 1 … max na (zero beyond a channel's order)
  std::vector<Eigen::MatrixXd> a;
  /// b[k](i, j) = coefficient of u_j[t − k], k = 0 … max(nk + nb − 1)
  std::vector<Eigen::MatrixXd> b;
  Eigen::MatrixXd noise_covariance;  ///< of the equation errors e
  double Ts = 1.0;

  /// The same model as an innovations state space: the state holds the past outputs and inputs the equations
  /// use (a non-minimal but exact realisation), K = [I; 0] feeds the equation error into the stored outputs.
  InnovationsModel to_innovations_model() const;
};

/// Throws InvalidInput for orders that do not fit the data (negative, no regressor, more parameters than
/// equations, NaN, constant inputs), NumericalFailure for a singular regression.
ArxModel arx(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const ArxOrders& orders, double Ts = 1.0);

}  // namespace ambstudio::ident
