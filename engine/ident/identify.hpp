#pragma once
// One identification run as the CLI's `identify` and the GUI run it: estimate on the estimation data with
// the chosen method, validate on the validation data, and a summary as JSON (app/README.md "identify").
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ident/arx.hpp"
#include "ident/identification_data.hpp"
#include "ident/pem.hpp"
#include "ident/subspace.hpp"
#include "ident/validation.hpp"

namespace ambstudio::ident {

enum class Method { N4sid, Moesp, Pem, Arx };

struct IdentificationRequest {
  Method method = Method::N4sid;
  /// State-space order (0 = proposed from the singular values); for ARX na = nb = order with delay 1
  /// (0 with feedthrough), for every channel.
  int order = 0;
  PemFocus focus = PemFocus::Prediction;  ///< PEM only
  bool feedthrough = false;
  int block_rows = 0;                     ///< subspace; 0 = automatic
  SubspaceWeighting weighting = SubspaceWeighting::Default;
  jobs::ProgressCallback progress;
  jobs::CancellationToken cancel;
};

struct IdentificationResult {
  InnovationsModel model;
  std::string method;                  ///< "n4sid", "moesp", "pem", "arx"
  int order = 0;                       ///< states of the model
  Eigen::VectorXd singular_values;     ///< subspace methods (and PEM's start); empty for ARX
  int proposed_order = 0;              ///< the singular values' largest-gap order (0 for ARX)
  bool order_proposed = false;         ///< the order is the proposed one (order 0 requested)
  std::optional<double> loss_before, loss_after;  ///< PEM's criterion V
  CompareResult validation;            ///< simulation (stable model) or 1-step prediction (unstable)
  bool stable = false;
  std::string description;
};

/// Estimates on `estimation` and validates on `validation` (the same signals). InvalidInput for data or
/// orders that cannot give the model, NumericalFailure for a singular problem.
IdentificationResult identify(const IdentificationData& estimation, const IdentificationData& validation,
                              const IdentificationRequest& request);

/// `order`, `method`, `stable`, `poles` ([re, im], z-plane), `fit_percent`, `fit_percent_zero_state`, `r2`
/// (per output), `r2_all` (3.7), `validation_horizon` (0 simulation, 1 one-step prediction),
/// `singular_values`, `proposed_order` (null for ARX), `loss` {`before`, `after`} (null unless PEM ran), `description`.
nlohmann::json summary_to_json(const IdentificationResult& r);

Method method_from_string(const std::string& text);
const char* to_string(Method m);

}  // namespace ambstudio::ident
