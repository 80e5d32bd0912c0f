// `ambstudio-cli simulate`: one nonlinear AMB simulation (DESIGN.md command-line contract).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "amb/simulation_request.hpp"
#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_stream.hpp"
#include "io/json_text.hpp"
#include "io/mat_file.hpp"

namespace ambstudio::cli {
namespace {

struct SimulateArgs {
  amb::SimulationRequest request;
  std::vector<std::string> sets;
  std::string request_file, out;
};

// Streams rows to a CSV or a .mat (v7.3) file; nothing at the destination until the run ends.
class FileSink : public amb::SignalSink {
 public:
  explicit FileSink(std::string path) : path_(std::move(path)), mat_(io::extension_of(path_) == "mat") {
    require(path_.empty() || mat_ || io::extension_of(path_) == "csv", path_, "output must be .csv or .mat");
  }
  void begin(const io::TimeSeries& layout) override {
    if (path_.empty()) return;
    if (mat_) mat_writer_ = std::make_unique<io::MatStreamWriter>(path_, layout);
    else csv_ = std::make_unique<io::CsvStreamWriter>(path_, layout);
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

// A record the disk cannot hold is refused before the run: at least 16 bytes a number in CSV (a real record
// averages 19), 8 in .mat.
void require_room_for_record(const std::string& out, const amb::SimulationRequest& r, const amb::SystemParameters& p) {
  const double bytes_per_value = io::extension_of(out) == "mat" ? 8 : 16;
  io::require_free_space(out, amb::record_values(r, p) * bytes_per_value);
}

// The request: the --request file (if given), then every option given on the command line over it.
amb::SimulationRequest request_of(const SimulateArgs& a, const CLI::App& cmd) {
  amb::SimulationRequest r = a.request;
  if (!a.request_file.empty()) {
    r = amb::simulation_request_from_json(io::parse_json_text(io::read_text_file(a.request_file), a.request_file),
                                          a.request_file);
    const amb::SimulationRequest& given = a.request;
    const auto set_if_given = [&](const char* option, auto field) {
      if (cmd.count(option) > 0) r.*field = given.*field;
    };
    set_if_given("--system", &amb::SimulationRequest::system);
    set_if_given("--controller", &amb::SimulationRequest::controller);
    set_if_given("--excitation", &amb::SimulationRequest::excitation);
    set_if_given("--seed", &amb::SimulationRequest::seed);
    set_if_given("--point", &amb::SimulationRequest::point);
    set_if_given("--axis", &amb::SimulationRequest::axis);
    set_if_given("--duration", &amb::SimulationRequest::duration_s);
    set_if_given("--rate", &amb::SimulationRequest::rate_hz);
    set_if_given("--signals", &amb::SimulationRequest::signals);
    set_if_given("--clamp", &amb::SimulationRequest::clamp);
    set_if_given("--iterate-network", &amb::SimulationRequest::iterate_network);
  }
  apply_set_options(a.sets, r.overrides);  // over the request file's `set`
  return r;
}

CommandResult run_simulation(const SimulateArgs& a, const CLI::App& cmd) {
  const amb::SimulationRequest request = request_of(a, cmd);
  amb::PreparedSimulation run = amb::prepare(request);
  run.options.progress = [](double f, const std::string& m) { show_progress(std::cerr, m, f); };
  run.options.cancel = polled_interrupt_token();
  FileSink sink(a.out);
  if (!a.out.empty()) require_room_for_record(a.out, request, run.system);
  const amb::SimulationSummary s = amb::simulate(run.system, run.options, sink);
  CommandResult r;
  r.summary = amb::summary_to_json(s, run.system);
  if (!a.out.empty()) r.summary["out"] = a.out;
  r.text = std::string(s.levitated ? "levitated" : "delevitated at t = " + std::to_string(s.delevitation_time) + " s") +
           ", max radial excursion " + std::to_string(s.max_radial_m * 1e6) + " um, " + std::to_string(s.samples) +
           " samples, " + std::to_string(s.realtime_factor) + "x real time" + (a.out.empty() ? "" : ", wrote " + a.out);
  return r;
}

}  // namespace

void add_simulate_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<SimulateArgs>();
  amb::SimulationRequest& r = a->request;
  auto* cmd = app.add_subcommand("simulate", "Simulate the nonlinear AMB (sensed or self-sensing parameter set)");
  cmd->add_option("--request", a->request_file,
                  "Simulation request JSON (fields as engine/amb/simulation_request.hpp; options given here override it)")
      ->check(non_empty());
  cmd->add_option("--system", r.system, "Bundled system (sensed, self_sensing) or system file")->capture_default_str()->check(non_empty());
  cmd->add_option("--set", a->sets, "Override a system key: key=value (repeatable)");
  cmd->add_option("--controller", r.controller,
                  "Position controller: pid, or a discrete state-space model file with inputs among r_x,r_y,y_x,y_y,"
                  "e_x,e_y and outputs u_x,u_y (default: the system's)")->check(non_empty());
  cmd->add_option("--excitation", r.excitation, "Excitation: JSON file or TYPE:key=value,… (see DESIGN.md)")
      ->check(non_empty());
  cmd->add_option("--seed", r.seed, "Seed of random effects (sensor noise) and of random excitations without their own seed")
      ->check(unsigned_integer())->capture_default_str();
  cmd->add_option("--point", r.point, "Injection point: 1 reference, 2 controller output, 3 output")
      ->check(CLI::Range(1, 3))->capture_default_str();
  cmd->add_option("--axis", r.axis, "Injection axis")->check(CLI::IsMember({"x", "y", "xy"}))->capture_default_str();
  cmd->add_option("--duration", r.duration_s, "Simulated time [s]")->check(finite_positive())->capture_default_str();
  cmd->add_option("--rate", r.rate_hz, "Recorded rate [Hz] (1 MHz / integer)")->check(finite_positive())->capture_default_str();
  cmd->add_option("--signals", r.signals, "Record only these signals (comma-separated names; default all)")
      ->delimiter(',');
  cmd->add_option("--out", a->out, "Record to FILE.csv (streamed) or FILE.mat")->check(non_empty());
  cmd->add_flag("--clamp", r.clamp, "Keep simulating on the retainer bearing after delevitation (default: stop)");
  cmd->add_flag("--iterate-network", r.iterate_network,
                "Solve the reluctance network exactly at every evaluation instead of expanding it (slower; see "
                "engine/amb/README.md for when it matters, e.g. DCM with saturating iron)");
  cmd->callback([a, cmd, set_action] { set_action([a, cmd] { return run_simulation(*a, *cmd); }); });
}

}  // namespace ambstudio::cli
