#include "harness.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace contract {
namespace fs = std::filesystem;

Config& config() {
  static Config c;
  return c;
}

void parse_config(int argc, char** argv) {
  Config& c = config();
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&](const char* prefix) -> std::optional<std::string> {
      const std::string p = prefix;
      if (a.rfind(p, 0) == 0) return a.substr(p.size());
      return std::nullopt;
    };
    if (auto v = value("--cli=")) c.cli = *v;
    else if (auto v = value("--source=")) c.source_dir = *v;
    else if (auto v = value("--work=")) c.work_dir = *v;
    else if (auto v = value("--shim=")) c.shim = *v;
    else if (auto v = value("--jobs=")) c.jobs = std::max(1, std::stoi(*v));
    else if (a == "--no-memlimit") c.no_memlimit = true;
    else if (a == "--no-figures") c.no_figures = true;
    else if (auto v = value("--long-run=")) c.long_run_s = *v;
  }
  if (const char* j = std::getenv("AMB_CONTRACT_JOBS")) c.jobs = std::max(1, std::atoi(j));
  if (c.cli.empty() || c.work_dir.empty()) throw std::runtime_error("contract_tests needs --cli=PATH and --work=DIR");
}

std::string RunResult::describe() const {
  std::ostringstream s;
  if (timed_out) s << "hang (killed after " << wall_s << " s)";
  else if (term_signal) s << "killed by signal " << term_signal << " (" << sigabbrev_np(term_signal) << ")";
  else s << "exit " << exit_code;
  return s.str();
}

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Keeps at most this much of each stream (the rest is drained).
constexpr size_t kKeep = 4 << 20;

}  // namespace

RunResult run_cli(const RunSpec& spec) {
  // Everything the child needs is built before fork: after it, only async-signal-safe calls.
  std::vector<std::string> argv_s = {config().cli};
  argv_s.insert(argv_s.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e) {
    std::string v = *e;
    bool overridden = false;
    for (const auto& x : spec.env)
      if (v.substr(0, v.find('=') + 1) == x.substr(0, x.find('=') + 1)) overridden = true;
    if (!overridden && v.rfind("LD_PRELOAD=", 0) != 0) env_s.push_back(v);
  }
  env_s.push_back("QT_QPA_PLATFORM=offscreen");
  for (const auto& x : spec.env) env_s.push_back(x);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  const double start = now_s();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (int s : {SIGINT, SIGTERM, SIGPIPE, SIGHUP, SIGQUIT}) sigaction(s, &dfl, nullptr);
    if (spec.memlimit_mb > 0 && !config().no_memlimit) {
      struct rlimit rl {};
      rl.rlim_cur = rl.rlim_max = static_cast<rlim_t>(spec.memlimit_mb) << 20;
      setrlimit(RLIMIT_AS, &rl);
    }
    struct rlimit core {};
    setrlimit(RLIMIT_CORE, &core);  // a crash must not leave a core file in the scratch directory
    if (chdir(spec.cwd.c_str()) != 0) _exit(126);
    const int in = open("/dev/null", O_RDONLY);
    dup2(in, 0);
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  RunResult r;
  struct pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  bool open_fd[2] = {true, true};
  int status = 0;
  bool reaped = false;
  char buf[65536];
  while (true) {
    const double t = now_s() - start;
    if (spec.signal && !r.signal_sent && t >= spec.signal_after_s) {
      kill(pid, spec.signal);
      r.signal_sent = true;
    }
    if (!reaped && waitpid(pid, &status, WNOHANG) == pid) reaped = true;
    if (reaped && !open_fd[0] && !open_fd[1]) break;
    if (t > spec.timeout_s) {
      if (!reaped) {
        kill(-pid, SIGKILL);
        waitpid(pid, &status, 0);
        reaped = true;
        r.timed_out = true;
      }
      break;
    }
    if (!open_fd[0] && !open_fd[1]) {  // both closed, still running: wait without polling pipes
      usleep(2000);
      continue;
    }
    int wait_ms = 20;
    if (spec.signal && !r.signal_sent) wait_ms = std::max(0, std::min(20, int((spec.signal_after_s - t) * 1000)));
    struct pollfd active[2];
    int map[2], n = 0;
    for (int k = 0; k < 2; ++k)
      if (open_fd[k]) active[n] = fds[k], map[n++] = k;
    if (poll(active, n, wait_ms) > 0)
      for (int k = 0; k < n; ++k)
        if (active[k].revents & (POLLIN | POLLHUP | POLLERR)) {
          const ssize_t got = read(active[k].fd, buf, sizeof buf);
          if (got <= 0) open_fd[map[k]] = false;
          else if (sinks[map[k]]->size() < kKeep) sinks[map[k]]->append(buf, size_t(got));
        }
  }
  // Drain what is left (the child is gone; the pipes end).
  for (int k = 0; k < 2; ++k) {
    if (!r.timed_out) {
      ssize_t got;
      fcntl(fds[k].fd, F_SETFL, O_NONBLOCK);
      while ((got = read(fds[k].fd, buf, sizeof buf)) > 0)
        if (sinks[k]->size() < kKeep) sinks[k]->append(buf, size_t(got));
    }
    close(fds[k].fd);
  }
  r.wall_s = now_s() - start;
  if (!r.timed_out) {
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status)) r.term_signal = WTERMSIG(status);
  }
  return r;
}

std::string printable(const std::string& bytes) {
  std::string s;
  for (unsigned char c : bytes) {
    if (c >= 32 && c < 127 && c != '\\') s += char(c);
    else if (c == '\\') s += "\\\\";
    else if (c == '\n') s += "\\n";
    else {
      char b[5];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      s += b;
    }
  }
  return s;
}

