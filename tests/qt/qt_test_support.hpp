#pragma once
// Helpers shared by the Qt suites: turning the event loop until something happened, and running the command
// line in-process.
#include <QCoreApplication>
#include <QElapsedTimer>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/cli_app.hpp"

namespace ambstudio::qt_tests {

/// Turns the event loop until `done()` holds or `timeout_ms` have passed.
template <class Done>
void process_events_until(Done done, int timeout_ms) {
  QElapsedTimer clock;
  clock.start();
  while (!done() && clock.elapsed() < timeout_ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
}

struct CliRun {
  int code;
  std::string out, err;
};

/// `ambstudio-cli ARGS…` in this process: its exit code, stdout and stderr.
inline CliRun run_cli_args(std::vector<std::string> args) {
  args.insert(args.begin(), "ambstudio-cli");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  const int code = cli::run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

}  // namespace ambstudio::qt_tests
