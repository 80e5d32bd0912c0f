// `ambstudio-cli identify-amb --system NAME|FILE --out DIR`: the AMB subsystem chain of reference sections
// 3.4 and 5.1 (engine/pipeline): the subsystem models, their closed loop with the system's PID, and its R²
// against the simulator on three validation signals (DESIGN.md command-line contract; keys in app/README.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>

#include "amb/system_parameters.hpp"
#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"
#include "pipeline/augmented_sweep.hpp"
#include "pipeline/controller_uncertainty.hpp"
#include "pipeline/dynamic_uncertainty.hpp"
#include "pipeline/position_information.hpp"
#include "pipeline/subsystem_identification.hpp"

namespace ambstudio::cli {
namespace {

struct IdentifyAmbArgs {
  std::string system = "self_sensing", out, vary, dcm_inputs = "i1,y", amplifier_inputs = "u_x,u_y,x,y", dynamic,
              weight_method = "lowest-order";
  std::vector<std::string> sets;
  std::vector<double> dynamic_band = {5, 26}, sweep_band = {11, 34};
  pipeline::AmbIdentificationOptions options;
  pipeline::DynamicUncertaintyOptions dynamic_options;
  pipeline::AugmentedSweepOptions sweep_options;
  bool position_check = false;
  pipeline::PositionInformationOptions position_options;
};

std::string percent(const std::optional<double>& v) {
  if (!v) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f %%", *v);
  return b;
}

/// The models and each check's record go into `dir` (created if absent); every file is written atomically,
/// and only after the whole chain has run, so a failure leaves nothing.
nlohmann::json write_results(const std::string& dir, const pipeline::AmbIdentificationResult& r, const std::optional<pipeline::ControllerUncertaintyStudy>& u,
                             const std::optional<pipeline::DynamicUncertaintyStudy>& d,
                             const std::optional<pipeline::AugmentedSweep>& sweep,
                             const std::optional<pipeline::PositionInformationCheck>& position, nlohmann::json summary) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  require(!ec && fs::is_directory(dir), "--out '" + dir + "'", "expected a directory that can be created (" + ec.message() + ")");
  nlohmann::json paths = nlohmann::json::object();
  const auto path = [&](const std::string& name) { return (fs::path(dir) / name).string(); };
  for (const auto& s : r.subsystems) {
    io::write_model(path(s.name + ".json"), s.result.model.plant);
    paths[s.name] = path(s.name + ".json");
  }
  io::write_model(path("closed_loop.json"), r.closed_loop);
  paths["closed_loop"] = path("closed_loop.json");
  for (const auto& c : r.checks) {
    if (c.record.samples() == 0) continue;
    io::write_time_series(path("check_" + c.name + ".csv"), c.record);
    paths["check_" + c.name] = path("check_" + c.name + ".csv");
  }
  if (u) {
    io::write_model(path("uncertain_loop.json"), u->loop.M);
    io::write_model(path("uncertain_loop_n11.json"), u->loop.n11());
    io::write_text_atomically(path("mu.json"), u->mu.dump() + "\n");
    paths["uncertain_loop"] = path("uncertain_loop.json");
    paths["uncertain_loop_n11"] = path("uncertain_loop_n11.json");
    paths["mu"] = path("mu.json");
  }
  if (d) {
    io::write_model(path("dynamic_loop.json"), d->M);
    io::write_model(path("dynamic_loop_n11.json"), d->n11());
    io::write_text_atomically(path("dynamic_mu.json"), d->mu.dump() + "\n");
    paths["dynamic_loop"] = path("dynamic_loop.json");
    paths["dynamic_loop_n11"] = path("dynamic_loop_n11.json");
    paths["dynamic_mu"] = path("dynamic_mu.json");
    nlohmann::json etfes = nlohmann::json::array();
    for (const auto& c : d->channels) {
      const std::string name = "mismatch_" + c.output + "_" + c.input + ".csv";
      io::write_text_atomically(path(name), pipeline::channel_etfe_csv(c));
      etfes.push_back(path(name));
    }
    paths["mismatch_etfes"] = etfes;
  }
  if (sweep) {
    io::write_time_series(path("augmented_sweep.csv"), sweep->record);
    paths["augmented_sweep"] = path("augmented_sweep.csv");
  }
  if (position) {
    io::write_time_series(path("position_information.csv"), position->record);
    paths["position_information"] = path("position_information.csv");
  }
  summary["models"] = paths;
  io::write_text_atomically(path("summary.json"), summary.dump(2) + "\n");
  summary["out"] = dir;
  return summary;
}

CommandResult run_identify_amb(IdentifyAmbArgs a) {
  std::error_code ec;  // refused before the chain runs, not after
  require(a.out.empty() || !std::filesystem::exists(a.out, ec) || std::filesystem::is_directory(a.out, ec),
          "--out '" + a.out + "'", "expected a directory (it is a file)");
  std::map<std::string, std::string> overrides;
  apply_set_options(a.sets, overrides);
  const amb::SystemParameters system = amb::load_system(a.system, overrides);
  a.options.self_sensing_position_input = a.dcm_inputs == "i1,y";
  a.options.amplifier_position_inputs = a.amplifier_inputs == "u_x,u_y,x,y";
  if (!a.options.self_sensing_position_input) a.options.self_sensing.focus = ident::PemFocus::Prediction;  // section 5.1.2
  a.options.experiment.rate_hz = system.control_frequency;
  a.options.progress = [](double f, const std::string& m) { show_progress(std::cerr, m, f); };
  a.options.cancel = polled_interrupt_token();
  const pipeline::PidGains gains = pipeline::PidGains::of(system);
  if (!a.vary.empty()) pipeline::check_pid_variations(validate::parse_variations(a.vary), gains);  // before the chain runs
  require(!a.position_check || a.position_options.rate_hz >= 4 * system.switching_frequency, "--position-rate",
          "expected at least 4 samples per switching period (≥ " + format_number(4 * system.switching_frequency) + " Hz)");
  if (!a.dynamic.empty()) {
    a.dynamic_options.subsystem = pipeline::uncertain_subsystem_from_string(a.dynamic);
    require(a.dynamic_band.size() == 2, "--dynamic-band", "expected two frequencies F0,F1 [Hz]");
    a.dynamic_options.f0_hz = a.dynamic_band[0], a.dynamic_options.f1_hz = a.dynamic_band[1];
    a.dynamic_options.fit.method = uncertainty::weight_fit_method_from_string(a.weight_method);
    pipeline::check_dynamic_uncertainty_options(a.dynamic_options);
    require(a.sweep_band.size() == 2 && a.sweep_band[1] > a.sweep_band[0], "--sweep-band", "expected two frequencies F0,F1 [Hz] with F1 > F0");
    a.sweep_options.f0_hz = a.sweep_band[0], a.sweep_options.f1_hz = a.sweep_band[1];
    require(system.dcm_self_sensing || a.dynamic_options.subsystem == pipeline::UncertainSubsystem::Plant, "--dynamic " + a.dynamic,
            "a sensed bearing's chain has one model, the plant");
  }
  const pipeline::AmbIdentificationResult r = pipeline::identify_amb(system, a.options);
  CommandResult out;
  out.summary = pipeline::summary_to_json(r);
  out.summary["system"] = a.system;
  std::optional<pipeline::ControllerUncertaintyStudy> u;
  if (!a.vary.empty()) {
    require(r.stable, "--vary", "the identified loop is not stable: there is no margin to compute");
    u = pipeline::controller_uncertainty_study(pipeline::loop_models(r, system), gains, validate::parse_variations(a.vary),
                                               "identify-amb --vary " + a.vary, polled_interrupt_token());
    out.summary["controller_uncertainty"] = pipeline::study_summary(*u);
    out.summary["controller_uncertainty"]["vary"] = a.vary;
  }
  std::optional<pipeline::DynamicUncertaintyStudy> d;
  std::optional<pipeline::AugmentedSweep> sweep;
  if (!a.dynamic.empty()) {
    require(r.stable, "--dynamic", "the identified loop is not stable: there is no margin to compute");
    a.dynamic_options.experiment.dcm = std::nullopt;
    a.dynamic_options.progress = [](double f, const std::string& m) { show_progress(std::cerr, "dynamic uncertainty: " + m, f); };
    a.dynamic_options.cancel = polled_interrupt_token();
    d = pipeline::dynamic_uncertainty_study(system, pipeline::loop_models(r, system), a.dynamic_options);
    out.summary["dynamic_uncertainty"] = pipeline::summary_to_json(*d);
    sweep = pipeline::augmented_sweep(system, pipeline::loop_models(r, system), *d, a.sweep_options, polled_interrupt_token());
    out.summary["augmented_sweep"] = pipeline::summary_to_json(*sweep);
  }
  std::optional<pipeline::PositionInformationCheck> position;
  if (a.position_check) {
    a.position_options.experiment.cancel = polled_interrupt_token();
    position = pipeline::position_information_check(system, a.position_options);
    out.summary["position_information"] = pipeline::summary_to_json(*position);
  }
  require_finite_summary(out.summary);
  if (!a.out.empty()) out.summary = write_results(a.out, r, u, d, sweep, position, out.summary);
  out.text = std::string(r.self_sensing ? "self-sensing" : "sensed") + " AMB, closed loop " + (r.stable ? "stable" : "UNSTABLE") + "\n";
  for (const auto& s : r.subsystems)
    out.text += "  " + s.name + ": " + s.result.method + " order " + std::to_string(s.result.order) +
                (s.result.stable ? ", stable" : ", unstable") + "\n";
  for (const auto& c : r.checks)
    out.text += "  (" + c.name + ") " + c.description + ": R² x " + percent(c.r2_x) + ", y " + percent(c.r2_y) +
                (c.levitated ? "" : " (delevitated)") + "\n";
  if (u) {
    const nlohmann::json& c = out.summary["controller_uncertainty"];
    char b[160];
    std::snprintf(b, sizeof b, "  %s (blocks %s): mu peak %.4g at %.4g Hz, margin %.4g\n", a.vary.c_str(), u->loop.blocks.c_str(),
                  c["mu_upper_peak"].get<double>(), c["peak_frequency_hz"].get<double>(),
                  c["margin"].is_number() ? c["margin"].get<double>() : INFINITY);
    out.text += b;
  }
  if (d) {
    const nlohmann::json& c = out.summary["dynamic_uncertainty"];
    char b[200];
    std::snprintf(b, sizeof b, "  additive dynamic uncertainty in the %s (%zu channels): mu peak %.4g at %.4g Hz, weight scale factor %.3g\n",
                  a.dynamic.c_str(), d->channels.size(), c["mu_upper_peak"].get<double>(), c["peak_frequency_hz"].get<double>(), d->scale_factor);
    out.text += b;
    const auto outcome = [](const char* what, const pipeline::SweepOutcome& o) {
      char line[160];
      if (o.levitated) std::snprintf(line, sizeof line, "    %s: levitated (max %.3g m)\n", what, o.max_radial_m);
      else std::snprintf(line, sizeof line, "    %s: delevitated at %.4g s (%.4g Hz)\n", what, o.delevitation_time_s, *o.delevitation_hz);
      return std::string(line);
    };
    out.text += "  augmented-model sweep (" + sweep->description + "):\n" + outcome("simulator", sweep->simulator) +
                outcome("nominal LTI loop", sweep->nominal) + outcome("augmented model", sweep->augmented);
  }
  if (position) {
    out.text += "  position information (figure 3.15), demodulated at the switching frequency, slope per coil [A/m] simulator / model:\n";
    for (const auto& c : position->coils) {
      char line[160];
      std::snprintf(line, sizeof line, "    %s vs %s: %.4g (R² %.3f) / %.4g (R² %.3f)\n", c.coil.c_str(), c.position.c_str(), c.slope_simulator,
                    c.r2_simulator, c.slope_model, c.r2_model);
      out.text += line;
    }
  }
  if (!a.out.empty()) out.text += "wrote " + a.out;
  return out;
}

}  // namespace

