#include "pipeline/controller_uncertainty.hpp"

#include <numeric>

#include "amb/position_controller.hpp"
#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "mu/block_structure.hpp"
#include "mu/mu_json.hpp"

namespace ambstudio::pipeline {

PidGains PidGains::of(const amb::SystemParameters& s) { return {s.kp, s.ki, s.kd, 1.0 / s.control_frequency}; }

lti::StateSpace UncertainLoop::n11() const {
  std::vector<int> channels(uncertainty_channels);
  std::iota(channels.begin(), channels.end(), 0);
  return M.select(channels, channels);
}

void check_pid_variations(const std::vector<validate::ParameterVariation>& variations, const PidGains& g) {
  require(!variations.empty(), "controller uncertainty", "expected at least one varied gain (kp, ki or kd)");
  for (std::size_t k = 0; k < variations.size(); ++k) {
    const std::string& key = variations[k].key;
    for (std::size_t j = 0; j < k; ++j) require(variations[j].key != key, "controller uncertainty", "'" + key + "' is varied twice");
    require(key == "kp" || key == "ki" || key == "kd", "controller uncertainty",
            "'" + key + "': expected a PID gain, kp (K_P), ki (K_I) or kd (K_D)");
    require(key != "ki" || g.ki != 0, "controller uncertainty", "ki is 0 (a PD controller): there is no integral gain to vary");
  }
}

UncertainLoop controller_uncertainty_loop(AmbLoopModels models, const PidGains& g, const std::vector<validate::ParameterVariation>& variations) {
  check_pid_variations(variations, g);
  const double T = g.sample_period_s;
  const lti::StateSpace pid = amb::pid_state_space(g.kp, g.ki, g.kd, T);
  const int n = pid.num_states(), per_axis = n / 2, v = static_cast<int>(variations.size());
  // The PID's own rows plus two z rows per varied gain; its inputs e plus two w inputs per varied gain.
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, 2 + 2 * v), C = Eigen::MatrixXd::Zero(2 + 2 * v, n),
                  D = Eigen::MatrixXd::Zero(2 + 2 * v, 2 + 2 * v);
  B.leftCols(2) = pid.B();
  C.topRows(2) = pid.C();
  D.topLeftCorner(2, 2) = pid.D();
  std::vector<lti::Signal> inputs = {{"e_x", "m"}, {"e_y", "m"}}, outputs = {{"u_x", "A"}, {"u_y", "A"}};
  UncertainLoop r;
  for (int k = 0; k < v; ++k) {
    const std::string& key = variations[k].key;
    const double P = variations[k].relative;
    for (int a = 0; a < 2; ++a) {
      const int z = 2 + 2 * k + a, e = a, previous = per_axis * a + per_axis - 1;
      const std::string axis = a == 0 ? "x" : "y";
      if (key == "kp") D(z, e) = P * g.kp;
      if (key == "ki") C(z, previous - 1) = P * g.ki, D(z, e) = P * g.ki * T;
      if (key == "kd") C(z, previous) = -P * g.kd / T, D(z, e) = P * g.kd / T;
      D(a, 2 + 2 * k + a) = 1;  // u += w
      inputs.push_back({"w_" + key + "_" + axis, "A"});
      outputs.push_back({"z_" + key + "_" + axis, "A"});
    }
    r.blocks += (k ? ",r2" : "r2");
  }
  lti::StateSpace controller(pid.A(), B, C, D, T);
  controller.set_inputs(inputs);
  controller.set_outputs(outputs);
  controller.set_states(pid.states());
  models.controller = controller;
  r.M = close_amb_loop(models);
  r.uncertainty_channels = 2 * v;
  return r;
}

ControllerUncertaintyStudy controller_uncertainty_study(const AmbLoopModels& models, const PidGains& gains,
                                                        const std::vector<validate::ParameterVariation>& variations,
                                                        const std::string& source, const jobs::CancellationToken& cancel) {
  ControllerUncertaintyStudy s{controller_uncertainty_loop(models, gains, variations), {}};
  require(lti::is_stable(close_amb_loop(models)), "controller uncertainty", "the nominal loop is not stable: there is no margin");
  mu::MuSweepOptions o;
  o.fmin_hz = 0.1, o.fmax_hz = 0.5 / gains.sample_period_s;
  o.cancel = cancel;
  s.mu = mu::mu_study_json(s.loop.n11(), mu::BlockStructure::parse(s.loop.blocks), o);
  s.mu["source"] = source;
  return s;
}

nlohmann::json study_summary(const ControllerUncertaintyStudy& s) {
  nlohmann::json j = {{"blocks", s.loop.blocks}};
  for (const char* key : {"mu_upper_peak", "mu_lower_peak", "peak_frequency_hz", "margin", "exact_margin"})
    j[key] = s.mu.contains(key) ? s.mu[key] : nlohmann::json(nullptr);
  return j;
}

}  // namespace ambstudio::pipeline
