// ambstudio-cli in-process: exit codes of the command-line contract, JSON on stdout, figure files.
#include <gtest/gtest.h>

#include <QImage>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/cli/cli_app.hpp"
#include "io/csv.hpp"
#include "io/mat_file.hpp"
#include "io/model_file.hpp"
#include "lti/transfer_function.hpp"

using namespace ambstudio;
namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run_cli_args(std::vector<std::string> args) {
  args.insert(args.begin(), "ambstudio-cli");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  const int code = cli::run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("ambstudio_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Cli, AppendixCBenchmarkJson) {
  const CliRun r = run_cli_args({"--json", "benchmark", "appendix-c"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object
  EXPECT_NEAR(j["stable_gain_range"][1].get<double>(), 2.39, 0.005);
  EXPECT_NEAR(j["limit_oscillation_rad_s"].get<double>(), 1.32, 0.01);
  EXPECT_NEAR(j["tustin_numerator"][0].get<double>(), -6.5, 1e-9);  // −½·13, (C.2)
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run_cli_args({}).code, 2);
  EXPECT_EQ(run_cli_args({"nonsense"}).code, 2);
  EXPECT_EQ(run_cli_args({"figure", "bode"}).code, 2);  // --from and --out missing
  EXPECT_EQ(run_cli_args({"figure", "pie", "--from", "a", "--out", "b.png"}).code, 2);
  const CliRun r = run_cli_args({"--json", "benchmark", "appendix-z"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(nlohmann::json::parse(r.out)["error"], "usage");
}

TEST(Cli, FigureBodeWritesFilesAndBadInputExitsWithThree) {
  const fs::path d = temp_dir();
  const std::string model = (d / "g.json").string();
  io::write_model(model, lti::to_state_space(lti::TransferFunction{{1.0}, {1.0, 0.4, 4.0}, 0.0}));
  for (const char* ext : {"png", "svg", "pdf"}) {
    const std::string out = (d / (std::string("bode.") + ext)).string();
    const CliRun r = run_cli_args({"figure", "bode", "--from", model, "--out", out, "--width", "640", "--height", "480", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["out"], out);
    EXPECT_EQ(j["width"], 640);
    EXPECT_TRUE(fs::file_size(out) > 1000) << out;
  }
  EXPECT_EQ(QImage(QString::fromStdString((d / "bode.png").string())).size(), QSize(640, 480));

  std::ofstream(d / "bad.json") << R"({"kind":"state_space","A":[[1,2]],"B":[[1]],"C":[[1]],"D":[[0]]})";
  const CliRun bad = run_cli_args({"figure", "bode", "--from", (d / "bad.json").string(), "--out", (d / "x.png").string(), "--json"});
  EXPECT_EQ(bad.code, 3);
  const auto j = nlohmann::json::parse(bad.out);
  EXPECT_EQ(j["error"], "invalid_input");
  EXPECT_NE(j["message"].get<std::string>().find("bad.json"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "x.png"));
  EXPECT_EQ(run_cli_args({"figure", "bode", "--from", (d / "missing.json").string(), "--out", (d / "y.png").string()}).code, 3);
  EXPECT_EQ(run_cli_args({"figure", "bode", "--from", model, "--out", (d / "y.gif").string()}).code, 3);
  fs::remove_all(d);
}

TEST(Cli, SimulateWritesCsvAndMatAndReportsTheContractFields) {
  const fs::path d = temp_dir();
  const std::string csv = (d / "run.csv").string(), mat = (d / "run.mat").string();
  const CliRun r = run_cli_args({"--json", "simulate", "--system", "sensed", "--duration", "0.01", "--rate", "10000",
                                 "--excitation", "multisine:amplitude=5e-6,f0=5,f1=200", "--seed", "4", "--out", csv});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"levitated", "delevitation_time", "max_radial_m", "realtime_factor", "samples"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["levitated"].get<bool>());
  EXPECT_TRUE(j["delevitation_time"].is_null());
  EXPECT_EQ(j["samples"], 100);
  const auto ts = io::read_csv(csv);
  EXPECT_EQ(ts.samples(), 100);
  EXPECT_NEAR(ts.sample_rate_hz, 10000, 1e-6);
  ASSERT_EQ(run_cli_args({"simulate", "--duration", "0.005", "--out", mat}).code, 0);
  // The network solved exactly instead of expanded (saturating iron: iterated at every evaluation).
  const CliRun exact = run_cli_args({"--json", "simulate", "--duration", "0.005", "--set", "saturation=true", "--iterate-network"});
  ASSERT_EQ(exact.code, 0) << exact.err;
  const auto je = nlohmann::json::parse(exact.out);
  EXPECT_EQ(je["network"]["expansions"], 0);
  EXPECT_GT(je["network"]["iterated"].get<long>(), 1000);
  EXPECT_TRUE(je["levitated"].get<bool>());
  EXPECT_EQ(io::read_mat(mat).samples(), 50);
  // Headless figures of the record.
  const std::string ts_png = (d / "ts.png").string(), orbit_svg = (d / "orbit.svg").string();
  ASSERT_EQ(run_cli_args({"figure", "timeseries", "--from", csv, "--signals", "y,ref_y", "--out", ts_png}).code, 0);
  ASSERT_EQ(run_cli_args({"figure", "orbit", "--from", mat, "--out", orbit_svg}).code, 0);
  EXPECT_EQ(QImage(QString::fromStdString(ts_png)).size(), QSize(1000, 700));
  EXPECT_GT(fs::file_size(orbit_svg), 1000u);
  EXPECT_EQ(run_cli_args({"figure", "timeseries", "--from", csv, "--signals", "nope", "--out", ts_png}).code, 3);
  // Axis labels and scales come from the record's units (the CSV's units line): SVG keeps the label as text.
  const std::string pos_svg = (d / "pos.svg").string(), cur_svg = (d / "cur.svg").string();
  ASSERT_EQ(run_cli_args({"figure", "timeseries", "--from", csv, "--signals", "y,ref_y", "--out", pos_svg}).code, 0);
  ASSERT_EQ(run_cli_args({"figure", "timeseries", "--from", csv, "--signals", "i1,i3", "--out", cur_svg}).code, 0);
  const auto text_of = [](const std::string& f) { return (std::stringstream() << std::ifstream(f).rdbuf()).str(); };
  EXPECT_NE(text_of(pos_svg).find("Position [\u00b5m]"), std::string::npos);
  EXPECT_NE(text_of(cur_svg).find("Current [A]"), std::string::npos);
  EXPECT_EQ(run_cli_args({"figure", "timeseries", "--from", csv, "--signals", "y,i1", "--out", ts_png}).code, 3);  // m and A
  EXPECT_EQ(run_cli_args({"figure", "timeseries", "--from", csv, "--signals", "y,i1", "--scale", "1", "--ylabel", "raw",
                          "--out", ts_png}).code, 0);
  // A request file, with an option on the command line over it.
  const std::string request = (d / "request.json").string();
  std::ofstream(request) << R"({"system": "sensed", "duration_s": 1.0, "rate_hz": 20000, "signals": ["y"]})";
  const CliRun from_file = run_cli_args({"--json", "simulate", "--request", request, "--duration", "0.005"});
  ASSERT_EQ(from_file.code, 0) << from_file.err;
  EXPECT_EQ(nlohmann::json::parse(from_file.out)["samples"], 100);  // 0.005 s at 20 kHz
  std::ofstream(request) << R"({"duration": 1.0})";
  EXPECT_EQ(run_cli_args({"simulate", "--request", request}).code, 3);  // unknown field
  // Bad input: unknown key, impossible value, bad excitation, bad output type → exit 3, nothing written.
  EXPECT_EQ(run_cli_args({"simulate", "--set", "masss=3", "--out", (d / "a.csv").string()}).code, 3);
  EXPECT_EQ(run_cli_args({"simulate", "--set", "mass=-1"}).code, 3);
  EXPECT_EQ(run_cli_args({"simulate", "--excitation", "wobble:amplitude=1"}).code, 3);
  EXPECT_EQ(run_cli_args({"simulate", "--out", (d / "a.txt").string()}).code, 3);
  EXPECT_EQ(run_cli_args({"simulate", "--point", "4"}).code, 2);
  EXPECT_FALSE(fs::exists(d / "a.csv"));
  fs::remove_all(d);
}
