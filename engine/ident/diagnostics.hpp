#pragma once
// The diagnostics of one identification run (MATLAB's compare and resid beside the order choice) as a
// result of their own: the file `ambstudio-cli identify --diagnostics` writes (format "ambstudio.ident/1",
// README "Diagnostics file"), that `ambstudio-cli figure singular-values|compare|residuals` draws, and that
// the GUI's identification view shows — one computation and one JSON form for all three.
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ident/identify.hpp"

namespace ambstudio::ident {

inline constexpr const char* kDiagnosticsFormat = "ambstudio.ident/1";

struct IdentificationDiagnostics {
  std::string method, description;
  int order = 0;
  bool stable = false;
  // Order choice (subspace methods and PEM's start; all empty or 0 for ARX).
  Eigen::VectorXd singular_values;
  int proposed_order = 0;       ///< the largest-gap order (order_from_singular_values), 0 without singular values
  bool order_proposed = false;  ///< `order` is the proposed one (--order auto)
  std::vector<std::string> inputs, outputs;
  std::vector<std::string> output_units;  ///< SI symbol per output, "" = not known
  // Validation (compare): measured and model output, samples × outputs, at time[k] (seconds).
  int horizon = 0;  ///< 0 simulation, k ≥ 1 k-step prediction
  Eigen::VectorXd time;
  Eigen::MatrixXd measured, model;
  Eigen::VectorXd fit_percent, fit_percent_zero_state, r2, r2_zero_state;
  double r2_all = 0;
  // Residual tests (resid) of the one-step prediction errors on the validation data.
  int max_lag = 0;
  double band = 0;                                              ///< 99 % band 2.5758/√N
  std::vector<Eigen::VectorXd> autocorrelation;                 ///< [output](τ), τ = 0 … max_lag
  std::vector<std::vector<Eigen::VectorXd>> cross_correlation;  ///< [output][input](τ + max_lag), τ = −max_lag … max_lag
  std::vector<bool> white;                                      ///< [output]
  std::vector<std::vector<bool>> independent;                   ///< [output][input]
};

/// The diagnostics of `result` on the data it was validated on (`validation`, whose first sample is at
/// `start_time` seconds): its compare result as it stands, and analyse_residuals with 25 lags (fewer for a
/// record shorter than 52 samples). Output units are left unknown for the caller to fill.
IdentificationDiagnostics identification_diagnostics(const IdentificationResult& result, const IdentificationData& validation,
                                   double start_time = 0.0);

/// The file's JSON (README "Diagnostics file"); numbers lossless, so that reading it back gives the same bits.
nlohmann::json diagnostics_to_json(const IdentificationDiagnostics& d);
/// Reads it back; InvalidInput naming `where` and the field for another format or a field missing, of the
/// wrong type or size.
IdentificationDiagnostics diagnostics_from_json(const nlohmann::json& j, const std::string& where);

/// Writes the file atomically (InvalidInput for a path that cannot be written; nothing is left behind).
void write_diagnostics(const std::string& path, const IdentificationDiagnostics& d);
IdentificationDiagnostics read_diagnostics(const std::string& path);

}  // namespace ambstudio::ident
