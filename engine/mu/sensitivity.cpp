#include "mu/sensitivity.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "lti/interconnect.hpp"
#include "lti/norms.hpp"

namespace ambstudio::mu {
namespace {

SensitivityPeak peak_of(const lti::StateSpace& S, const IsoZoneLimits& limits) {
  const lti::PeakGain g = lti::hinf_norm(S);
  SensitivityPeak p;
  p.peak_db = 20 * std::log10(g.value);
  p.frequency_hz = std::isfinite(g.peak_frequency_hz) ? g.peak_frequency_hz : 0.0;
  p.zone = iso_zone(p.peak_db, limits);
  return p;
}

// (I + L)⁻¹ as the negative feedback of the identity around L.
lti::StateSpace sensitivity(const lti::StateSpace& L) {
  const auto I = lti::StateSpace::gain(Eigen::MatrixXd::Identity(L.num_outputs(), L.num_outputs()), L.Ts());
  return lti::feedback(I, L);
}

}  // namespace

char iso_zone(double peak_db, const IsoZoneLimits& limits) {
  return peak_db < limits.ab_db ? 'A' : peak_db < limits.bc_db ? 'B' : peak_db < limits.cd_db ? 'C' : 'D';
}

SensitivityReport sensitivity_report(const lti::StateSpace& L, const IsoZoneLimits& limits) {
  require(L.num_inputs() == L.num_outputs(), "sensitivity: the loop L",
          "expected a square loop (as many outputs as inputs); it has " + std::to_string(L.num_outputs()) + " outputs and " +
              std::to_string(L.num_inputs()) + " inputs");
  require(limits.ab_db < limits.bc_db && limits.bc_db < limits.cd_db, "sensitivity: ISO zone limits",
          "expected A/B < B/C < C/D (dB)");
  const lti::StateSpace S = sensitivity(L);
  if (!lti::is_stable(S)) throw NumericalFailure("sensitivity: the closed loop (I + L)⁻¹ is unstable; its peak is no robustness measure");
  SensitivityReport r;
  r.limits = limits;
  r.mimo = peak_of(S, limits);
  for (int i = 0; i < L.num_outputs(); ++i) {
    const lti::StateSpace Si = sensitivity(L.select({i}, {i}));
    r.axes.push_back(lti::is_stable(Si) ? peak_of(Si, limits) : SensitivityPeak{INFINITY, 0, 'D'});
  }
  return r;
}

}  // namespace ambstudio::mu
