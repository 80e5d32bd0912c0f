#pragma once
// The LTI read-out of a state-space model: stability, poles, zeros, DC gain, norms and (SISO) classical
// margins. One function builds it as JSON for both `ambstudio-cli lti` and the GUI's model properties, so
// the two always show the same numbers. Keys and units: app/README.md, "lti".
#include <nlohmann/json.hpp>
#include <string>

#include "lti/state_space.hpp"

namespace ambstudio::reports {

/// The report of `model`. JSON has no inf or NaN: infinite or undefined numbers are null (the key's meaning
/// says which). For SISO models a NumericalFailure of the margins becomes `margins: null` plus
/// `margins_error`; any other NumericalFailure (e.g. a norm that does not converge) propagates.
nlohmann::json lti_report(const lti::StateSpace& model);

/// A few lines for people, from a report made by lti_report.
std::string lti_report_text(const nlohmann::json& report);

}  // namespace ambstudio::reports
