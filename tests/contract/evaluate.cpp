#include "evaluate.hpp"

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <algorithm>
#include <regex>
#include <set>
#include <sstream>

namespace contract {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string exits_text(const std::vector<int>& e) {
  std::string s;
  for (int x : e) s += (s.empty() ? "" : " or ") + std::to_string(x);
  return s;
}

}  // namespace

std::string Outcome::summary() const {
  if (!skipped.empty()) return "skipped: " + skipped;
  std::string s = run.describe();
  std::string msg;
  if (json.is_object() && json.contains("message") && json["message"].is_string()) msg = json["message"].get<std::string>();
  else if (json.is_object()) msg = json.dump().substr(0, 200);
  else if (!run.out.empty()) msg = "stdout: " + run.out.substr(0, 200);
  else msg = "stderr: " + run.err.substr(run.err.size() > 200 ? run.err.size() - 200 : 0);
  for (char& c : msg)
    if (c == '\r') c = ' ';
  return s + ": " + printable(msg.substr(0, 240));
}

Outcome evaluate(const Case& c, const std::map<std::string, std::string>& files, const std::string& dir,
                 const ExtraCheck& extra) {
  Outcome o;
  if (config().no_figures && std::find(c.args.begin(), c.args.end(), "figure") != c.args.end()) {
    o.skipped = "this build's CLI has no figure command (engine-only build)";
    return o;
  }
  // `discrepancy --report` draws its page's figures with Qt: the engine-only CLI refuses it (exit 2).
  if (config().no_figures && std::find(c.args.begin(), c.args.end(), "--report") != c.args.end()) {
    o.skipped = "this build's CLI draws no HTML report (engine-only build)";
    return o;
  }
  if (config().no_memlimit && c.memlimit_mb > 0) {
    o.skipped = "needs an address-space limit, which the sanitizer runtime cannot run under";
    return o;
  }
  fresh_dir(dir);
  for (const auto& f : c.with) write_file(dir + "/" + f, files.at(f));
  for (const auto& [name, kind] : c.special) {
    const std::string p = dir + "/" + name;
    int rc = 0;
    if (kind == "chardev") rc = ::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, 3));  // a copy of /dev/null
    else if (kind == "fifo") rc = ::mkfifo(p.c_str(), 0666);
    else rc = ::mkdir(p.c_str(), 0755);
    if (rc != 0) {
      o.skipped = "cannot create the " + kind + " " + printable(name) + " here (mknod needs CAP_MKNOD)";
      return o;
    }
  }
  const Snapshot before = snapshot(dir);
  RunSpec spec;
  spec.args = c.args;
  spec.cwd = dir;
  spec.timeout_s = c.timeout_s;
  spec.memlimit_mb = c.memlimit_mb;
  o.run = run_cli(spec);
  const Snapshot after = snapshot(dir);
  const RunResult& r = o.run;
  auto& p = o.problems;

  if (r.timed_out) p.push_back("hang: no exit within " + std::to_string(int(c.timeout_s)) + " s");
  else if (r.term_signal) p.push_back("crash: " + r.describe());
  else if (std::find(c.exits.begin(), c.exits.end(), r.exit_code) == c.exits.end())
    p.push_back("wrong exit code: expected " + exits_text(c.exits) + ", got " + std::to_string(r.exit_code));

  const bool exited = !r.timed_out && !r.term_signal;
  if (c.json() && !c.plain && exited) {
    for (auto& q : json_contract_problems(r, &o.json)) p.push_back(q);
    if (r.exit_code == 0 && o.json.is_object())
      for (auto& q : finite_summary_problems(o.json, {})) p.push_back("JSON contract: " + q);
  } else if (c.plain && exited && r.out.empty()) {
    p.push_back("message: nothing on stdout");
  }

  if (exited) {
    std::string msg;
    if (r.exit_code != 0 && o.json.is_object() && o.json.contains("message") && o.json["message"].is_string())
      msg = o.json["message"].get<std::string>();
    else if (r.exit_code != 0) msg = r.err;  // no --json, or its JSON broke (reported above): stderr
    else if (r.exit_code == 0) msg = r.out;
    if (!c.regex.empty() && !std::regex_search(msg, std::regex(c.regex, std::regex::ECMAScript)))
      p.push_back("message: '" + printable(msg.substr(0, 300)) + "' does not match /" + printable(c.regex) + "/");
    if (!c.not_regex.empty() && std::regex_search(msg, std::regex(c.not_regex, std::regex::ECMAScript)))
      p.push_back("message: '" + printable(msg.substr(0, 300)) + "' matches /" + printable(c.not_regex) + "/, which it must not");
  }

  const bool success = exited && r.exit_code == 0;
  for (const auto& [path, e] : after) {
    if (before.count(path)) continue;
    const bool parent_new = path.find('/') != std::string::npos;
    if (success && contains(c.expect, path) && !parent_new) continue;
    p.push_back("file left behind: " + printable(path) + " (" + describe(e) + ")");
  }
  for (const auto& [path, e] : before) {
    const auto it = after.find(path);
    const bool may_change = success && contains(c.expect, path);
    if (it == after.end()) {
      if (!may_change) p.push_back("destination touched: " + printable(path) + " (" + describe(e) + ") was removed");
    } else if (!(it->second == e) && !may_change) {
      p.push_back("destination touched: " + printable(path) + " was a " + describe(e) + ", is now a " + describe(it->second));
    }
  }
  if (success)
    for (const auto& out : c.expect) {
      const auto it = after.find(out);
      if (it == after.end() || !S_ISREG(it->second.mode) || it->second.size == 0)
        p.push_back("output: " + printable(out) + " is missing or empty after a successful run");
    }
  if (extra && exited) {
    nlohmann::json none;
    for (auto& q : extra(c, r, o.json.is_object() ? o.json : none)) p.push_back(q);
  }
  return o;
}

}  // namespace contract
