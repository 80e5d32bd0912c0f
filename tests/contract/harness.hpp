#pragma once
// The CLI contract harness (tests/contract/README.md): runs the real ambstudio-cli as a subprocess in a fresh
// scratch directory, with a timeout, and checks the contract of ../shared/DESIGN.md ("Command-line contract")
// on what it did: exit code, exactly one JSON object on stdout with --json, the message, the files.
#include <nlohmann/json.hpp>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace contract {

/// Paths handed over by CMake (argv of the test binary): the CLI, the source tree, the scratch root, the shim.
struct Config {
  std::string cli, source_dir, work_dir, shim;
  int jobs = 2;
  bool no_memlimit = false;  // --no-memlimit: sanitizer builds (ASan reserves far more address space than RLIMIT_AS allows)
  std::string long_run_s = "5";  // --long-run=S: simulated seconds of the runs that signals interrupt
  bool no_figures = false;   // --no-figures: the engine-only build's CLI has no `figure` command (no Qt)
};
Config& config();
/// Reads --cli=, --source=, --work=, --shim=, --jobs=, --no-memlimit, --no-figures from argv (after gtest took its own).
void parse_config(int argc, char** argv);

struct RunSpec {
  std::vector<std::string> args;  // after the binary
  std::string cwd;
  std::vector<std::string> env;   // extra NAME=VALUE
  double timeout_s = 30;
  long memlimit_mb = 0;           // RLIMIT_AS, 0 = none
  int signal = 0;                 // sent once, signal_after_s after the start (0 = none)
  double signal_after_s = 0;
};

struct RunResult {
  int exit_code = -1;   // when exited normally
  int term_signal = 0;  // when killed by a signal (a crash unless it was ours and the contract allows it)
  bool timed_out = false;
  bool signal_sent = false;
  std::string out, err;
  double wall_s = 0;
  std::string describe() const;  // "exit 3", "killed by signal 11 (SIGSEGV)", "hang (killed after 10 s)"
};

/// Runs config().cli with spec (stdin /dev/null, own process group, SIGINT/SIGTERM at their defaults).
RunResult run_cli(const RunSpec& spec);

/// One entry of a directory tree, as lstat sees it (a regular file with a hash of its content).
struct Entry {
  unsigned mode = 0;
  unsigned long long size = 0, rdev = 0, hash = 0;
  bool operator==(const Entry&) const = default;
};
using Snapshot = std::map<std::string, Entry>;  // relative path (bytes) -> entry
Snapshot snapshot(const std::string& dir);
std::string describe(const Entry& e);
std::string printable(const std::string& bytes);  // \xHH for bytes outside printable ASCII

/// A fresh empty directory (removed first if present).
void fresh_dir(const std::string& dir);
std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& content);

/// The problems with the --json output for a run that exited with `exit_code` (empty: none): exactly one
/// line holding one JSON object, with "ok" and, on failure, "error", "message" (string) and "exit_code" equal
/// to the process's. Sets *parsed to the object when it parses.
std::vector<std::string> json_contract_problems(const RunResult& r, nlohmann::json* parsed);

/// Every number in j is finite and none of the listed keys is null.
std::vector<std::string> finite_summary_problems(const nlohmann::json& j, const std::vector<std::string>& required);

/// Runs f(i) for i in [0, n) on config().jobs threads.
void parallel_for(size_t n, const std::function<void(size_t)>& f);

/// A name usable in a gtest name: [A-Za-z0-9_] only.
std::string slug(const std::string& s, size_t max = 60);

}  // namespace contract
