#include "app/cli/cli_app.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstring>
#include <functional>
#include <iostream>

#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/atomic_file.hpp"

namespace ambstudio::cli {
namespace {

// State the signal handler reads: plain atomics and buffers filled before the handlers are installed.
std::atomic<bool> json_mode{false}, progress_line_open{false}, polling_command{false};
std::atomic<int> interrupt_signal{0};  // the first SIGINT/SIGTERM received, 0 before
// Never destroyed: a signal can arrive while exit() runs the static destructors (and LeakSanitizer), after
// main() returned; a token destroyed by then would be written to after its free.
const jobs::CancellationToken& interrupt_token = *new jobs::CancellationToken;

// One JSON line whatever the strings hold: messages are UTF-8 already (core/errors.hpp), and a summary's
// strings that are not (an --out name given in another encoding) have their bad bytes replaced by U+FFFD.
std::string json_line(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// One line for stderr/JSON: the error message and the exit code it maps to.
int report(const std::string& kind, const std::string& message, int code, bool json, std::ostream& out,
           std::ostream& err) {
  end_progress_line(err);
  if (json) out << json_line({{"ok", false}, {"error", kind}, {"message", message}, {"exit_code", code}});
  err << "ambstudio-cli: " << message << "\n";
  return code;
}

void write_fd(int fd, const char* text) {
  for (std::size_t left = std::strlen(text); left > 0;) {
    const ssize_t n = ::write(fd, text, left);
    if (n <= 0) return;
    text += n, left -= std::size_t(n);
  }
}

// SIGINT/SIGTERM: a command that polls interrupt_token stops at its next check and unwinds normally (its
// writers remove their temporaries, the report says "cancelled"). Otherwise, or on a second signal, the
// temporaries are removed here and the process ends at once, with the same report.
extern "C" void on_interrupt(int signal_number) {
  if (polling_command.load() && interrupt_signal.exchange(signal_number) == 0) {
    interrupt_token.cancel();
    return;
  }
  io::remove_open_temporaries();
  const bool term = signal_number == SIGTERM;
  if (progress_line_open.load()) write_fd(2, "\n");
  write_fd(2, term ? "ambstudio-cli: cancelled (SIGTERM)\n" : "ambstudio-cli: cancelled (SIGINT)\n");
  if (json_mode.load())
    write_fd(1, term ? R"j({"error":"cancelled","exit_code":5,"message":"cancelled (SIGTERM)","ok":false})j" "\n"
                     : R"j({"error":"cancelled","exit_code":5,"message":"cancelled (SIGINT)","ok":false})j" "\n");
  ::_exit(kCancelled);
}

// An unknown first word or option before the command, named (CLI11 would only say that a subcommand is
// required).
std::string unknown_command(const CLI::App& app, int argc, char** argv) {
  std::string names;
  for (const auto* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
  for (int k = 1; k < argc; ++k) {
    const std::string word = argv[k];
    if (word == "--json") continue;
    if (!word.empty() && word[0] == '-') return "unknown option '" + word + "' before the command (" + names + ")";
    for (const auto* sub : app.get_subcommands({}))
      if (sub->get_name() == word) return "";
    return "unknown command '" + word + "' (expected one of " + names + ")";
  }
  return "";
}

// The key path of the first NaN or Inf number in j ("network.flux_radius", "poles[3][0]") and its value
// (nlohmann would print it as null, hiding it), or "".
std::string first_non_finite(const nlohmann::json& j, const std::string& path, double& value) {
  if (j.is_number_float()) return std::isfinite(value = j.get<double>()) ? "" : path;
  if (j.is_object())
    for (const auto& [key, item] : j.items())
      if (std::string p = first_non_finite(item, path.empty() ? key : path + "." + key, value); !p.empty()) return p;
  if (j.is_array())
    for (std::size_t k = 0; k < j.size(); ++k)
      if (std::string p = first_non_finite(j[k], path + "[" + std::to_string(k) + "]", value); !p.empty()) return p;
  return "";
}

int run_parsed(const std::function<CommandResult()>& action, bool json, std::ostream& out, std::ostream& err) {
  try {
    CommandResult r = action();
    require_finite_summary(r.summary);
    end_progress_line(err);
    if (json) {
      r.summary["ok"] = true;
      out << json_line(r.summary);
    } else {
      out << r.text << (r.text.empty() || r.text.back() == '\n' ? "" : "\n");
    }
    return kOk;
  } catch (const InvalidInput& e) {
    return report("invalid_input", e.what(), kInvalidInput, json, out, err);
  } catch (const NumericalFailure& e) {
    return report("numerical_failure", e.what(), kNumericalFailure, json, out, err);
  } catch (const Cancelled&) {
    const int signal_number = interrupt_signal.load();
    const std::string why = signal_number == SIGTERM ? " (SIGTERM)" : signal_number == SIGINT ? " (SIGINT)" : "";
    return report("cancelled", "cancelled" + why, kCancelled, json, out, err);
  } catch (const std::bad_alloc&) {
    return report("error", "out of memory", kOther, json, out, err);
  } catch (const std::exception& e) {
    return report("error", e.what(), kOther, json, out, err);
  } catch (...) {
    return report("error", "unknown error", kOther, json, out, err);
  }
}

}  // namespace

void require_finite_summary(const nlohmann::json& summary) {
  double value = 0;
  const std::string path = first_non_finite(summary, "", value);
  if (!path.empty()) throw NumericalFailure("the result '" + path + "' is " + format_number(value) + ", not a finite number");
}

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const jobs::CancellationToken& polled_interrupt_token() {
  polling_command.store(true);
  return interrupt_token;
}

void apply_set_options(const std::vector<std::string>& sets, std::map<std::string, std::string>& overrides) {
  for (const auto& s : sets) {
    const auto [key, value] = amb::parse_override(s);
    overrides.insert_or_assign(key, value);
  }
}

void show_progress(std::ostream& err, const std::string& what, double fraction) {
  err << "\r" << what << " " << int(fraction * 100) << " %" << std::flush;
  progress_line_open.store(true);
}

void end_progress_line(std::ostream& err) {
  if (progress_line_open.exchange(false)) err << "\r" << std::string(30, ' ') << "\r" << std::flush;
}

int run_cli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"AMB Studio command line: robustness estimation of (self-sensing) active magnetic bearings",
               "ambstudio-cli"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ambstudio-cli ") + AMBSTUDIO_VERSION);
  bool json = false;
  app.add_flag("--json", json, "Print one JSON object on stdout and nothing else there (not for --help, --version)");
  std::function<CommandResult()> action;
  auto set_action = [&](std::function<CommandResult()> a) { action = std::move(a); };
#ifndef AMBSTUDIO_NO_FIGURES  // the engine-only build (app/CMakeLists.txt) has no Qt
  add_figure_command(app, set_action);
#endif
  add_mu_command(app, set_action);
  add_simulate_command(app, set_action);
  add_lti_command(app, set_action);
  add_fagraph_command(app, set_action);
  add_identify_command(app, set_action);
  add_identify_amb_command(app, set_action);
  add_diagnose_command(app, set_action);
  add_discrepancy_command(app, set_action);
  add_weights_command(app, set_action);
  add_montecarlo_command(app, set_action);
  for (auto* sub : app.get_subcommands({})) sub->add_flag("--json", json, "Print one JSON object on stdout");

  // A usage error can stop the parser before it stores --json, which must still hold for the error report.
  for (int k = 1; k < argc; ++k) json = json || std::string(argv[k]) == "--json";
  json_mode.store(json);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kOk;
  } catch (const CLI::CallForVersion&) {
    out << app.version() << "\n";
    return kOk;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      app.exit(e, out, err);
      return kOk;
    }
    const std::string unknown = unknown_command(app, argc, argv);
    return report("usage", unknown.empty() ? e.what() : unknown, kUsage, json, out, err);
  }
  return run_parsed(action, json, out, err);
}

}  // namespace ambstudio::cli