void add_identify_amb_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<IdentifyAmbArgs>();
  pipeline::AmbIdentificationOptions& o = a->options;
  auto* cmd = app.add_subcommand(
      "identify-amb", "Identify the AMB's subsystems in closed loop, close their loop and validate it (sections 3.4, 5.1)");
  cmd->add_option("--system", a->system, "Bundled system (sensed, self_sensing) or system file")->capture_default_str()->check(non_empty());
  cmd->add_option("--set", a->sets, "Override a system key: key=value (repeatable)");
  cmd->add_option("--out", a->out, "Directory for the models (JSON), the checks' records (CSV) and summary.json")->check(non_empty());
  cmd->add_option("--square-amplitude", o.square_amplitude_a, "Estimation square orbit at point 2 [A]")->check(finite_positive())->capture_default_str();
  cmd->add_option("--square-frequency", o.square_frequency_hz, "Its frequency [Hz]")->check(finite_positive())->capture_default_str();
  cmd->add_option("--multisine-amplitude", o.multisine_amplitude_a, "Region-A multisine added at point 2 [A] (0 = none)")
      ->check(finite_in(0, 1e3))->capture_default_str();
  cmd->add_option("--duration", o.estimation_duration_s, "Estimation experiment [s]")->check(finite_in(0.05, 100))->capture_default_str();
  cmd->add_option("--validation-duration", o.validation_duration_s, "Each validation experiment [s]")
      ->check(finite_in(0.05, 100))->capture_default_str();
  const auto orders = [&](const char* name, std::vector<int>& v, const char* what) {
    cmd->add_option(name, v, std::string("Candidate orders of the ") + what + " (comma-separated; the closed loop picks)")
        ->delimiter(',')->check(CLI::Range(1, 50))->capture_default_str();
  };
  orders("--amplifier-orders", o.amplifier.orders, "amplifier model");
  orders("--plant-orders", o.plant.orders, "plant model");
  orders("--self-sensing-orders", o.self_sensing.orders, "DCM model");
  cmd->add_option("--amplifier-inputs", a->amplifier_inputs,
                  "Amplifier inputs: u_x,u_y,x,y (the position as implicit inputs, section 3.4) or u_x,u_y")
      ->check(CLI::IsMember({"u_x,u_y,x,y", "u_x,u_y"}))->capture_default_str();
  cmd->add_option("--dcm-inputs", a->dcm_inputs,
                  "DCM module inputs: i1,y (the position as an implicit input, simulation focus) or i1 (the reference's, "
                  "prediction focus)")
      ->check(CLI::IsMember({"i1,y", "i1"}))->capture_default_str();
  cmd->add_option("--vary", a->vary,
                  "PID gains varied on the identified loop, e.g. K_P=±80% (section 5.2): μ, margin, exact margin; with --out "
                  "also uncertain_loop.json for montecarlo --model")
      ->check(non_empty());
  pipeline::DynamicUncertaintyOptions& du = a->dynamic_options;
  cmd->add_option("--dynamic", a->dynamic,
                  "Additive dynamic uncertainty in one subsystem (sections 4.4.2, 5.3, 5.4): plant, amplifier or self_sensing. "
                  "Mismatch ETFEs of the six models of table 4.1 per channel, fitted weights, mu and the weight scale factor; "
                  "with --out the ETFE files, dynamic_loop.json and dynamic_mu.json")
      ->check(CLI::IsMember({"plant", "amplifier", "self_sensing"}));
  cmd->add_option("--dynamic-amplitude", du.amplitude_m, "--dynamic: the multisine's peak at point 1 [m]")->check(finite_positive())->capture_default_str();
  cmd->add_option("--dynamic-band", a->dynamic_band, "--dynamic: the multisine's band F0,F1 [Hz]")->delimiter(',')->expected(2)->capture_default_str();
  cmd->add_option("--dynamic-period", du.period_s, "--dynamic: one multisine period [s] (the ETFE's line spacing is its inverse)")
      ->check(finite_in(0.01, 100))->capture_default_str();
  cmd->add_option("--weight-method", a->weight_method, "--dynamic: weight fitter (section 4.4.3)")
      ->check(CLI::IsMember({"lowest-order", "thesis"}))->capture_default_str();
  cmd->add_option("--tol-db", du.fit.tol_db, "--dynamic: the weight fitter's tolerance [dB]")->check(finite_positive())->capture_default_str();
  pipeline::AugmentedSweepOptions& so = a->sweep_options;
  cmd->add_option("--sweep-amplitude", so.amplitude_m, "--dynamic: the augmented-model sweep's amplitude at point 1 [m] (section 5.3.1)")
      ->check(finite_positive())->capture_default_str();
  cmd->add_option("--sweep-band", a->sweep_band, "--dynamic: its band F0,F1 [Hz], linear in time")->delimiter(',')->expected(2)->capture_default_str();
  cmd->add_option("--sweep-duration", so.duration_s, "--dynamic: its duration [s]")->check(finite_in(0.01, 100))->capture_default_str();
  cmd->add_option("--sweep-scale", so.weight_scale, "--dynamic: the weights' scaling in the augmented model (1 = as fitted)")
      ->check(finite_in(0, 1e12))->capture_default_str();
  cmd->add_flag("--position-check", a->position_check,
                "The position-information check of figure 3.15: an amplifier model identified at --position-rate, its and the "
                "simulator's coil currents demodulated at the switching frequency and regressed on the position");
  cmd->add_option("--position-rate", a->position_options.rate_hz, "--position-check: the recorded and identified rate [Hz]")
      ->check(finite_positive())->capture_default_str();
  cmd->add_option("--position-order", a->position_options.order, "--position-check: the amplifier model's order")
      ->check(CLI::Range(1, 40))->capture_default_str();
  cmd->add_option("--selection-tolerance", o.selection_tolerance_percent,
                  "Combinations within this many R² percentage points of the best count as tied; the fewest states win "
                  "(0: the highest R²)")
      ->check(finite_in(0, 100))->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed of the multisines' phases")->check(unsigned_integer())->capture_default_str();
  cmd->callback([a, set_action] { set_action([a] { return run_identify_amb(*a); }); });
}

}  // namespace ambstudio::cli
