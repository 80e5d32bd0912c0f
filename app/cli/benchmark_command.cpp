// `ambstudio-cli benchmark appendix-c`: the reference's benchmark stability problem (appendix C,
// example 6.4 of Phillips & Nagle) computed with the LTI core — stable gain range, oscillation at the
// limit, classical margins at K = 1, and the Tustin image (C.2) of the plant (C.1).
#include <CLI/CLI.hpp>
#include <cmath>
#include <sstream>

#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "io/atomic_file.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "lti/interconnect.hpp"
#include "lti/margins.hpp"
#include "lti/norms.hpp"
#include "lti/transfer_function.hpp"

namespace ambstudio::cli {
namespace {

lti::StateSpace closed_loop(const lti::StateSpace& plant, double K) {
  const auto gain = lti::StateSpace::gain(Eigen::MatrixXd::Constant(1, 1, K), plant.Ts());
  return lti::feedback(lti::series(gain, plant), lti::StateSpace::gain(Eigen::MatrixXd::Identity(1, 1), plant.Ts()));
}

// Largest K with a stable loop, by bisection on the closed-loop spectral radius (stable at K_lo).
double stability_limit(const lti::StateSpace& plant, double K_lo, double K_hi) {
  for (int i = 0; i < 200 && K_hi - K_lo > 1e-13 * K_hi; ++i) {
    const double K = 0.5 * (K_lo + K_hi);
    (lti::is_stable(closed_loop(plant, K)) ? K_lo : K_hi) = K;
  }
  return K_lo;
}

std::string polynomial_text(const std::vector<double>& c) {
  std::ostringstream s;
  const int n = static_cast<int>(c.size()) - 1;
  for (int k = 0; k <= n; ++k) {
    s << (k ? (c[k] < 0 ? " - " : " + ") : (c[k] < 0 ? "-" : "")) << std::abs(c[k]);
    if (n - k > 1) s << " s^" << n - k;
    if (n - k == 1) s << " s";
  }
  return s.str();
}

CommandResult appendix_c(const std::string& out_path) {
  const lti::StateSpace plant = lti::to_state_space(lti::TransferFunction{{0.368, 0.264}, {1.0, -1.368, 0.368}, 1.0});
  const double K_max = stability_limit(plant, 1.0, 10.0);
  const auto limit_poles = lti::poles(closed_loop(plant, K_max));
  double w_osc = 0;
  for (auto p : limit_poles) w_osc = std::max(w_osc, std::abs(std::arg(p)) / plant.Ts());
  const auto m = lti::margins(plant);
  lti::ConversionOptions tustin{lti::Discretization::Tustin, 0.0};
  const auto tf = lti::to_transfer_function(lti::d2c(plant, tustin));
  // Scale to the reference's presentation: denominator leading coefficient 171 as in (C.2).
  std::vector<double> num = tf.value.num, den = tf.value.den;
  const double scale = 171.0 / den[0];
  // Coefficients at rounding level (e.g. the exact zero of the integrator's constant term) print as 0.
  for (auto* poly : {&num, &den}) {
    double largest = 0;
    for (double& v : *poly) largest = std::max(largest, std::abs(v *= scale));
    for (double& v : *poly)
      if (std::abs(v) < 1e-12 * largest) v = 0.0;
  }
  const auto hinf = lti::hinf_norm(closed_loop(plant, 1.0));

  nlohmann::json s;
  s["benchmark"] = "appendix-c";
  s["plant"] = "G_P(z) = (0.368 z + 0.264)/(z^2 - 1.368 z + 0.368), T = 1 s (C.1)";
  s["stable_gain_range"] = {0.0, K_max};
  s["limit_oscillation_rad_s"] = w_osc;
  s["gain_margin_at_K1"] = m.gain_margin;
  s["phase_crossover_rad_s"] = 2 * M_PI * m.phase_crossover_hz;
  s["phase_margin_deg_at_K1"] = m.phase_margin_deg;
  s["gain_crossover_rad_s"] = 2 * M_PI * m.gain_crossover_hz;
  s["tustin_numerator"] = num;
  s["tustin_denominator"] = den;
  s["tustin_text"] = "(" + polynomial_text(num) + ")/(" + polynomial_text(den) + ")";
  s["closed_loop_hinf_at_K1"] = hinf.value;
  s["closed_loop_hinf_peak_rad_s"] = 2 * M_PI * hinf.peak_frequency_hz;
  s["exact_margin"] = K_max;
  if (!out_path.empty()) io::write_text_atomically(out_path, s.dump(2) + "\n");

  std::ostringstream t;
  t << "Appendix C benchmark (reference: stable for 0 < K < 2.39, oscillation ~1.3 rad/s)\n"
    << "  stable for 0 < K < " << K_max << ", oscillation at the limit " << w_osc << " rad/s\n"
    << "  at K = 1: gain margin " << m.gain_margin << " at " << 2 * M_PI * m.phase_crossover_hz
    << " rad/s, phase margin " << m.phase_margin_deg << " deg\n"
    << "  Tustin image of G_P: " << s["tustin_text"].get<std::string>() << "\n";
  return {s, t.str()};
}

}  // namespace

void add_benchmark_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  // The option targets live as long as the command: the callback owns them.
  auto name = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("benchmark", "Run a reference benchmark problem");
  cmd->add_option("name", *name, "Benchmark name")->required()->check(CLI::IsMember({"appendix-c"}));
  cmd->add_option("--out", *out, "Also write the JSON summary to this file")->check(non_empty());
  cmd->callback([name, out, set_action] {
    if (*name == "appendix-c") set_action([out] { return appendix_c(*out); });
  });
}

}  // namespace ambstudio::cli
