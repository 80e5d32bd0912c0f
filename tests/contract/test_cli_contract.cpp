// The CLI contract from a table of cases (cases.txt) and the --set sweep over every system key: each case runs
// the real ambstudio-cli in its own scratch directory (evaluate.hpp). Cases run two at a time when the suite
// starts; each test then reports its own case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <regex>

#include "amb/system_parameters.hpp"
#include "case_table.hpp"
#include "evaluate.hpp"

namespace contract {
namespace {

const Table& table() {
  static const Table t = parse_table(read_file(config().source_dir + "/tests/contract/cases.txt"), config().source_dir);
  return t;
}

// Runs, in parallel, the cases of the current suite that are selected (by --gtest_filter), once.
template <class Param>
void run_selected(const std::vector<Case>& cases, const std::map<std::string, std::string>& files,
                  const std::string& subdir, std::map<int, Outcome>& outcomes, const ExtraCheck& extra) {
  const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
  std::map<std::string, size_t> by_name;
  for (size_t i = 0; i < cases.size(); ++i) by_name[Param::name_of(cases, i)] = i;
  std::vector<size_t> selected;
  for (int k = 0; k < suite->total_test_count(); ++k) {
    const auto* info = suite->GetTestInfo(k);
    if (!info->should_run()) continue;
    std::string n = info->name();
    n = n.substr(n.find('/') + 1);
    if (by_name.count(n)) selected.push_back(by_name[n]);
  }
  std::mutex m;
  parallel_for(selected.size(), [&](size_t s) {
    const size_t i = selected[s];
    Outcome o = evaluate(cases[i], files, config().work_dir + "/" + subdir + "/" + Param::name_of(cases, i), extra);
    std::lock_guard<std::mutex> lock(m);
    outcomes[int(i)] = std::move(o);
  });
}

void report(const Case& c, const Outcome& o, const std::string& where) {
  if (!o.skipped.empty()) GTEST_SKIP() << o.skipped;
  std::string args;
  for (const auto& a : c.args) args += " " + printable(a);
  if (o.problems.empty()) return;
  std::string all;
  for (const auto& q : o.problems) all += "\n  - " + q;
  ADD_FAILURE() << where << ": ambstudio-cli" << args << "\n  actual: " << o.summary() << all;
}

// ---- the table ----

class Table_ : public ::testing::TestWithParam<size_t> {
 public:
  static std::string name_of(const std::vector<Case>& cases, size_t i) {
    return "L" + std::to_string(cases[i].line) + "_" + slug(cases[i].name, 70);
  }
  static void SetUpTestSuite() {
    try {
      run_selected<Table_>(table().cases, table().files, "cases", outcomes(), {});
    } catch (const std::exception& e) {
      setup_error() = e.what();
    }
  }
  static std::map<int, Outcome>& outcomes() {
    static std::map<int, Outcome> o;
    return o;
  }
  static std::string& setup_error() {
    static std::string e;
    return e;
  }
};

TEST_P(Table_, Case) {
  ASSERT_EQ(Table_::setup_error(), "");
  const Case& c = table().cases.at(GetParam());
  ASSERT_TRUE(Table_::outcomes().count(int(GetParam())));
  report(c, Table_::outcomes().at(int(GetParam())), "cases.txt:" + std::to_string(c.line));
}

std::vector<size_t> table_indices() {
  std::vector<size_t> v;
  try {
    for (size_t i = 0; i < table().cases.size(); ++i) v.push_back(i);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";  // reported by the test below (no case runs)
  }
  return v;
}

TEST(ContractTable, Parses) {
  EXPECT_NO_THROW(table());
  EXPECT_GT(table().cases.size(), 100u);
}

INSTANTIATE_TEST_SUITE_P(Cases, Table_, ::testing::ValuesIn(table_indices()),
                         [](const ::testing::TestParamInfo<size_t>& i) { return Table_::name_of(table().cases, i.param); });

// ---- the --set sweep: every system key x hostile values ----
// With --out r.csv: the record's writer sees every signal, so a NaN hidden from the summary shows too; a run
// that crashes or fails must leave no file.
struct SweepValue {
  const char* text;
  const char* name;
};
constexpr SweepValue kValues[] = {{"0", "zero"},     {"-1", "minus1"},       {"nan", "nan"},      {"inf", "inf"},
                                  {"-inf", "minus_inf"}, {"1e308", "1e308"}, {"1e-300", "1e_minus300"}};

const std::vector<Case>& sweep_cases() {
  static const std::vector<Case> v = [] {
    std::vector<Case> cases;
    int n = 0;
    for (const auto& info : ambstudio::amb::parameter_catalogue())
      for (const auto& value : kValues) {
        Case c;
        c.line = ++n;
        c.name = info.key + "_" + value.name;
        c.exits = {0, 3, 4};
        c.args = {"--json", "simulate", "--duration", "0.002", "--set", info.key + "=" + value.text, "--out", "r.csv"};
        c.expect = {"r.csv"};
        c.timeout_s = 30;
        cases.push_back(c);
      }
    return cases;
  }();
  return v;
}

// 0: a finite summary of the whole run (20 samples at the default 10 kHz) or a delevitation inside it, and with
// --out a record of as many rows; 3: the message names the key; 4: the message names the time.
std::vector<std::string> sweep_check(const Case& c, const RunResult& r, const nlohmann::json& j) {
  std::vector<std::string> p;
  const std::string key = c.args[5].substr(0, c.args[5].find('='));
  if (r.exit_code == 0 && j.is_object()) {
    for (auto& q : finite_summary_problems(j, {"max_radial_m", "samples", "simulated_time", "levitated"}))
      p.push_back("numbers: " + q);
    if (!p.empty()) return p;
    const bool levitated = j["levitated"].get<bool>();
    const double t = j["simulated_time"].get<double>();
    const long samples = j["samples"].get<long>();
    if (levitated && (std::abs(t - 0.002) > 1e-9 || samples != 20))
      p.push_back("numbers: levitated, but simulated_time " + std::to_string(t) + " s and " + std::to_string(samples) +
                  " samples (expected 0.002 s, 20)");
    if (!levitated && (!j["delevitation_time"].is_number() || j["delevitation_time"].get<double>() > 0.002 + 1e-9))
      p.push_back("numbers: delevitated without a delevitation_time inside the run: " + j["delevitation_time"].dump());
    if (!(j["max_radial_m"].get<double>() >= 0)) p.push_back("numbers: max_radial_m < 0");
    {
      const std::string rec = read_file(config().work_dir + "/sweep/" + c.name + "/r.csv");
      long rows = 0;
      for (size_t k = 0; k < rec.size(); ++k) rows += rec[k] == '\n' && k + 1 < rec.size() && rec[k + 1] != '#' && rec[k + 1] != 't';
      if (rows != samples) p.push_back("output: r.csv has " + std::to_string(rows) + " rows, the summary says " + std::to_string(samples));
    }
  } else if (r.exit_code == 3 && j.is_object()) {
    // The key, as written or in words ("switching frequency"), or a radius by its stem ("journal_inner < ...").
    const std::string m = j.value("message", "");
    std::string words = key, stem = key;
    std::replace(words.begin(), words.end(), '_', ' ');
    if (stem.size() > 7 && stem.compare(stem.size() - 7, 7, "_radius") == 0) stem.resize(stem.size() - 7);
    if (m.find(key) == std::string::npos && m.find(words) == std::string::npos && m.find(stem) == std::string::npos)
      p.push_back("message: exit 3 without naming the key '" + key + "': " + printable(m.substr(0, 200)));
  } else if (r.exit_code == 4 && j.is_object()) {
    const std::string m = j.value("message", "");
    if (!std::regex_search(m, std::regex(R"((\bt\s*=\s*[-+0-9.eE]+)|\btime\b)")))
      p.push_back("message: exit 4 without the time of the failure: " + printable(m.substr(0, 200)));
  }
  return p;
}

class Sweep_ : public ::testing::TestWithParam<size_t> {
 public:
  static std::string name_of(const std::vector<Case>& cases, size_t i) { return cases[i].name; }
  static void SetUpTestSuite() { run_selected<Sweep_>(sweep_cases(), {}, "sweep", outcomes(), sweep_check); }
  static std::map<int, Outcome>& outcomes() {
    static std::map<int, Outcome> o;
    return o;
  }
};

TEST_P(Sweep_, Key) {
  const Case& c = sweep_cases().at(GetParam());
  ASSERT_TRUE(Sweep_::outcomes().count(int(GetParam())));
  report(c, Sweep_::outcomes().at(int(GetParam())), "--set sweep");
}

std::vector<size_t> sweep_indices() {
  std::vector<size_t> v(sweep_cases().size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

TEST(SetSweep, CoversEverySystemKey) {
  EXPECT_GE(ambstudio::amb::parameter_catalogue().size(), 40u);
  EXPECT_EQ(sweep_cases().size(), ambstudio::amb::parameter_catalogue().size() * std::size(kValues));
}

INSTANTIATE_TEST_SUITE_P(SetSweep, Sweep_, ::testing::ValuesIn(sweep_indices()),
                         [](const ::testing::TestParamInfo<size_t>& i) { return Sweep_::name_of(sweep_cases(), i.param); });

}  // namespace
}  // namespace contract
