// ambstudio-cli in-process: exit codes of the command-line contract, JSON on stdout, figure files.
#include <gtest/gtest.h>

#include <QImage>
#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "app/cli/cli_app.hpp"
#include "qt/qt_test_support.hpp"
#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/mat_file.hpp"
#include "io/model_file.hpp"
#include "lti/state_space.hpp"
#include "lti/transfer_function.hpp"
#include "spectral/decimate.hpp"

using namespace ambstudio;
using qt_tests::CliRun;
using qt_tests::run_cli_args;
namespace fs = std::filesystem;

namespace {


fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("ambstudio_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Cli, AppendixCBenchmarkJson) {
  const CliRun r = run_cli_args({"--json", "mu", "--benchmark", "appendix-c"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object
  const auto& c = j["classical"];
  EXPECT_NEAR(c["stable_gain_range"][1].get<double>(), 2.39, 0.005);
  EXPECT_NEAR(c["limit_oscillation_rad_s"].get<double>(), 1.32, 0.01);
  EXPECT_NEAR(c["tustin_numerator"][0].get<double>(), -6.5, 1e-9);  // −½·13, (C.2)
  // μ of K ∈ (0, 2.39) about its midpoint (figure C.5: "quite close to one"), and the exact margin.
  EXPECT_NEAR(j["mu_upper_peak"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["mu_lower_peak"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["margin"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["exact_margin"].get<double>(), 1.0, 1e-6);
  EXPECT_TRUE(j["verification"]["verified"].get<bool>());
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run_cli_args({}).code, 2);
  EXPECT_EQ(run_cli_args({"nonsense"}).code, 2);
  EXPECT_EQ(run_cli_args({"figure", "bode"}).code, 2);  // --from and --out missing
  EXPECT_EQ(run_cli_args({"figure", "pie", "--from", "a", "--out", "b.png"}).code, 2);
  const CliRun r = run_cli_args({"--json", "mu", "--benchmark", "appendix-z"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(nlohmann::json::parse(r.out)["error"], "usage");
}

// The JSON contract for what the parser stops on, unknown commands and non-finite option values (CLI11's
// PositiveNumber lets NaN through): exit 2 and one JSON object naming the option.
TEST(Cli, UsageErrorsKeepTheJsonContractAndNameTheOption) {
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"--json", "frobnicate"}, "unknown command 'frobnicate' (expected one of figure, mu, simulate, lti, fagraph, identify, identify-amb, diagnose, discrepancy, weights, montecarlo)"},
      {{"simulate", "--duration", "nan", "--json"}, "--duration: 'nan' is not a finite number > 0"},
      {{"--json", "simulate", "--duration"}, "--duration"},
      {{"--json", "simulate", "--seed", "-1"}, "'-1' is not a whole number"},
      {{"--json", "simulate", "--seed", "18446744073709551616"}, "is not a whole number"},
      {{"--json", "simulate", "--excitation", ""}, "--excitation: must not be empty"},
      {{"--json", "figure", "bode", "--from", "m.json", "--out", "o.png", "--fmin", "-1"}, "--fmin"},
      {{"--json", "montecarlo", "--trials", "10"}, "--model (LTI form) or --system (nonlinear form) is required"},
      {{"--json", "montecarlo", "--model", "m.json", "--system", "sensed"}, "excludes"},
      {{"--json", "montecarlo", "--model", "m.json", "--vary", "kd=±5%", "--blocks", "r1"}, "--vary: only for the nonlinear form"},
      {{"--json", "montecarlo", "--system", "sensed"}, "--vary is required"},
      {{"--json", "montecarlo", "--model", "m.json", "--blocks", "r1", "--scale", "nan"}, "--scale"},
      {{"--json", "montecarlo", "merge"}, "files is required"},
  };
  for (const auto& c : cases) {
    const CliRun r = run_cli_args(c.args);
    EXPECT_EQ(r.code, 2) << c.message;
    const nlohmann::json j = nlohmann::json::parse(r.out);  // exactly one object: parse() refuses trailing text
    EXPECT_EQ(j["exit_code"], 2);
    EXPECT_NE(j["message"].get<std::string>().find(c.message), std::string::npos) << j["message"];
  }
}

// Bytes that are not UTF-8 (a file name, a --set key) cannot go into JSON as they are: nlohmann's dump
// throws, which used to abort the program. Error messages replace them by U+FFFD (core/message_text.hpp).
TEST(Cli, NonUtf8TextInMessagesStillGivesOneJsonObject) {
  const CliRun r = run_cli_args({"--json", "simulate", "--system", "\xff.json"});
  EXPECT_EQ(r.code, 3);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NE(j["message"].get<std::string>().find("\xEF\xBF\xBD.json"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("\xEF\xBF\xBD.json"), std::string::npos);
  const CliRun k = run_cli_args({"--json", "simulate", "--set", "kp\xff=1"});
  EXPECT_EQ(k.code, 3);
  EXPECT_NO_THROW(nlohmann::json::parse(k.out));
}

// The non-finite guard of every command's summary: nlohmann would print NaN as null, hiding it.
TEST(Cli, NonFiniteNumbersInASummaryAreANumericalFailureNamingTheKey) {
  EXPECT_NO_THROW(cli::require_finite_summary({{"a", 1.5}, {"b", nullptr}, {"c", {1, 2}}}));
  const nlohmann::json bad = {{"ok", true}, {"network", {{"poles", {{1.0, 0.0}, {std::nan(""), 2.0}}}}}};
  try {
    cli::require_finite_summary(bad);
    ADD_FAILURE() << "no NumericalFailure";
  } catch (const NumericalFailure& e) {
    EXPECT_STREQ(e.what(), "the result 'network.poles[1][0]' is nan, not a finite number");
  }
}

// `weights` and `figure weights` on the bundled synthetic ETFE (engine/uncertainty/README.md): the summary's
// contract keys, the model file `lti` reads back, and the figure at the asked size.
TEST(Cli, WeightsSummaryModelFileAndFigure) {
  const fs::path d = temp_dir();
  const std::string etfe = std::string(AMBSTUDIO_SOURCE_DIR) + "/resources/examples/additive_weight_etfe.csv";
  const std::string model = (d / "w.json").string(), png = (d / "w.png").string();
  const CliRun r = run_cli_args({"--json", "weights", "--etfe", etfe, "--out", model});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "lowest-order");
  EXPECT_LE(j["order_den"].get<int>(), 8);
  EXPECT_LE(j["max_over_db"].get<double>(), 3.0);
  EXPECT_LE(j["max_under_db"].get<double>(), 1e-9);
  EXPECT_EQ(io::read_model(model).num_states(), j["order_den"].get<int>());
  const CliRun f = run_cli_args({"--json", "figure", "weights", "--from", etfe, "--out", png, "--width", "800", "--height", "500"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_GT(nlohmann::json::parse(f.out)["thesis"]["order_den"].get<int>(), 10);
  EXPECT_EQ(QImage(QString::fromStdString(png)).size(), QSize(800, 500));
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
  std::ofstream(request) << R"({"duration_s": 1e999})";                // beyond double's range
  const CliRun overflow = run_cli_args({"--json", "simulate", "--request", request});
  EXPECT_EQ(overflow.code, 3);
  EXPECT_NE(nlohmann::json::parse(overflow.out)["message"].get<std::string>().find("request.json"), std::string::npos);
  // A usage error that stops the parser early still answers --json with one JSON object.
  const CliRun missing_value = run_cli_args({"--json", "simulate", "--request"});
  EXPECT_EQ(missing_value.code, 2);
  EXPECT_EQ(nlohmann::json::parse(missing_value.out)["error"], "usage");
  EXPECT_EQ(run_cli_args({"simulate", "--seed", "-1"}).code, 2);
  EXPECT_EQ(run_cli_args({"simulate", "--duration", "1e308"}).code, 3);
  // Bad input: unknown key, impossible value, bad excitation, bad output type → exit 3, nothing written.
  EXPECT_EQ(run_cli_args({"simulate", "--set", "masss=3", "--out", (d / "a.csv").string()}).code, 3);
  EXPECT_EQ(run_cli_args({"simulate", "--set", "mass=-1"}).code, 3);
  EXPECT_EQ(run_cli_args({"simulate", "--excitation", "wobble:amplitude=1"}).code, 3);
  EXPECT_EQ(run_cli_args({"simulate", "--out", (d / "a.txt").string()}).code, 3);
  EXPECT_EQ(run_cli_args({"simulate", "--point", "4"}).code, 2);
  EXPECT_FALSE(fs::exists(d / "a.csv"));
  fs::remove_all(d);
}

// --- lti ---------------------------------------------------------------------------------------------------

namespace {

// `lti --json --model FILE` on a model written to the temp folder; one JSON object on stdout.
nlohmann::json lti_json(const lti::StateSpace& model, const std::string& file_name) {
  const fs::path path = temp_dir() / file_name;
  io::write_model(path.string(), model);
  const CliRun r = run_cli_args({"--json", "lti", "--model", path.string()});
  fs::remove_all(path.parent_path());
  EXPECT_EQ(r.code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

double hz(double rad_s) { return rad_s / (2 * M_PI); }

}  // namespace

// Reference: the textbook second-order lowpass ω²/(s² + 2ζωs + ω²): poles −ζω ± jω√(1−ζ²), DC gain 1,
// resonance peak 1/(2ζ√(1−ζ²)) at ω√(1−2ζ²) (ζ < 1/√2), H2² = ω/(4ζ) (e.g. Åström & Murray, table of
// second-order systems; H2 from the Lyapunov equation in closed form).
TEST(CliLti, SecondOrderLowpassHasTheClosedFormPolesPeakAndNorms) {
  const double w = 10, z = 0.2;
  const auto j = lti_json(lti::to_state_space(lti::TransferFunction{{w * w}, {1.0, 2 * z * w, w * w}, 0.0}), "lp2.json");
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["stable"].get<bool>());
  EXPECT_FALSE(j["discrete"].get<bool>());
  EXPECT_EQ(j["states"].size(), 2u);
  ASSERT_EQ(j["poles"].size(), 2u);
  for (const auto& p : j["poles"]) {
    EXPECT_NEAR(p[0].get<double>(), -z * w, 1e-10);
    EXPECT_NEAR(std::abs(p[1].get<double>()), w * std::sqrt(1 - z * z), 1e-10);
  }
  EXPECT_TRUE(j["zeros"].empty());
  EXPECT_NEAR(j["dc_gain"][0][0].get<double>(), 1.0, 1e-12);
  const double peak = 1 / (2 * z * std::sqrt(1 - z * z));
  EXPECT_NEAR(j["hinf"]["value"].get<double>(), peak, 1e-8 * peak);
  EXPECT_NEAR(j["hinf"]["frequency_hz"].get<double>(), hz(w * std::sqrt(1 - 2 * z * z)), 1e-4);
  EXPECT_FALSE(j["hinf"].contains("reason"));
  EXPECT_EQ(j["linf"], j["hinf"]);  // stable: the L∞ norm is the H∞ norm
  EXPECT_NEAR(j["h2"].get<double>(), std::sqrt(w / (4 * z)), 1e-10);
  EXPECT_TRUE(j["margins"].is_object());  // SISO
  EXPECT_FALSE(j.contains("margins_error"));
}

// Reference: G = c·b/(s + a) (x' = −a x + b u, y = c x): the impulse response c·b·e^{−at} has
// H2² = ∫ (c b e^{−at})² dt = (b²/(2a))·c², so H2 = √(b²/(2a))·|c|; DC gain c·b/a.
TEST(CliLti, FirstOrderH2AndDcGainAreClosedForm) {
  const double a = 3, b = 2, c = 0.5;
  const auto j = lti_json(lti::StateSpace(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, b),
                                          Eigen::MatrixXd::Constant(1, 1, c), Eigen::MatrixXd::Zero(1, 1)),
                          "lp1.json");
  EXPECT_NEAR(j["h2"].get<double>(), std::sqrt(b * b / (2 * a)) * c, 1e-12);
  EXPECT_NEAR(j["dc_gain"][0][0].get<double>(), c * b / a, 1e-12);
  EXPECT_NEAR(j["hinf"]["value"].get<double>(), c * b / a, 1e-9);  // a first-order lowpass peaks at f = 0
}

// Reference: L = k/(s(s+1)(s+2)). ∠L = −90° − atan ω − atan(ω/2) = −180° where ω·ω/2 = 1, i.e. ω = √2, and
// |L(j√2)| = k/(√2·√3·√6) = k/6, so the gain margin is 6/k (Ogata, Modern Control Engineering, the classic
// Routh/Bode example: stable for 0 < k < 6). The phase margin is 90° − atan ωc − atan(ωc/2) at the ωc with
// |L(jωc)| = 1. The pole at s = 0 makes the DC gain, H∞, L∞ and H2 infinite.
TEST(CliLti, MarginsOfAThirdOrderLoopWithIntegratorAreClosedForm) {
  const double k = 2;
  const auto j = lti_json(lti::to_state_space(lti::TransferFunction{{k}, {1.0, 3.0, 2.0, 0.0}, 0.0}), "loop.json");
  const auto& m = j["margins"];
  ASSERT_TRUE(m.is_object()) << j.dump();
  EXPECT_NEAR(m["gain_margin"].get<double>(), 6 / k, 1e-9);
  EXPECT_NEAR(m["phase_crossover_hz"].get<double>(), hz(std::sqrt(2.0)), 1e-9);
  const double wc = 2 * M_PI * m["gain_crossover_hz"].get<double>();
  EXPECT_NEAR(k / (wc * std::sqrt(wc * wc + 1) * std::sqrt(wc * wc + 4)), 1.0, 1e-9);  // |L(jωc)| = 1
  EXPECT_NEAR(m["phase_margin_deg"].get<double>(), 90 - (std::atan(wc) + std::atan(wc / 2)) * 180 / M_PI, 1e-7);
  EXPECT_TRUE(m["closed_loop_stable"].get<bool>());  // k < 6
  ASSERT_EQ(m["all_gain_margins"].size(), 1u);
  EXPECT_NEAR(m["all_gain_margins"][0]["value"].get<double>(), 6 / k, 1e-9);
  ASSERT_EQ(m["all_phase_margins"].size(), 1u);
  EXPECT_EQ(m["all_phase_margins"][0]["value_deg"], m["phase_margin_deg"]);
  EXPECT_FALSE(j["stable"].get<bool>());  // the integrator is on the stability boundary
  EXPECT_TRUE(j["dc_gain"][0][0].is_null());
  EXPECT_TRUE(j["hinf"]["value"].is_null());
  EXPECT_EQ(j["hinf"]["reason"], "unstable");
  EXPECT_TRUE(j["linf"]["value"].is_null());
  EXPECT_TRUE(j["linf"]["reason"].is_string());
  EXPECT_TRUE(j["h2"].is_null());
}

// Reference: G = 2/(s − 1), a pole at s = +1. |G(jω)| = 2/√(ω² + 1) peaks at ω = 0 with 2 (L∞), H∞ and H2 are
// infinite; DC gain −2. As a loop: L(0) = −2 is a phase crossover at ω = 0 with gain margin −1/L(0) = 0.5,
// |L| = 1 at ω = √3 where ∠L = −120°, phase margin 60°; 1 + L = (s + 1)/(s − 1): closed loop stable.
TEST(CliLti, UnstableModelHasNoHinfButAFiniteLinf) {
  const auto j = lti_json(lti::to_state_space(lti::TransferFunction{{2.0}, {1.0, -1.0}, 0.0}), "unstable.json");
  EXPECT_FALSE(j["stable"].get<bool>());
  EXPECT_TRUE(j["hinf"]["value"].is_null());
  EXPECT_TRUE(j["hinf"]["frequency_hz"].is_null());
  EXPECT_EQ(j["hinf"]["reason"], "unstable");
  EXPECT_NEAR(j["linf"]["value"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["linf"]["frequency_hz"].get<double>(), 0.0, 1e-9);
  EXPECT_TRUE(j["h2"].is_null());
  EXPECT_NEAR(j["dc_gain"][0][0].get<double>(), -2.0, 1e-12);
  EXPECT_NEAR(j["poles"][0][0].get<double>(), 1.0, 1e-12);
  const auto& m = j["margins"];
  EXPECT_NEAR(m["gain_margin"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(m["phase_crossover_hz"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(m["phase_margin_deg"].get<double>(), 60.0, 1e-7);
  EXPECT_NEAR(m["gain_crossover_hz"].get<double>(), hz(std::sqrt(3.0)), 1e-9);
  EXPECT_TRUE(m["closed_loop_stable"].get<bool>());
}

// Reference: G(z) = 1/(z² − 2r cos θ z + r²), Ts = 0.01 s: poles r·e^{±jθ} in the z-plane (not mapped to
// s), DC gain G(1) = 1/(1 − 2r cos θ + r²).
TEST(CliLti, DiscreteModelReportsZPlanePoles) {
  const double r = 0.9, theta = 0.3;
  const auto j = lti_json(
      lti::to_state_space(lti::TransferFunction{{1.0}, {1.0, -2 * r * std::cos(theta), r * r}, 0.01}), "disc.json");
  EXPECT_TRUE(j["discrete"].get<bool>());
  EXPECT_DOUBLE_EQ(j["Ts"].get<double>(), 0.01);
  EXPECT_TRUE(j["stable"].get<bool>());
  ASSERT_EQ(j["poles"].size(), 2u);
  for (const auto& p : j["poles"]) {
    const std::complex<double> z(p[0].get<double>(), p[1].get<double>());
    EXPECT_NEAR(std::abs(z), r, 1e-12);
    EXPECT_NEAR(std::abs(std::arg(z)), theta, 1e-12);
  }
  EXPECT_NEAR(j["dc_gain"][0][0].get<double>(), 1 / (1 - 2 * r * std::cos(theta) + r * r), 1e-10);
  EXPECT_TRUE(j["hinf"]["value"].is_number());
}

// Reference: G = diag(1/s, 1/(s + 1)): only the first channel sees the integrator, so the DC gain is
// [[inf, 0], [0, 1]] (inf as null); a MIMO model has no classical margins.
TEST(CliLti, MimoModelHasPerChannelDcGainAndNoMargins) {
  Eigen::MatrixXd A(2, 2);
  A << 0, 0, 0, -1;
  const auto I = Eigen::MatrixXd::Identity(2, 2);
  const auto j = lti_json(lti::StateSpace(A, I, I, Eigen::MatrixXd::Zero(2, 2)), "mimo.json");
  EXPECT_EQ(j["dc_gain"], nlohmann::json::parse("[[null, 0.0], [0.0, 1.0]]"));
  EXPECT_TRUE(j["margins"].is_null());
  EXPECT_FALSE(j.contains("margins_error"));
  EXPECT_EQ(j["inputs"], nlohmann::json::parse(R"(["u1", "u2"])"));
}

// Reference: L = (s + 2)/(s + 1) has |L(∞)| = 1, where lti::margins throws NumericalFailure (|L| = 1 not at
// isolated frequencies); the command still reports everything else (app/README.md, margins_error).
TEST(CliLti, MarginFailureIsReportedNotFatal) {
  const auto j = lti_json(lti::to_state_space(lti::TransferFunction{{1.0, 2.0}, {1.0, 1.0}, 0.0}), "unit_dc.json");
  EXPECT_TRUE(j["margins"].is_null());
  EXPECT_TRUE(j["margins_error"].is_string());
  EXPECT_NEAR(j["dc_gain"][0][0].get<double>(), 2.0, 1e-12);
}

TEST(CliLti, TextReportWithoutJson) {
  const fs::path path = temp_dir() / "text.json";
  io::write_model(path.string(), lti::to_state_space(lti::TransferFunction{{1.0}, {1.0, 1.0}, 0.0}));
  const CliRun r = run_cli_args({"lti", "--model", path.string()});
  fs::remove_all(path.parent_path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("stable: yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("H-infinity norm: 1 at 0 Hz"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

// Reference: DESIGN.md command-line contract — invalid input exits 3 with one JSON object on stdout naming
// the file (and the field where there is one).
TEST(CliLti, BadModelFilesExitWithThree) {
  const fs::path d = temp_dir();
  const auto expect_invalid = [](const std::string& path, const std::string& mentions) {
    const CliRun r = run_cli_args({"--json", "lti", "--model", path});
    EXPECT_EQ(r.code, 3) << path;
    const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object
    EXPECT_EQ(j["error"], "invalid_input");
    EXPECT_EQ(j["exit_code"], 3);
    const std::string message = j["message"].get<std::string>();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(mentions), std::string::npos) << message;
  };
  expect_invalid((d / "missing.json").string(), "cannot open");
  std::ofstream(d / "empty.json").close();
  expect_invalid((d / "empty.json").string(), "not valid JSON");
  std::ofstream(d / "malformed.json") << R"({"kind": "state_space", "A": [[1, 2]],)";
  expect_invalid((d / "malformed.json").string(), "not valid JSON");
  std::ofstream(d / "sizes.json") << R"({"kind":"state_space","Ts":0,"A":[[-1]],"B":[[1]],"C":[[1, 2]],"D":[[0]]})";
  expect_invalid((d / "sizes.json").string(), "'C'");
  EXPECT_EQ(run_cli_args({"lti"}).code, 2);  // --model is required
  fs::remove_all(d);
}

// A first-order loop with one uncertain feedback gain: M = (A, B, C, D) = (−1, 1, 2, 0) closed by δ gives
// ẋ = (−1 + 2δ) x, unstable for δ ≥ 1/2: for δ ~ U[−1, 1] the exact unstable fraction is 1/4. Written to d/m.json.
namespace {
std::string first_order_loop(const fs::path& d) {
  const std::string model = (d / "m.json").string();
  io::write_model(model, lti::StateSpace(Eigen::MatrixXd::Constant(1, 1, -1), Eigen::MatrixXd::Ones(1, 1),
                                         Eigen::MatrixXd::Constant(1, 1, 2), Eigen::MatrixXd::Zero(1, 1)));
  return model;
}
}  // namespace

TEST(MonteCarloCli, LtiShardsMergeIntoTheWholeStudyByteForByteAndDrawAFigure) {
  const fs::path d = temp_dir();
  const std::string model = first_order_loop(d);
  const auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"--json", "montecarlo", "--model", model, "--blocks", "r1", "--trials", "400", "--seed", "5"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = run_cli_args(args);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    return nlohmann::json::parse(r.out);
  };
  const nlohmann::json whole = run({"--out", (d / "whole.json").string()});
  EXPECT_EQ(whole["trials"], 400);
  EXPECT_EQ(whole["shard"], nullptr);
  EXPECT_LE(whole["ci95"][0].get<double>(), 0.25);
  EXPECT_GE(whole["ci95"][1].get<double>(), 0.25);
  EXPECT_EQ(whole["outcomes"]["stable"].get<int>() + whole["outcomes"]["unstable"].get<int>(), 400);
  std::vector<std::string> merge = {"--json", "montecarlo", "merge"};
  for (const char* k : {"2", "1", "3"}) {
    const std::string shard = (d / (std::string("shard") + k + ".json")).string();
    const nlohmann::json part = run({"--shard", std::string(k) + "/3", "--out", shard});
    EXPECT_EQ(part["shard"]["count"], 3);
    merge.push_back(shard);
  }
  merge.insert(merge.end(), {"--out", (d / "merged.json").string()});
  const CliRun merged = run_cli_args(merge);
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_EQ(nlohmann::json::parse(merged.out)["p_unstable"], whole["p_unstable"]);
  const auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(d / "merged.json"), bytes(d / "whole.json"));

  const std::string png = (d / "mc.png").string();
  const CliRun figure = run_cli_args({"--json", "figure", "montecarlo", "--from", (d / "merged.json").string(), "--out", png,
                                      "--width", "640", "--height", "480"});
  ASSERT_EQ(figure.code, 0) << figure.out;
  EXPECT_EQ(nlohmann::json::parse(figure.out)["p_unstable"], whole["p_unstable"]);
  EXPECT_EQ(QImage(QString::fromStdString(png)).size(), QSize(640, 480));
  fs::remove_all(d);
}

TEST(MonteCarloCli, BadInputExitsWithThreeNamingWhatIsWrong) {
  const fs::path d = temp_dir();
  const std::string model = first_order_loop(d);
  const std::string a = (d / "a.json").string(), b = (d / "b.json").string();
  ASSERT_EQ(run_cli_args({"montecarlo", "--model", model, "--blocks", "r1", "--trials", "10", "--shard", "1/2", "--out", a}).code, 0);
  ASSERT_EQ(run_cli_args({"montecarlo", "--model", model, "--blocks", "r1", "--trials", "10", "--seed", "2", "--shard", "2/2",
                          "--out", b}).code, 0);
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"montecarlo", "--system", "sensed", "--vary", "kx=±5%"}, "--vary item 1 'kx=±5%': unknown parameter 'kx'"},
      {{"montecarlo", "--system", "sensed", "--vary", "kd=±0%"}, "strictly between 0 and 100 %"},
      {{"montecarlo", "--system", "sensed", "--vary", "kd=±100%"}, "strictly between 0 and 100 %"},
      {{"montecarlo", "--system", "sensed", "--vary", "kd=5%"}, "expected ±P% or +-P%"},
      {{"montecarlo", "--model", model, "--blocks", "r1", "--trials", "0"}, "--trials: must lie in 1"},
      {{"montecarlo", "--model", model, "--blocks", "r1", "--trials", "-3"}, "--trials: must lie in 1"},
      {{"montecarlo", "--model", model, "--blocks", "r1", "--shard", "0/2"}, "--shard '0/2'"},
      {{"montecarlo", "--model", model, "--blocks", "r1", "--shard", "two/3"}, "expected K/N"},
      {{"montecarlo", "--model", model, "--blocks", "r2"}, model + ": the blocks r2 close the first 2 inputs"},
      {{"montecarlo", "--model", model, "--blocks", "c1"}, "--blocks item 1 'c1'"},
      {{"montecarlo", "merge", a, b}, b + ": not a shard of the study in " + a + " ('seed' is 2 here and 1 there)"},
      {{"montecarlo", "merge", a}, "shards missing: 2/2"},
      {{"figure", "montecarlo", "--from", model, "--out", (d / "x.png").string()}, model + ": format"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.begin(), "--json");
    const CliRun r = run_cli_args(args);
    EXPECT_EQ(r.code, 3) << c.message << ": " << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_NE(j["message"].get<std::string>().find(c.message), std::string::npos) << j["message"] << " vs " << c.message;
  }
  EXPECT_FALSE(fs::exists(d / "x.png"));
  fs::remove_all(d);
}

// identify --diagnostics, and the figures drawn from the file. References: the identify summary's numbers
// (the figure must show the file's fit and order), the record's unit (m, shown in µm), and the requested size.
TEST(CliIdentify, DiagnosticsFileDrawsSingularValuesCompareAndResiduals) {
  const fs::path d = temp_dir() / "ident_figures";
  fs::create_directories(d);
  const std::string data = std::string(AMBSTUDIO_SOURCE_DIR) + "/tests/contract/fixtures/ident_record.csv";
  const std::string diag = (d / "d.json").string();
  const CliRun r = run_cli_args({"--json", "identify", "--data", data, "--inputs", "u1,u2", "--outputs", "y", "--order", "2",
                                 "--diagnostics", diag});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["diagnostics"]["file"], diag);
  EXPECT_EQ(s["diagnostics"]["proposed_order"], 2);
  const auto file = nlohmann::json::parse(std::ifstream(diag));
  EXPECT_EQ(file["format"], "ambstudio.ident/1");
  EXPECT_EQ(file["validation"]["fit_percent"], s["fit_percent"]);
  EXPECT_EQ(file["order_selection"]["singular_values"], s["singular_values"]);
  EXPECT_EQ(file["output_units"], nlohmann::json::array({"m"}));

  const auto text_of = [](const std::string& f) { return (std::stringstream() << std::ifstream(f).rdbuf()).str(); };
  char fit[32];
  std::snprintf(fit, sizeof fit, "fit %.2f %%", s["fit_percent"][0].get<double>());
  const std::vector<std::pair<std::string, std::vector<std::string>>> kinds = {
      {"singular-values", {"Singular value", "Index n", "order 2", "retained (order 2)"}},
      {"compare", {"Time [s]", "y [\u00b5m]", fit, "model (simulation)", "measured"}},
      {"residuals", {"Residual autocorrelation", "Lag", "99 % band", "y \u2190 u2", "Correlation"}}};
  for (const auto& [kind, texts] : kinds) {
    const std::string svg = (d / (kind + ".svg")).string(), png = (d / (kind + ".png")).string();
    const CliRun f = run_cli_args({"--json", "figure", kind, "--from", diag, "--out", svg});
    ASSERT_EQ(f.code, 0) << kind << ": " << f.err;
    EXPECT_EQ(nlohmann::json::parse(f.out)["order"], 2);
    const std::string text = text_of(svg);
    for (const auto& t : texts) EXPECT_NE(text.find(t), std::string::npos) << kind << " lacks \"" << t << "\"";
    ASSERT_EQ(run_cli_args({"figure", kind, "--from", diag, "--out", png, "--width", "700", "--height", "450"}).code, 0);
    const QImage image(QString::fromStdString(png));
    ASSERT_EQ(image.size(), QSize(700, 450)) << kind;
    std::set<QRgb> colours;
    for (int y = 0; y < image.height(); y += 3)
      for (int x = 0; x < image.width(); x += 3) colours.insert(image.pixel(x, y));
    EXPECT_GT(colours.size(), 20u) << kind << ": a blank image";
  }
  // Decimated validation: its time axis starts where the decimator's first kept sample is in the record.
  // Reference: spectral::decimate's first_sample for the same 200-sample part, and the doubled period.
  const std::string decimated = (d / "dec.json").string();
  ASSERT_EQ(run_cli_args({"identify", "--data", data, "--inputs", "u1,u2", "--outputs", "y", "--order", "2", "--decimate", "2",
                          "--estimate", "0:400", "--validate", "400:600", "--diagnostics", decimated}).code, 0);
  const auto dec = nlohmann::json::parse(std::ifstream(decimated))["validation"]["time"];
  const Eigen::Index first = spectral::decimate(Eigen::MatrixXd::Zero(200, 3), 1000.0, 2).first_sample;
  EXPECT_GT(first, 0);
  EXPECT_NEAR(dec[0].get<double>(), 0.4 + 0.001 * double(first), 1e-12);
  EXPECT_NEAR(dec[1].get<double>() - dec[0].get<double>(), 0.002, 1e-12);

  const std::string pdf = (d / "compare.pdf").string();
  ASSERT_EQ(run_cli_args({"figure", "compare", "--from", diag, "--out", pdf}).code, 0);
  EXPECT_GT(fs::file_size(pdf), 1000u);
  fs::remove_all(d);
}

TEST(CliIdentify, BadDiagnosticsInputsExitWithThreeAndLeaveNoFile) {
  const fs::path d = temp_dir() / "ident_bad";
  fs::create_directories(d);
  const std::string data = std::string(AMBSTUDIO_SOURCE_DIR) + "/tests/contract/fixtures/ident_record.csv";
  const auto message_of = [](const CliRun& r) { return nlohmann::json::parse(r.out)["message"].get<std::string>(); };
  // An unwritable destination: neither the diagnostics nor the model is written.
  const CliRun w = run_cli_args({"--json", "identify", "--data", data, "--inputs", "u1,u2", "--outputs", "y", "--order", "2",
                                 "--out", (d / "m.json").string(), "--diagnostics", (d / "missing" / "d.json").string()});
  EXPECT_EQ(w.code, 3);
  EXPECT_NE(message_of(w).find("missing"), std::string::npos) << message_of(w);
  EXPECT_FALSE(fs::exists(d / "m.json"));
  EXPECT_FALSE(fs::exists(d / "missing"));
  // A missing --from file, and a file of another format.
  const CliRun missing = run_cli_args({"--json", "figure", "compare", "--from", (d / "nope.json").string(), "--out",
                                       (d / "c.png").string()});
  EXPECT_EQ(missing.code, 3);
  EXPECT_NE(message_of(missing).find("nope.json"), std::string::npos);
  std::ofstream(d / "mu.json") << R"({"format": "ambstudio.mu/1"})";
  const CliRun other = run_cli_args({"--json", "figure", "residuals", "--from", (d / "mu.json").string(), "--out",
                                     (d / "r.png").string()});
  EXPECT_EQ(other.code, 3);
  EXPECT_NE(message_of(other).find("expected \"ambstudio.ident/1\""), std::string::npos) << message_of(other);
  // ARX has no singular values to draw.
  const std::string arx = (d / "arx.json").string();
  ASSERT_EQ(run_cli_args({"identify", "--data", data, "--inputs", "u1,u2", "--outputs", "y", "--method", "arx", "--order", "2",
                          "--diagnostics", arx}).code, 0);
  const CliRun sv = run_cli_args({"--json", "figure", "singular-values", "--from", arx, "--out", (d / "s.png").string()});
  EXPECT_EQ(sv.code, 3);
  EXPECT_NE(message_of(sv).find("ARX"), std::string::npos) << message_of(sv);
  EXPECT_EQ(run_cli_args({"figure", "compare", "--from", arx, "--out", (d / "c.png").string()}).code, 0);
  EXPECT_FALSE(fs::exists(d / "r.png"));
  EXPECT_FALSE(fs::exists(d / "s.png"));
  fs::remove_all(d);
}

// `discrepancy --model SYSTEM` (the simulator variant, pipeline::simulator_discrepancy): the round trip from a
// `simulate --out` record with an undeclared effect back to that effect. The spiral drives x and y at 40 Hz at
// point 1; the record's ref_x, ref_y are the inputs. Reference: the key set in `simulate` (2e-4 s, two control
// periods: the search's grid holds it exactly). Two effects keep it short (22 simulations of 0.4 s, ~3 s).
TEST(CliDiscrepancy, SimulatorSystemRoundTripFindsTheSensorDelayOfASimulateRecord) {
  const fs::path d = temp_dir() / "sim_disc";
  fs::create_directories(d);
  const std::string rec = (d / "rec.csv").string(), clean = (d / "clean.csv").string(), out = (d / "report.json").string();
  const std::vector<std::string> run = {"simulate", "--system", "sensed", "--excitation", "spiral:amplitude=20e-6,frequency=40",
                                        "--duration", "0.4", "--point", "1", "--axis", "xy"};
  std::vector<std::string> with_delay = run, without = run;
  with_delay.insert(with_delay.end(), {"--set", "sensor_delay=2e-4", "--out", rec});
  without.insert(without.end(), {"--out", clean});
  ASSERT_EQ(run_cli_args(with_delay).code, 0);
  ASSERT_EQ(run_cli_args(without).code, 0);
  const CliRun r = run_cli_args({"--json", "discrepancy", "--data", rec, "--model", "sensed", "--inputs", "ref_x,ref_y",
                                 "--outputs", "x,y", "--effects", "sensor_delay,sensor_gain_error", "--out", out});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "ambstudio.simulator_discrepancy/1");
  ASSERT_EQ(j["effects"].size(), 1u) << j.dump();
  EXPECT_EQ(j["effects"][0]["name"], "sensor_delay");
  EXPECT_NEAR(j["effects"][0]["params"]["sensor_delay"].get<double>(), 2e-4, 1e-9);
  EXPECT_FALSE(j["effects"][0]["evidence"].empty());
  for (const char* o : {"x", "y"}) {
    EXPECT_GT(j["baseline"]["nrmse"][o].get<double>(), 0.05) << o;  // measured 7.4 %
    EXPECT_LT(j["final"]["nrmse"][o].get<double>(), 1e-3) << o;     // measured 0.017 %: the inputs' recovery
    EXPECT_TRUE(j["baseline"]["r2"].contains(o));
    EXPECT_TRUE(j["final"]["r2"].contains(o));
  }
  EXPECT_LT(j["effects"][0]["gain"].get<double>(), 0.01);
  EXPECT_EQ(nlohmann::json::parse(io::read_text_file(out))["fitted"]["sensor_delay"], j["effects"][0]["params"]["sensor_delay"]);
  // The right model gets no effect (its record reproduced to the inputs' recovery, 0.017 %).
  const CliRun c = run_cli_args({"--json", "discrepancy", "--data", clean, "--model", "sensed", "--inputs", "ref_x,ref_y",
                                 "--outputs", "x,y", "--effects", "sensor_delay,sensor_gain_error"});
  ASSERT_EQ(c.code, 0) << c.out;
  const auto jc = nlohmann::json::parse(c.out);
  EXPECT_TRUE(jc["effects"].empty()) << jc.dump();
  EXPECT_LT(jc["baseline"]["nrmse"]["y"].get<double>(), 1e-3);
  fs::remove_all(d);
}

// Misalignment from the same kind of record: it moves where the rotor settles (the PD holds x at 0.27 m off,
// engine/pipeline/README.md), which only an absolute record keeps. Reference: the keys set in `simulate`.
TEST(CliDiscrepancy, SimulatorSystemFindsTheMisalignmentOfASimulateRecord) {
  const fs::path d = temp_dir() / "sim_disc_mis";
  fs::create_directories(d);
  const std::string rec = (d / "rec.csv").string();
  ASSERT_EQ(run_cli_args({"simulate", "--system", "sensed", "--set", "misalignment_x=40e-6", "--set", "misalignment_y=-25e-6",
                          "--excitation", "spiral:amplitude=20e-6,frequency=40", "--duration", "0.4", "--axis", "xy", "--out",
                          rec}).code, 0);
  const CliRun r = run_cli_args({"--json", "discrepancy", "--data", rec, "--model", "sensed", "--inputs", "ref_x,ref_y",
                                 "--outputs", "x,y", "--effects", "misalignment"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["effects"].size(), 1u) << j.dump();
  EXPECT_EQ(j["effects"][0]["name"], "misalignment");
  // Two golden-section passes per axis: the last bracket is 325 µm · 0.618^24 ≈ 3 nm (measured 0.4 nm off).
  EXPECT_NEAR(j["effects"][0]["params"]["misalignment_x"].get<double>(), 40e-6, 0.05e-6);
  EXPECT_NEAR(j["effects"][0]["params"]["misalignment_y"].get<double>(), -25e-6, 0.05e-6);
  for (const char* o : {"x", "y"}) {
    EXPECT_GT(j["baseline"]["nrmse"][o].get<double>(), 0.3) << o;  // measured 81 % and 51 %
    EXPECT_LT(j["final"]["nrmse"][o].get<double>(), 1e-3) << o;    // measured 0.017 %
  }
  fs::remove_all(d);
}

TEST(CliDiscrepancy, SimulatorSystemBadInputNamesWhatIsWrongAndWritesNothing) {
  const fs::path d = temp_dir() / "sim_disc_bad";
  fs::create_directories(d);
  const std::string rec = (d / "rec.csv").string(), out = (d / "report.json").string();
  ASSERT_EQ(run_cli_args({"simulate", "--system", "sensed", "--excitation", "spiral:amplitude=20e-6,frequency=40", "--duration",
                          "0.05", "--axis", "xy", "--out", rec}).code, 0);
  std::ofstream(d / "model.json") << io::model_to_json(lti::StateSpace::gain(Eigen::MatrixXd::Identity(2, 2), 1e-4));
  const std::string model = (d / "model.json").string(), late = (d / "late.csv").string();
  io::TimeSeries cropped = io::read_csv(rec);
  cropped.start_time = 0.01;  // a record that does not begin at the simulator's start
  io::write_csv(late, cropped);
  const struct {
    std::vector<std::string> args;
    int code;
    std::string message;
  } cases[] = {
      {{"--model", "sensd", "--inputs", "ref_x,ref_y"}, 3, "'sensd' is neither a bundled system (self_sensing, sensed) nor a file"},
      {{"--model", "sensed", "--inputs", "ref_x,ref_y", "--effects", "sensor_delay,gremlins"}, 3,
       "unknown simulator effect 'gremlins' (known: sensor_delay, sensor_gain_error, imbalance, amplifier_dead_time, "
       "eddy_currents, hysteresis, misalignment)"},
      {{"--model", "sensed", "--inputs", "ref_y"}, 3, "inputs: the simulator variant takes the two excitation channels (x, y)"},
      {{"--model", "sensed", "--inputs", "ref_x,ref_y", "--set", "sensor_dealy=1e-4"}, 3, "sensor_dealy"},
      {{"--model", "sensed", "--inputs", "ref_x,ref_y", "--outputs", "x,z"}, 3, "records no signal named 'z'"},
      {{"--model", "sensed", "--inputs", "ref_x,ref_y", "--method", "arx"}, 2, "--method: not for a simulator system"},
      {{"--model", "sensed", "--inputs", "ref_x,ref_y", "--estimate", "0:200", "--validate", "200:500"}, 2,
       "--estimate: not for a simulator system"},
      {{"--model", "sensed", "--inputs", "ref_x,ref_y", "--report", (d / "r.html").string()}, 2,
       "--report: the HTML page is for state-space models"},
      {{"--model", model, "--inputs", "ref_x,ref_y", "--point", "2"}, 2, "--point: only with a simulator system"},
      {{"--inputs", "ref_x,ref_y", "--set", "kp=1e4"}, 2, "--set: only with a simulator system"},
      {{"--model", "sensed", "--inputs", "ref_x,ref_y", "--data", late}, 3, "the record must begin at t = 0"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"--json", "discrepancy", "--out", out};
    args.insert(args.end(), c.args.begin(), c.args.end());
    if (std::find(c.args.begin(), c.args.end(), "--data") == c.args.end()) args.insert(args.end(), {"--data", rec});
    if (std::find(c.args.begin(), c.args.end(), "--outputs") == c.args.end()) args.insert(args.end(), {"--outputs", "x,y"});
    const CliRun r = run_cli_args(args);
    EXPECT_EQ(r.code, c.code) << c.message << "\n" << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NE(j["message"].get<std::string>().find(c.message), std::string::npos) << j["message"];
    EXPECT_FALSE(fs::exists(out)) << c.message;
  }
  fs::remove_all(d);
}