namespace {

unsigned long long hash_file(const std::string& path) {
  unsigned long long h = 1469598103934665603ull;
  const int fd = open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW);
  if (fd < 0) return 0;
  char buf[1 << 16];
  ssize_t n;
  while ((n = read(fd, buf, sizeof buf)) > 0)
    for (ssize_t k = 0; k < n; ++k) h = (h ^ static_cast<unsigned char>(buf[k])) * 1099511628211ull;
  close(fd);
  return h;
}

void walk(const std::string& root, const std::string& rel, Snapshot& s) {
  std::error_code ec;
  for (fs::directory_iterator it(root + (rel.empty() ? "" : "/" + rel), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::string r = rel.empty() ? name : rel + "/" + name;
    struct stat st {};
    if (lstat((root + "/" + r).c_str(), &st) != 0) continue;
    Entry e;
    e.mode = st.st_mode;
    e.rdev = st.st_rdev;
    if (S_ISREG(st.st_mode)) e.size = st.st_size, e.hash = hash_file(root + "/" + r);
    if (S_ISLNK(st.st_mode)) e.size = st.st_size;
    s[r] = e;
    if (S_ISDIR(st.st_mode)) walk(root, r, s);
  }
}

}  // namespace

Snapshot snapshot(const std::string& dir) {
  Snapshot s;
  walk(dir, "", s);
  return s;
}

std::string describe(const Entry& e) {
  std::ostringstream s;
  const unsigned t = e.mode & S_IFMT;
  s << (t == S_IFREG ? "regular file" : t == S_IFDIR ? "directory" : t == S_IFCHR ? "character device"
       : t == S_IFBLK ? "block device" : t == S_IFIFO ? "FIFO" : t == S_IFLNK ? "symlink" : t == S_IFSOCK ? "socket" : "?");
  if (t == S_IFREG) s << " of " << e.size << " bytes";
  if (t == S_IFCHR || t == S_IFBLK) s << " " << major(e.rdev) << "," << minor(e.rdev);
  return s.str();
}

void fresh_dir(const std::string& dir) {
  std::error_code ec;
  // A case may have left a directory without write permission: restore before removing.
  if (fs::exists(dir, ec))
    for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_directory(ec) && !it->is_symlink(ec)) fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::vector<std::string> json_contract_problems(const RunResult& r, nlohmann::json* parsed) {
  std::vector<std::string> p;
  std::string text = r.out;
  if (!text.empty() && text.back() == '\n') text.pop_back();
  if (text.empty()) return {"JSON contract: nothing on stdout"};
  if (text.find('\n') != std::string::npos) p.push_back("JSON contract: more than one line on stdout");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);  // rejects invalid UTF-8 and trailing content
  } catch (const std::exception& e) {
    p.push_back(std::string("JSON contract: stdout is not one JSON object (") + e.what() + "): " +
                printable(text.substr(0, 300)));
    return p;
  }
  if (!j.is_object()) return {"JSON contract: stdout is JSON but not an object"};
  if (parsed) *parsed = j;
  if (!j.contains("ok") || !j["ok"].is_boolean()) p.push_back("JSON contract: no boolean \"ok\"");
  else if (j["ok"].get<bool>() != (r.exit_code == 0))
    p.push_back("JSON contract: \"ok\" is " + j["ok"].dump() + " with exit code " + std::to_string(r.exit_code));
  if (r.exit_code != 0) {
    if (!j.contains("exit_code") || !j["exit_code"].is_number_integer() || j["exit_code"].get<int>() != r.exit_code)
      p.push_back("JSON contract: \"exit_code\" is " + (j.contains("exit_code") ? j["exit_code"].dump() : "missing") +
                  ", the process exited with " + std::to_string(r.exit_code));
    if (!j.contains("message") || !j["message"].is_string()) p.push_back("JSON contract: no string \"message\"");
    if (!j.contains("error") || !j["error"].is_string()) p.push_back("JSON contract: no string \"error\"");
  }
  return p;
}

std::vector<std::string> finite_summary_problems(const nlohmann::json& j, const std::vector<std::string>& required) {
  std::vector<std::string> p;
  std::function<void(const nlohmann::json&, const std::string&)> visit = [&](const nlohmann::json& v, const std::string& at) {
    if (v.is_number_float() && !std::isfinite(v.get<double>())) p.push_back("non-finite number at " + at);
    if (v.is_object())
      for (auto it = v.begin(); it != v.end(); ++it) visit(it.value(), at + "." + it.key());
    if (v.is_array())
      for (size_t k = 0; k < v.size(); ++k) visit(v[k], at + "[" + std::to_string(k) + "]");
  };
  visit(j, "");
  for (const auto& k : required)
    if (!j.contains(k) || j[k].is_null()) p.push_back("summary key '" + k + "' is missing or null");
  return p;
}

void parallel_for(size_t n, const std::function<void(size_t)>& f) {
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  const size_t jobs = std::min<size_t>(std::max(1, config().jobs), std::max<size_t>(1, n));
  for (size_t t = 0; t < jobs; ++t)
    pool.emplace_back([&] {
      for (size_t i; (i = next++) < n;) f(i);
    });
  for (auto& t : pool) t.join();
}

std::string slug(const std::string& s, size_t max) {
  std::string o;
  for (unsigned char c : s) {
    if (std::isalnum(c)) o += char(c);
    else if (!o.empty() && o.back() != '_') o += '_';
    if (o.size() >= max) break;
  }
  while (!o.empty() && o.back() == '_') o.pop_back();
  return o.empty() ? "x" : o;
}

}  // namespace contract
