// `ambstudio-cli fagraph`: the frequency-amplitude graph of a system (engine/fagraph, reference section
// 3.2.3), DESIGN.md command-line contract.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>

#include "amb/simulation_request.hpp"
#include "amb/system_parameters.hpp"
#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/errors.hpp"
#include "fagraph/graph_json.hpp"
#include "io/atomic_file.hpp"

namespace ambstudio::cli {
namespace {

struct FagraphArgs {
  std::string system = "sensed", axis = "y", amplitudes, out;
  std::vector<std::string> sets;
  int point = 1;
  fagraph::GraphOptions graph;
  int threads = 0;
};

// The amplitude list as written; the engine checks the values (≤ 0, NaN: exit 3 naming amplitudes[i]).
std::vector<double> parse_amplitudes(const std::string& text) {
  std::vector<double> a;
  if (text.empty()) return a;
  std::size_t start = 0;
  for (std::size_t i = 0; start <= text.size(); ++i) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    double v = 0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), v);
    require(!item.empty() && error == std::errc() && end == item.data() + item.size(),
            "amplitudes[" + std::to_string(i) + "]", "'" + item + "' is not a number");
    a.push_back(v);
    start = comma + 1;
  }
  return a;
}

fagraph::GraphOptions graph_options(const FagraphArgs& a) {
  fagraph::GraphOptions o = a.graph;
  o.amplitudes = parse_amplitudes(a.amplitudes);
  o.point = static_cast<amb::InjectionPoint>(a.point);
  o.axis = a.axis == "x" ? amb::InjectionAxis::X : a.axis == "y" ? amb::InjectionAxis::Y : amb::InjectionAxis::XY;
  o.progress = [](double f, const std::string& m) { show_progress(std::cerr, m, f); };
  o.cancel = polled_interrupt_token();
  return o;
}

std::string boundary_text(const std::optional<double>& f) {
  return f ? std::to_string(*f) : std::string("-");
}

CommandResult run_fagraph(const FagraphArgs& a) {
  std::map<std::string, std::string> overrides;
  apply_set_options(a.sets, overrides);
  const fagraph::GraphOptions options = graph_options(a);
  const amb::SystemParameters system = amb::load_system(a.system, overrides);
  jobs::ThreadPool pool(a.threads);
  const fagraph::FrequencyAmplitudeGraph graph = fagraph::compute_graph(system, options, pool);
  CommandResult r;
  r.summary = fagraph::graph_to_json(graph);
  require_finite_summary(r.summary);
  if (!a.out.empty()) {
    io::write_text_atomically(a.out, r.summary.dump(2) + "\n");
    r.summary["out"] = a.out;
  }
  r.text = "amplitude  f_ab [Hz]  f_bc [Hz]  f_d [Hz]\n";
  for (const auto& row : graph.rows)
    r.text += std::to_string(row.amplitude) + "  " + boundary_text(row.f_ab_hz) + "  " + boundary_text(row.f_bc_hz) +
              "  " + boundary_text(row.f_d_hz) + "\n";
  r.text += graph.consistency.consistent ? "consistent" : "not consistent:";
  for (const auto& issue : graph.consistency.issues) r.text += "\n  " + issue.message;
  if (!a.out.empty()) r.text += "\nwrote " + a.out;
  return r;
}

}  // namespace

void add_fagraph_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<FagraphArgs>();
  fagraph::GraphOptions& g = a->graph;
  auto* cmd = app.add_subcommand("fagraph", "Frequency-amplitude graph: region boundaries A/B, B/C, D per amplitude (section 3.2.3)");
  cmd->add_option("--system", a->system, "Bundled system (sensed, self_sensing) or system file")->capture_default_str()->check(non_empty());
  cmd->add_option("--set", a->sets, "Override a system key: key=value (repeatable)");
  cmd->add_option("--point", a->point, "Injection point: 1 reference [m], 2 controller output [A]")
      ->check(CLI::Range(1, 2))->capture_default_str();
  cmd->add_option("--axis", a->axis, "Injection axis (regions are detected on y)")
      ->check(CLI::IsMember({"x", "y", "xy"}))->capture_default_str();
  cmd->add_option("--amplitudes", a->amplitudes, "Sweep amplitudes A1,A2,… (peak, SI units of the point)")->required();
  cmd->add_option("--fmax", g.sweep.f_max_hz, "Highest sweep frequency [Hz]")->required();
  cmd->add_option("--fmin", g.sweep.f_min_hz, "First sweep frequency [Hz]")->capture_default_str();
  cmd->add_option("--step", g.sweep.step_hz, "Frequency increment per period at high frequencies [Hz]")->capture_default_str();
  cmd->add_option("--zeta", g.detection.zeta_m, "ζ: gradient change that starts region B [m] (step 6)")->capture_default_str();
  cmd->add_option("--wave", g.wave_size, "Sweeps per wave: later waves end at the lowest delevitation frequency so far (step 7)")
      ->capture_default_str();
  cmd->add_option("--seed", g.seed, "Seed of random effects (sensor noise)")->check(unsigned_integer())->capture_default_str();
  cmd->add_option("--threads", a->threads, "Worker threads (0 = one per core; results do not depend on it)")
      ->check(CLI::Range(0, 1024))->capture_default_str();
  cmd->add_option("--out", a->out, "Write the graph to FILE.json (format ambstudio.fagraph/1)")->check(non_empty());
  cmd->callback([a, set_action] { set_action([a] { return run_fagraph(*a); }); });
}

}  // namespace ambstudio::cli
