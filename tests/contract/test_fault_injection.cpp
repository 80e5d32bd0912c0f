// Fault injection: (a) a full disk, by the LD_PRELOAD shim enospc_shim.c, at several byte limits for every kind
// of output file; (b) SIGINT and SIGTERM at seeded random times into a long `simulate --out`. After each: no
// crash; exit 3 (full disk) or 5 (cancelled) with one JSON object; no temporary file left; nothing under the
// final name unless it is complete (the same as a run without the fault).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <random>
#include <regex>
#include <set>

#include "harness.hpp"
#include "io/time_series.hpp"

namespace contract {
namespace {

enum class Kind { Bytes, Pdf, Mat };

struct Writer {
  std::string name;
  std::vector<std::string> args;  // after --json
  std::string out;
  Kind kind;
};

const std::vector<Writer>& writers() {
  static const std::vector<Writer> w = {
      {"figure_bode_svg", {"figure", "bode", "--from", "plant.json", "--out", "o.svg", "--points", "20000"}, "o.svg", Kind::Bytes},
      {"figure_bode_pdf", {"figure", "bode", "--from", "plant.json", "--out", "o.pdf", "--points", "20000"}, "o.pdf", Kind::Pdf},
      {"figure_bode_png", {"figure", "bode", "--from", "plant.json", "--out", "o.png"}, "o.png", Kind::Bytes},
      {"simulate_csv", {"simulate", "--duration", "0.05", "--out", "r.csv"}, "r.csv", Kind::Bytes},
      {"simulate_mat", {"simulate", "--duration", "0.05", "--rate", "100000", "--out", "r.mat"}, "r.mat", Kind::Mat},
      {"mu_json", {"mu", "--benchmark", "appendix-c", "--out", "b.json"}, "b.json", Kind::Bytes},
  };
  return w;
}

std::string dir_of(const std::string& group, const std::string& name) { return config().work_dir + "/" + group + "/" + name; }

void put_inputs(const std::string& dir) {
  write_file(dir + "/plant.json", read_file(config().source_dir + "/resources/examples/appendix_c_plant.json"));
}

RunSpec spec_for(const Writer& w, const std::string& dir) {
  RunSpec s;
  s.args = {"--json"};
  s.args.insert(s.args.end(), w.args.begin(), w.args.end());
  s.cwd = dir;
  s.timeout_s = 30;
  return s;
}

// Is `candidate` the same output as `reference`? Bytes: identical. PDF: same size, trailer present (the
// creation date differs). .mat: read back (in a child process: a damaged HDF5 file may crash the reader) with
// the same names and values.
bool complete(Kind kind, const std::string& candidate, const std::string& reference) {
  if (kind == Kind::Bytes) return read_file(candidate) == read_file(reference);
  if (kind == Kind::Pdf) {
    const std::string c = read_file(candidate), r = read_file(reference);
    return c.size() == r.size() && c.size() > 6 && c.find("%%EOF", c.size() - 8) != std::string::npos;
  }
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      const auto a = ambstudio::io::read_time_series(candidate), b = ambstudio::io::read_time_series(reference);
      _exit(a.names == b.names && a.values.rows() == b.values.rows() && a.values == b.values ? 0 : 1);
    } catch (...) {
      _exit(2);
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// The reference output of a writer, made once per test run without any fault (not taken from an earlier run's
// scratch directory: that one may come from an older CLI, whose last digits may differ).
std::string reference_of(const Writer& w, const std::string& group) {
  static std::set<std::string> made;
  const std::string dir = dir_of(group, w.name + "/reference");
  const std::string path = dir + "/" + w.out;
  if (made.count(path) && !read_file(path).empty()) return path;
  made.insert(path);
  fresh_dir(dir);
  put_inputs(dir);
  const RunResult r = run_cli(spec_for(w, dir));
  if (r.exit_code != 0) throw std::runtime_error("reference run of " + w.name + " failed: " + r.describe() + " " + r.out);
  return path;
}

// What the fault left in dir, beside the inputs: the final file if any, and every other new entry.
struct Leftovers {
  bool final_present = false;
  std::vector<std::string> others;
};
Leftovers leftovers(const std::string& dir, const std::string& out) {
  Leftovers l;
  for (const auto& [path, e] : snapshot(dir)) {
    if (path == "plant.json") continue;
    if (path == out) l.final_present = true;
    else l.others.push_back(printable(path) + " (" + describe(e) + ")");
  }
  return l;
}

// ---- (a) full disk ----
class FullDisk : public ::testing::TestWithParam<size_t> {};

TEST_P(FullDisk, RefusesCleanly) {
  ASSERT_FALSE(config().shim.empty()) << "no --shim=";
  const Writer& w = writers().at(GetParam());
  if (config().no_figures && w.args.front() == "figure") GTEST_SKIP() << "this build's CLI has no figure command";
  const std::string ref = reference_of(w, "full_disk");
  const long long size = static_cast<long long>(read_file(ref).size());
  ASSERT_GT(size, 100);
  const std::vector<long long> limits = {0, 1, 100, size / 4, size / 2, size - 1, 64 * size + (64 << 20)};
  for (const long long limit : limits) {
    const bool ample = limit > size;
    SCOPED_TRACE(w.name + " with " + std::to_string(limit) + " bytes free (complete output: " + std::to_string(size) + ")");
    const std::string dir = dir_of("full_disk", w.name + "/limit_" + std::to_string(limit));
    fresh_dir(dir);
    put_inputs(dir);
    RunSpec s = spec_for(w, dir);
    s.env = {"LD_PRELOAD=" + config().shim, "AMB_ENOSPC_AFTER=" + std::to_string(limit), "AMB_ENOSPC_REPORT=1",
             "ASAN_OPTIONS=verify_asan_link_order=0"};
    const RunResult r = run_cli(s);
    ASSERT_FALSE(r.timed_out) << "hang";
    EXPECT_EQ(r.term_signal, 0) << "crash: " << r.describe() << "\n" << r.err.substr(0, 2000);
    const auto at = r.err.find("enospc-shim:");
    SCOPED_TRACE(at == std::string::npos ? std::string("no shim report") : r.err.substr(at, r.err.find('\n', at) - at));
    if (!r.term_signal) {
      EXPECT_NE(at, std::string::npos) << "the shim did not report: was it preloaded?";
    }
    if (r.term_signal) {
      const Leftovers l = leftovers(dir, w.out);
      for (const auto& o : l.others) ADD_FAILURE() << "file left behind after the crash: " << o;
      continue;
    }
    nlohmann::json j;
    for (const auto& p : json_contract_problems(r, &j)) ADD_FAILURE() << p;
    const Leftovers l = leftovers(dir, w.out);
    for (const auto& o : l.others) ADD_FAILURE() << "file left behind: " << o;
    if (ample) {
      EXPECT_EQ(r.exit_code, 0) << "with ample space: " << r.describe() << " " << r.out;
      EXPECT_TRUE(l.final_present && complete(w.kind, dir + "/" + w.out, ref)) << "with ample space, no complete output";
      continue;
    }
    if (r.exit_code == 0) {
      // Only possible if the output fitted after all (sparse writes): then it must be complete.
      EXPECT_TRUE(l.final_present && complete(w.kind, dir + "/" + w.out, ref))
          << "exit 0 with a full disk and " << (l.final_present ? "an incomplete " + w.out + " of " +
                                                    std::to_string(read_file(dir + "/" + w.out).size()) + " bytes"
                                                              : "no " + w.out);
    } else {
      EXPECT_EQ(r.exit_code, 3) << r.describe() << " " << r.out;
      EXPECT_FALSE(l.final_present) << w.out << " exists after a failed write (" << read_file(dir + "/" + w.out).size()
                                    << " bytes)";
      if (j.is_object()) {
        const std::string m = j.value("message", "");
        EXPECT_NE(m.find(w.out), std::string::npos) << "the message does not name " << w.out << ": " << printable(m);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Writers, FullDisk, ::testing::Range<size_t>(0, writers().size()),
                         [](const ::testing::TestParamInfo<size_t>& i) { return writers()[i.param].name; });

// ---- (b) SIGINT / SIGTERM ----
struct SignalRun {
  std::string name;
  Writer writer;
  int trials;
};

class Cancel : public ::testing::TestWithParam<size_t> {};

const std::vector<SignalRun>& signal_runs() {
  static const std::vector<SignalRun> v = {
      {"simulate_csv", {"simulate_csv", {"simulate", "--duration", "5", "--out", "r.csv"}, "r.csv", Kind::Bytes}, 6},
      {"simulate_mat", {"simulate_mat", {"simulate", "--duration", "5", "--out", "r.mat"}, "r.mat", Kind::Mat}, 4},
  };
  return v;
}

unsigned seed() {
  const char* s = std::getenv("AMB_CONTRACT_SEED");
  return s ? unsigned(std::strtoul(s, nullptr, 10)) : 20240607u;
}

TEST_P(Cancel, CleansUpAndSaysCancelled) {
  SignalRun run = signal_runs().at(GetParam());
  run.writer.args.at(2) = config().long_run_s;  // the simulated duration (--long-run, read after the table)
  const std::string ref = reference_of(run.writer, "signals");
  // How long the whole run takes here: signals fall inside it (a few after it, which must then change nothing).
  double wall = 0;
  {
    const std::string dir = dir_of("signals", run.name + "/timing");
    fresh_dir(dir);
    const RunResult r = run_cli(spec_for(run.writer, dir));
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    wall = r.wall_s;
  }
  std::mt19937 g(seed() + unsigned(GetParam()));
  // Not before main() has installed the handlers: loading the binary's shared libraries (Qt for `figure`)
  // takes about 0.1 s (more under ASan), and a signal then kills a process that has written nothing yet.
  RunSpec version;
  version.args = {"--version"};
  version.cwd = dir_of("signals", run.name + "/timing");
  const double startup = run_cli(version).wall_s;
  std::uniform_real_distribution<double> when(std::max(0.3, 3 * startup), 0.95 * wall);
  // The last trial aims at the process's exit (static destructors, LeakSanitizer's check): the handler
  // must not touch state destroyed by then (it once wrote to the freed cancellation token there).
  for (int trial = 0; trial <= run.trials; ++trial) {
    const int sig = trial % 2 ? SIGTERM : SIGINT;
    const double t = trial < run.trials ? when(g) : std::max(0.3, wall - 0.5 * startup);
    SCOPED_TRACE(run.name + ": " + sigabbrev_np(sig) + " after " + std::to_string(t) + " s of " + std::to_string(wall) +
                 " s (AMB_CONTRACT_SEED=" + std::to_string(seed()) + ")");
    const std::string dir = dir_of("signals", run.name + "/trial_" + std::to_string(trial));
    fresh_dir(dir);
    RunSpec s = spec_for(run.writer, dir);
    s.signal = sig;
    s.signal_after_s = t;
    const RunResult r = run_cli(s);
    ASSERT_FALSE(r.timed_out) << "hang after the signal";
    const Leftovers l = leftovers(dir, run.writer.out);
    for (const auto& o : l.others) ADD_FAILURE() << "file left behind: " << o;
    if (r.term_signal) {
      ADD_FAILURE() << "killed by the signal (" << r.describe() << "): no cleanup, no exit code 5; stderr ends: "
                    << printable(r.err.substr(r.err.size() > 2000 ? r.err.size() - 2000 : 0));
      EXPECT_FALSE(l.final_present && !complete(run.writer.kind, dir + "/" + run.writer.out, ref)) << "incomplete output";
      continue;
    }
    if (r.exit_code == 0) {  // finished before the signal arrived
      EXPECT_TRUE(l.final_present && complete(run.writer.kind, dir + "/" + run.writer.out, ref)) << "exit 0, output incomplete";
      continue;
    }
    EXPECT_EQ(r.exit_code, 5) << r.describe() << " " << r.out;
    nlohmann::json j;
    for (const auto& p : json_contract_problems(r, &j)) ADD_FAILURE() << p;
    if (j.is_object()) {
      EXPECT_EQ(j.value("error", ""), "cancelled") << j.dump();
    }
    EXPECT_FALSE(l.final_present && !complete(run.writer.kind, dir + "/" + run.writer.out, ref))
        << run.writer.out << " is there but incomplete";
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, Cancel, ::testing::Range<size_t>(0, signal_runs().size()),
                         [](const ::testing::TestParamInfo<size_t>& i) { return signal_runs()[i.param].name; });

}  // namespace
}  // namespace contract
