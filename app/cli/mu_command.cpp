// `ambstudio-cli mu`: mixed μ bounds over frequency (or at one frequency) of an uncertain loop, with the
// stability margin, the destabilising perturbation checked against the loop's poles, and the exact
// real-parameter margin where there are one or two real parameters (engine/mu; DESIGN.md command-line
// contract; keys in engine/mu/README.md). `--benchmark appendix-c` is the reference's appendix C problem,
// with its classical analysis (stable gain range, margins, the Tustin image (C.2)) beside μ.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "lti/frequency_response.hpp"
#include "lti/interconnect.hpp"
#include "lti/margins.hpp"
#include "lti/norms.hpp"
#include "lti/transfer_function.hpp"
#include "mu/appendix_c.hpp"
#include "mu/mu_json.hpp"
#include "mu/sensitivity.hpp"

namespace ambstudio::cli {
namespace {

struct MuArgs {
  std::string benchmark, model, controller, blocks, out, loop;
  std::vector<double> iso_limits{8.0, 12.0, 14.0};
  int grid = 1000;
  double fmin = 0, fmax = 0, frequency = 0;
  double dither = 0;  ///< section 5.2.1's complex dithering of the real blocks (0: off)
  double resonance_damping = mu::MuSweepOptions().resonance_damping;
  bool no_refine = false;
};

// Largest K with a stable appendix C loop, by bisection on the closed-loop spectral radius (stable at K_lo).
double stability_limit(double K_lo, double K_hi) {
  for (int i = 0; i < 200 && K_hi - K_lo > 1e-13 * K_hi; ++i) {
    const double K = 0.5 * (K_lo + K_hi);
    (lti::is_stable(mu::appendix_c_closed_loop(K)) ? K_lo : K_hi) = K;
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

// The classical analysis of appendix C: root-locus gain range, margins at K = 1 (figure C.4), and the
// Tustin image (C.2) of the plant (C.1), scaled to the reference's denominator 171 s² + 158 s.
nlohmann::json appendix_c_classical(std::string& text) {
  const lti::StateSpace plant = lti::to_state_space(lti::TransferFunction{{0.368, 0.264}, {1.0, -1.368, 0.368}, 1.0});
  const double K_max = stability_limit(1.0, 10.0);
  double w_osc = 0;
  for (auto p : lti::poles(mu::appendix_c_closed_loop(K_max))) w_osc = std::max(w_osc, std::abs(std::arg(p)) / plant.Ts());
  const auto m = lti::margins(plant);
  const auto tf = lti::to_transfer_function(lti::d2c(plant, {lti::Discretization::Tustin, 0.0}));
  std::vector<double> num = tf.value.num, den = tf.value.den;
  const double scale = 171.0 / den[0];
  for (auto* poly : {&num, &den}) {  // coefficients at rounding level (the integrator's zero) print as 0
    double largest = 0;
    for (double& v : *poly) largest = std::max(largest, std::abs(v *= scale));
    for (double& v : *poly)
      if (std::abs(v) < 1e-12 * largest) v = 0.0;
  }
  const auto hinf = lti::hinf_norm(mu::appendix_c_closed_loop(1.0));
  nlohmann::json s;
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
  std::ostringstream t;
  t << "Appendix C (reference: stable for 0 < K < 2.39, oscillation ~1.3 rad/s)\n"
    << "  root locus: stable for 0 < K < " << K_max << ", oscillation at the limit " << w_osc << " rad/s\n"
    << "  at K = 1: gain margin " << m.gain_margin << " at " << 2 * M_PI * m.phase_crossover_hz
    << " rad/s, phase margin " << m.phase_margin_deg << " deg\n"
    << "  Tustin image of G_P: " << s["tustin_text"].get<std::string>() << "\n";
  text += t.str();
  return s;
}

struct Problem {
  lti::StateSpace M = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1));
  mu::BlockStructure blocks;
  std::optional<mu::ParametricStudy> study;
};

Problem problem_of(const MuArgs& a) {
  Problem p;
  if (!a.benchmark.empty()) {
    p.study = mu::appendix_c_study();
    p.M = p.study->M;
    p.blocks = p.study->blocks;
    return p;
  }
  p.blocks = mu::BlockStructure::parse(a.blocks);
  p.M = io::read_model(a.model);
  // A generalized plant closed with its controller on its last channels leaves the N11 system (4.9).
  if (!a.controller.empty()) p.M = lti::lft_lower(p.M, io::read_model(a.controller));
  p.blocks.require_fits(p.M.num_outputs(), p.M.num_inputs(), a.controller.empty() ? a.model : a.model + " closed with " + a.controller);
  return p;
}

CommandResult one_frequency(const Problem& p, const MuArgs& a) {
  if (p.M.is_discrete()) require(a.frequency <= 0.5 / p.M.Ts(), "--frequency", "expected at most the Nyquist frequency of the discrete model");
  const Eigen::MatrixXcd Mf = lti::TransferMatrixEvaluator(p.M).at_frequency(a.frequency);
  const mu::UpperBound ub = mu::mu_upper_bound(Mf, p.blocks);
  mu::LowerBoundOptions lo;
  lo.dither = a.dither;
  require(a.dither == 0 || p.blocks.has_real_blocks(), "--dither", "the structure " + p.blocks.text() + " has no real block to dither");
  const mu::LowerBound lb = mu::mu_lower_bound(Mf, p.blocks, lo);
  CommandResult r;
  r.summary = {{"blocks", p.blocks.text()},
               {"frequency_hz", a.frequency},
               {"mu_upper", ub.value},
               {"mu_lower", std::min(lb.value, ub.value)},
               {"perturbation", mu::complex_matrix_json(lb.perturbation)},
               {"singularity_residual", lb.singularity_residual}};
  std::ostringstream t;
  t << "μ at " << a.frequency << " Hz (blocks " << p.blocks.text() << "): " << lb.value << " ≤ μ ≤ " << ub.value;
  if (a.dither > 0) {  // a bound of the dithered μ, which may exceed the real μ's upper bound
    r.summary["dither"] = a.dither;
    r.summary["mu_dithered_lower"] = lb.dithered_value;
    r.summary["dithered_perturbation"] = mu::complex_matrix_json(lb.dithered_perturbation);
    t << "\n  dithered by " << a.dither << " (real δ → δ + εγ): μ_dithered ≥ " << lb.dithered_value;
  }
  r.text = t.str();
  return r;
}

CommandResult sweep(const Problem& p, const MuArgs& a) {
  mu::MuSweepOptions o;
  o.points = a.grid;
  o.refine = !a.no_refine;
  o.resonance_damping = a.resonance_damping;
  o.lower.dither = a.dither;
  if (p.study) o.fmin_hz = p.study->fmin_hz, o.fmax_hz = p.study->fmax_hz;
  if (a.fmin > 0) o.fmin_hz = a.fmin;
  if (a.fmax > 0) o.fmax_hz = a.fmax;
  o.progress = [](double f, const std::string& m) { show_progress(std::cerr, m, f); };
  o.cancel = polled_interrupt_token();
  mu::MuSweep s;
  nlohmann::json file = mu::mu_study_json(p.M, p.blocks, o, &s);
  CommandResult r;
  r.summary = {{"blocks", p.blocks.text()},
               {"points", s.points.size()},
               {"refined_points", s.refined_points},
               {"mu_upper_peak", s.peak_upper},
               {"mu_lower_peak", s.peak_lower},
               {"peak_frequency_hz", s.peak_upper_frequency_hz},
               {"lower_peak_frequency_hz", s.peak_lower_frequency_hz},
               {"margin", file["margin"]},
               {"gap_at_peak", s.gap_at_peak},
               {"exact_margin", file["exact_margin"]},
               {"verification", file["verification"]},
               {"warnings", s.warnings}};
  if (a.dither > 0) {
    r.summary["dither"] = a.dither;
    r.summary["mu_dithered_lower_peak"] = s.peak_dithered_lower;
    r.summary["dithered_lower_peak_frequency_hz"] = s.peak_dithered_lower_frequency_hz;
  }
  std::ostringstream t;
  t << "μ over " << s.points.size() << " frequencies (" << s.refined_points << " refined), blocks " << p.blocks.text()
    << ": peak " << s.peak_lower << " ≤ μ ≤ " << s.peak_upper << " at " << s.peak_upper_frequency_hz << " Hz; margin 1/μ = "
    << s.margin << "\n";
  if (file["exact_margin"].is_number())
    t << "  exact real-parameter margin " << file["exact_margin"].get<double>() << " (pole on the boundary at "
      << file["exact_crossing_frequency_hz"].get<double>() << " Hz)\n";
  if (a.dither > 0)
    t << "  dithered by " << a.dither << " (real δ → δ + εγ, γ complex; a bound of that μ, not of the real one): μ_dithered ≥ "
      << s.peak_dithered_lower << " at " << s.peak_dithered_lower_frequency_hz << " Hz\n";
  if (s.verification.well_posed)
    t << "  worst perturbation at " << s.verification.frequency_hz << " Hz puts a pole "
      << (s.verification.verified ? "on the stability boundary" : "off the boundary (not verified)") << "\n";
  else
    t << "  worst perturbation at " << s.verification.frequency_hz
      << " Hz makes the loop ill-posed (I − DΔ singular): it destabilises at every frequency\n";
  for (const auto& w : s.warnings) t << "  warning: " << w << "\n";
  if (p.study) {
    r.summary["benchmark"] = p.study->name;
    r.summary["margin_text"] = mu::margin_in_units(*p.study, s.margin);
    file["benchmark"] = p.study->name;
    t << "  " << r.summary["margin_text"].get<std::string>() << "\n";
    std::string classical;
    r.summary["classical"] = appendix_c_classical(classical);
    t << classical;
  }
  if (!a.out.empty()) {
    io::write_text_atomically(a.out, file.dump(1) + "\n");
    r.summary["out"] = a.out;
  }
  r.text = t.str();
  return r;
}

// The sensitivity yardstick of an open loop L (engine/mu/sensitivity.hpp), as JSON and text.
nlohmann::json sensitivity_json(const MuArgs& a, std::string& text) {
  const mu::SensitivityReport r =
      mu::sensitivity_report(io::read_model(a.loop), {a.iso_limits[0], a.iso_limits[1], a.iso_limits[2]});
  auto peak = [](const mu::SensitivityPeak& p) {
    return nlohmann::json{{"peak_db", p.peak_db}, {"frequency_hz", p.frequency_hz}, {"zone", std::string(1, p.zone)}};
  };
  nlohmann::json j = peak(r.mimo);
  j["loop"] = a.loop;
  j["axes"] = nlohmann::json::array();
  for (const auto& p : r.axes) j["axes"].push_back(peak(p));
  j["iso_limits_db"] = a.iso_limits;
  std::ostringstream t;
  t << "  sensitivity of " << a.loop << ": peak " << r.mimo.peak_db << " dB at " << r.mimo.frequency_hz
    << " Hz, ISO 14839-3 zone " << r.mimo.zone << " (limits " << a.iso_limits[0] << "/" << a.iso_limits[1] << "/"
    << a.iso_limits[2] << " dB)\n";
  text += t.str();
  return j;
}

CommandResult run(const MuArgs& a, bool one) {
  if (a.benchmark.empty() && a.model.empty()) {  // --loop alone: the sensitivity yardstick only
    CommandResult r;
    r.summary["sensitivity"] = sensitivity_json(a, r.text);
    return r;
  }
  const Problem p = problem_of(a);
  CommandResult r = one ? one_frequency(p, a) : sweep(p, a);
  if (!a.loop.empty()) r.summary["sensitivity"] = sensitivity_json(a, r.text);
  return r;
}

}  // namespace

void add_mu_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<MuArgs>();  // owned by the callback, as long as the command lives
  auto* cmd = app.add_subcommand("mu", "Mixed μ bounds, stability margin and exact real-parameter margin of an uncertain loop");
  auto* bench = cmd->add_option("--benchmark", a->benchmark, "A bundled study: appendix-c (the reference's appendix C)")
                    ->check(CLI::IsMember({"appendix-c"}));
  auto* model = cmd->add_option("--model", a->model, "The N11 system M (state-space model file), or a generalized plant with --controller")
                    ->check(non_empty());
  cmd->add_option("--controller", a->controller, "Controller model closed on the plant's last channels (lower LFT)")
      ->check(non_empty())->needs(model);
  cmd->add_option("--blocks", a->blocks, "Block structure in the order of M's uncertainty channels: rK, cK, fMxN (r1,r1,f2x2)")
      ->needs(model);
  cmd->add_option("--grid", a->grid, "Log-spaced frequencies (default 1000)")->check(CLI::Range(2, 1000000));
  cmd->add_option("--fmin", a->fmin, "Lowest grid frequency in Hz")->check(finite_positive());
  cmd->add_option("--fmax", a->fmax, "Highest grid frequency in Hz (clipped to Nyquist for a discrete M)")->check(finite_positive());
  auto* freq = cmd->add_option("--frequency", a->frequency, "Evaluate at this one frequency (Hz) instead of a sweep")
                   ->check(finite_in(0, 1e300));
  cmd->add_flag("--no-refine", a->no_refine, "Grid only: no search for real-μ spikes or the peak between grid points");
  cmd->add_option("--resonance-damping", a->resonance_damping,
                  "A frequency point at each pole of M damped below this ratio ζ, where a narrow peak can fall between "
                  "grid points (default 0.05; 0: none)")
      ->check(finite_in(0, 1e300));
  cmd->add_option("--dither", a->dither,
                  "Complex dithering of the real blocks (section 5.2.1): also bound the μ in which each real δ is δ + εγ, "
                  "γ complex, with this ε (0.05 is the reference's 5 %; default 0: off)")
      ->check(finite_in(0, 1));
  cmd->add_option("--out", a->out, "Write the μ result (JSON, format ambstudio.mu/1) here")->check(non_empty())->excludes(freq);
  auto* loop = cmd->add_option("--loop", a->loop,
                               "Open loop L (model file): its sensitivity peak, per axis and σ̄, and the ISO 14839-3 zone")
                   ->check(non_empty());
  cmd->add_option("--iso-limits", a->iso_limits, "Zone limits A/B,B/C,C/D in dB (default 8,12,14: the draft quoted in footnote 11)")
      ->delimiter(',')->expected(3)->check(finite_in(-1e3, 1e3));
  bench->excludes(model);
  cmd->callback([a, set_action, bench, model, freq, loop] {
    if (bench->count() == 0 && model->count() == 0 && loop->count() == 0) throw CLI::RequiredError("--benchmark, --model or --loop");
    if (model->count() > 0 && a->blocks.empty()) throw CLI::RequiredError("--blocks (with --model)");
    const bool one = freq->count() > 0;
    set_action([a, one] { return run(*a, one); });
  });
}

}  // namespace ambstudio::cli
