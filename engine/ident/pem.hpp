#pragma once
// Prediction-error refinement of an innovations model (reference section 3.6; Ljung, System
// Identification, ch. 7 and 10; MATLAB's pem/ssest), started from a subspace estimate.
//
// Criterion: V(θ) = (1/N) Σ_k Σ_i (ε_i[k] / σ_i)², ε the one-step prediction error (prediction focus) or the
// output error with K = 0 (simulation focus), σ_i the standard deviation of output i (fixed scaling, so
// that outputs in different units count alike and V is a normalised mean-square error).
// Parameterisation: all entries of A, B, C, (D), (K) and the initial state x0, restricted to data-driven
// local coordinates (McKelvey, Helmersson & Ribarits 2004): the directions orthogonal to the similarity
// orbit T⁻¹AT, T⁻¹B, CT, T⁻¹K, T⁻¹x0 at the start, which removes the n² redundant directions so that the
// Gauss–Newton matrix is regular and a covariance exists.
// Optimiser: Eigen's unsupported LevenbergMarquardt (Moré's MINPACK lmder). The Jacobian is exact (the
// sensitivity recursion of the predictor) and is never stored: [J ε] is compressed to its triangular
// factor in chunks of samples (CompressedData), and the optimiser sees the equivalent problem of
// nθ + 1 residuals — same gradient, Gauss–Newton matrix and residual norm — so memory does not grow with N.
// The search runs on the signals scaled to unit spread (signal_scaling.hpp: the start model is taken to
// their units, the result and its covariance back), so that the local coordinates and the optimiser's steps
// do not depend on the units of the data.
#include <Eigen/Dense>
#include <string>

#include "ident/innovations_model.hpp"
#include "jobs/cancellation.hpp"

namespace ambstudio::ident {

enum class PemFocus {
  Prediction,  ///< minimise the one-step prediction error; K estimated; the plant may be unstable
  Simulation,  ///< minimise the output error, K = 0; the result is stable (an unstable start is stabilised)
};

struct PemOptions {
  PemFocus focus = PemFocus::Prediction;
  /// Criterion evaluations (each one pass over the data with the Jacobian).
  int max_evaluations = 60;
  /// Relative reduction of V and relative step below which the search stops (MINPACK ftol and xtol).
  double tolerance = 1e-7;
  /// Estimate x0 with the model (else x0 = 0).
  bool estimate_initial_state = true;
  /// Samples per chunk of the Jacobian compression.
  Eigen::Index chunk_rows = 512;
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
};

struct PemResult {
  InnovationsModel model;   ///< the refined model, or the start when the search did not lower V
  Eigen::VectorXd x0;       ///< its initial state for the estimation data
  double loss_before = 0;   ///< V of the start (with its least-squares x0)
  double loss_after = 0;    ///< V of the result (≤ loss_before)
  bool improved = false;    ///< false: the start was kept
  int evaluations = 0;
  int parameters = 0;       ///< free parameters (local coordinates)
  /// Covariance of vec(A), vec(B), vec(C), [vec(D)], [vec(K)], [x0] (column-major, in that order) in the local
  /// coordinates: σ̂² (JᵀJ)⁻¹ mapped to the entries (in the signals' units); empty when JᵀJ is singular at the
  /// result (then see note).
  Eigen::MatrixXd covariance;
  std::string covariance_note;
  std::string description;  ///< how it was obtained (focus, parameters, termination)
};

/// Refines `start` on the data (u: samples × inputs, y: samples × outputs). `feedthrough` makes D free
/// (else D stays as in the start). Throws InvalidInput for data that do not fit the model or hold fewer
/// output samples than parameters, NumericalFailure when the start's predictor is unstable in prediction
/// focus, ambstudio::Cancelled on cancellation.
PemResult pem_refine(const InnovationsModel& start, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                     bool feedthrough, const PemOptions& options = {});

const char* to_string(PemFocus f);

}  // namespace ambstudio::ident
