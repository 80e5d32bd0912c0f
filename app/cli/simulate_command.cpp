// `ambstudio-cli simulate`: one nonlinear AMB simulation (DESIGN.md command-line contract).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>

#include "amb/simulator.hpp"
#include "app/cli/cli_app.hpp"
#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_stream.hpp"
#include "io/mat_file.hpp"
#include "signals/excitation_spec.hpp"

namespace ambstudio::cli {
namespace {

struct SimulateArgs {
  std::string system = "sensed", excitation, out, axis = "y";
  std::vector<std::string> sets, signals;
  std::uint64_t seed = 1;
  int point = 1;
  double duration = 0.1, rate = 10000;
  bool clamp = false, iterate_network = false;
};

// Streams rows to a CSV or a .mat (v7.3) file; nothing at the destination until the run ends.
class FileSink : public amb::SignalSink {
 public:
  explicit FileSink(std::string path) : path_(std::move(path)), mat_(io::extension_of(path_) == "mat") {
    require(path_.empty() || mat_ || io::extension_of(path_) == "csv", path_, "output must be .csv or .mat");
  }
  void begin(const std::vector<std::string>& names, double rate) override {
    if (path_.empty()) return;
    if (mat_) mat_writer_ = std::make_unique<io::MatStreamWriter>(path_, names, rate);
    else csv_ = std::make_unique<io::CsvStreamWriter>(path_, names, rate);
  }
  void write(const double* row) override {
    if (mat_writer_) mat_writer_->write(row);
    else if (csv_) csv_->write(row);
  }
  void end() override {
    if (mat_writer_) mat_writer_->finish();
    if (csv_) csv_->finish();
  }

 private:
  std::string path_;
  bool mat_;
  std::unique_ptr<io::MatStreamWriter> mat_writer_;
  std::unique_ptr<io::CsvStreamWriter> csv_;
};

CommandResult run_simulation(const SimulateArgs& a) {
  std::map<std::string, std::string> overrides;
  for (const auto& s : a.sets) overrides.insert(amb::parse_override(s));
  const amb::SystemParameters p = amb::load_system(a.system, overrides);
  amb::SimulationOptions o;
  o.duration = a.duration;
  o.output_rate_hz = a.rate;
  o.signals = a.signals;
  o.point = static_cast<amb::InjectionPoint>(a.point);
  o.axis = a.axis == "x" ? amb::InjectionAxis::X : a.axis == "y" ? amb::InjectionAxis::Y : amb::InjectionAxis::XY;
  o.on_contact = a.clamp ? amb::ContactBehaviour::Clamp : amb::ContactBehaviour::Stop;
  if (a.iterate_network) o.plant.network_refresh_distance = 0;
  o.seed = a.seed;
  if (!a.excitation.empty()) {
    const auto e = signals::excitation_from_spec(a.excitation, {a.duration, p.control_frequency}, a.seed);
    o.injection = e.values;
    o.injection_rate_hz = e.sample_rate_hz;
  }
  o.progress = [](double f, const std::string& m) { std::cerr << "\r" << m << " " << int(f * 100) << " %" << std::flush; };
  FileSink sink(a.out);
  const amb::SimulationSummary s = amb::simulate(p, o, sink);
  std::cerr << "\r" << std::string(30, ' ') << "\r";
  CommandResult r;
  nlohmann::json dcm = nullptr;
  if (s.dcm)
    dcm = {{"k_dcm", s.dcm->k_dcm}, {"k0", s.dcm->k0}, {"k1", s.dcm->k1}, {"k2", s.dcm->k2},
           {"r_squared", s.dcm->r_squared}, {"method", s.dcm->method}};
  r.summary = {{"system", p.name},
               {"dcm_calibration", dcm},
               {"levitated", s.levitated},
               {"delevitation_time", s.levitated ? nlohmann::json(nullptr) : nlohmann::json(s.delevitation_time)},
               {"max_radial_m", s.max_radial_m},
               {"realtime_factor", s.realtime_factor},
               {"samples", s.samples},
               {"simulated_time", s.simulated_time},
               {"wall_time", s.wall_time},
               {"segments", s.segments},
               {"restarts", s.restarts},
               {"comparator_events", s.comparator_events},
               {"rhs_evaluations", s.rhs_evaluations},
               {"network", {{"expansions", s.network.expansions},
                            {"iterated", s.network.iterated},
                            {"largest_saturation_error", s.network.largest_error},
                            {"flux_radius", s.network.flux_radius},
                            {"position_radius_m", s.network.position_radius}}},
               {"method", s.method}};
  if (!a.out.empty()) r.summary["out"] = a.out;
  r.text = std::string(s.levitated ? "levitated" : "delevitated at t = " + std::to_string(s.delevitation_time) + " s") +
           ", max radial excursion " + std::to_string(s.max_radial_m * 1e6) + " um, " + std::to_string(s.samples) +
           " samples, " + std::to_string(s.realtime_factor) + "x real time" + (a.out.empty() ? "" : ", wrote " + a.out);
  return r;
}

}  // namespace

void add_simulate_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Simulate the nonlinear AMB (sensed or self-sensing parameter set)");
  cmd->add_option("--system", a->system, "Bundled system (sensed, self_sensing) or system file")->capture_default_str();
  cmd->add_option("--set", a->sets, "Override a system key: key=value (repeatable)");
  cmd->add_option("--excitation", a->excitation, "Excitation: JSON file or TYPE:key=value,… (see DESIGN.md)");
  cmd->add_option("--seed", a->seed, "Seed of random effects (sensor noise) and of random excitations without their own seed")->capture_default_str();
  cmd->add_option("--point", a->point, "Injection point: 1 reference, 2 controller output, 3 output")
      ->check(CLI::Range(1, 3))->capture_default_str();
  cmd->add_option("--axis", a->axis, "Injection axis")->check(CLI::IsMember({"x", "y", "xy"}))->capture_default_str();
  cmd->add_option("--duration", a->duration, "Simulated time [s]")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--rate", a->rate, "Recorded rate [Hz] (1 MHz / integer)")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--signals", a->signals, "Record only these signals (comma-separated names; default all)")
      ->delimiter(',');
  cmd->add_option("--out", a->out, "Record to FILE.csv (streamed) or FILE.mat");
  cmd->add_flag("--clamp", a->clamp, "Keep simulating on the retainer bearing after delevitation (default: stop)");
  cmd->add_flag("--iterate-network", a->iterate_network,
                "Solve the reluctance network exactly at every evaluation instead of expanding it (slower; see "
                "engine/amb/README.md for when it matters, e.g. DCM with saturating iron)");
  cmd->callback([a, set_action] { set_action([a] { return run_simulation(*a); }); });
}

}  // namespace ambstudio::cli
