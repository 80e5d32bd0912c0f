// The pluggable position controller and the shared simulation request.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "amb/position_controller.hpp"
#include "amb/simulation_request.hpp"
#include "amb/simulator.hpp"
#include "core/errors.hpp"
#include "invalid_input.hpp"
#include "io/model_file.hpp"

using namespace ambstudio;
using namespace ambstudio::amb;

namespace {

io::TimeSeries record_of(const SystemParameters& p, const SimulationOptions& o, SimulationSummary* summary = nullptr) {
  TimeSeriesSink sink;
  const SimulationSummary s = simulate(p, o, sink);
  if (summary) *summary = s;
  return sink.take_record();
}

}  // namespace

// The bundled PID's step responses against its difference equation evaluated by hand (closed form).
TEST(PositionController, PidFollowsItsDifferenceEquation) {
  PidController pid(2.0, 30.0, 0.01, 1e-3);
  const double e[3] = {1.0, 0.5, -0.25};
  double integral = 0, previous = 0;
  for (int k = 0; k < 3; ++k) {
    integral += e[k] * 1e-3;
    const double expected = 2.0 * e[k] + 30.0 * integral + (k == 0 ? 0.0 : 0.01 * (e[k] - previous) / 1e-3);
    previous = e[k];
    const Eigen::Vector2d u = pid.update({e[k], 0.0}, {0.0, -e[k]});  // x: r = e, y = 0; y: r = 0, y = −e
    EXPECT_DOUBLE_EQ(u.x(), expected);
    EXPECT_DOUBLE_EQ(u.y(), expected);
  }
}

// pid_state_space (the realization the LTI loops use) in the nonlinear loop gives the bundled PidController's
// run (second method: the difference equation) to round-off (the sums are ordered differently): the
// controller is a part that can be swapped, and its LTI form is the controller the simulator runs.
TEST(PositionController, StateSpacePidGivesThePidRun) {
  const SystemParameters p = load_system("sensed", {{"ki", "700000"}});  // table 2.2's PID on the sensed AMB
  SimulationOptions o;
  o.duration = 0.3;
  o.output_rate_hz = 10000;
  o.injection = Eigen::Vector2d(0, 20e-6);  // a 20 µm reference step on y at 0.15 s (e = 0 at the first
  o.injection_rate_hz = 2.0 / o.duration;   // sample, where the bundled PID's derivative starts at 0)
  SimulationSummary bundled, swapped;
  const io::TimeSeries a = record_of(p, o, &bundled);
  o.controller = std::make_shared<lti::StateSpace>(pid_state_space(p.kp, p.ki, p.kd, 1.0 / p.control_frequency));
  const io::TimeSeries b = record_of(p, o, &swapped);
  ASSERT_EQ(a.samples(), b.samples());
  EXPECT_LT((a.signal("y") - b.signal("y")).cwiseAbs().maxCoeff(), 1e-12);    // m, of a 20 µm step
  EXPECT_LT((a.signal("u_y") - b.signal("u_y")).cwiseAbs().maxCoeff(), 1e-8);  // A
  EXPECT_NEAR(a.signal("y").tail(300).mean(), 20e-6, 0.2e-6);                  // integral action: no sag
  EXPECT_NE(bundled.controller.find("PID"), std::string::npos);
  EXPECT_NE(swapped.controller.find("state space: 4 states"), std::string::npos);
}

// A controller that reads r and y (not e) and weights the reference differently — a
// two-degree-of-freedom law — is wired by its port names: static u = kp (0.5 r − y) leaves a
// steady-state error against a reference, which the record shows as the closed form predicts its sign.
TEST(PositionController, PortsAreWiredByName) {
  lti::StateSpace gain = lti::StateSpace::gain((Eigen::MatrixXd(2, 4) << 0, -20000, 0, 0, 0, 0, 10000, -20000).finished(), 1e-4);
  gain.set_input_names({"r_x", "y_x", "r_y", "y_y"});
  gain.set_output_names({"u_x", "u_y"});
  StateSpaceController c(gain, 1e-4, "test");
  const Eigen::Vector2d u = c.update({1e-6, 2e-6}, {3e-6, 4e-6});
  EXPECT_DOUBLE_EQ(u.x(), -20000 * 3e-6);
  EXPECT_DOUBLE_EQ(u.y(), 10000 * 2e-6 - 20000 * 4e-6);
}

TEST(PositionController, BadModelsAreRefusedWithTheReason) {
  const auto message = ambstudio::testing::invalid_input_message;
  lti::StateSpace continuous = pid_state_space(1, 0, 0, 1e-4);
  continuous = lti::StateSpace(continuous.A(), continuous.B(), continuous.C(), continuous.D(), 0.0);
  EXPECT_NE(message([&] { StateSpaceController(continuous, 1e-4, "c.json"); }).find("must be discrete"), std::string::npos);
  EXPECT_NE(message([&] { StateSpaceController(pid_state_space(1, 0, 0, 2e-4), 1e-4, "c.json"); }).find("Ts = 1/control_frequency"),
            std::string::npos);
  lti::StateSpace wrong_port = pid_state_space(1, 0, 0, 1e-4);
  wrong_port.set_input_names({"e_x", "current"});
  EXPECT_NE(message([&] { StateSpaceController(wrong_port, 1e-4, "c.json"); }).find("'current' is not a port"), std::string::npos);
  lti::StateSpace wrong_output = pid_state_space(1, 0, 0, 1e-4);
  wrong_output.set_output_names({"u_x", "force"});
  EXPECT_THROW(StateSpaceController(wrong_output, 1e-4, "c.json"), InvalidInput);
}

// A controller whose output grows without bound (an eigenvalue 1e10 of A) stops the run as a numerical
// failure naming the time, not as a record with Inf in it.
TEST(PositionController, NonFiniteOutputIsANumericalFailure) {
  lti::StateSpace runaway(Eigen::Matrix2d::Identity() * 1e10, Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity(),
                          Eigen::Matrix2d::Identity() * 20000, 1e-4);
  runaway.set_input_names({"e_x", "e_y"});
  runaway.set_output_names({"u_x", "u_y"});
  SimulationOptions o;
  o.duration = 0.02;
  o.on_contact = ContactBehaviour::Clamp;
  o.injection = Eigen::MatrixXd::Constant(1, 1, 1e-6);
  o.injection_rate_hz = 1.0 / o.duration;
  o.controller = std::make_shared<lti::StateSpace>(runaway);
  TimeSeriesSink sink;
  try {
    simulate(load_system("sensed"), o, sink);
    ADD_FAILURE() << "no NumericalFailure";
  } catch (const NumericalFailure& e) {
    EXPECT_NE(std::string(e.what()).find("is not finite at t = "), std::string::npos) << e.what();
  }
}

// The system file chooses the default controller; a model file next to it is found relative to it.
TEST(PositionController, SystemFileChoosesTheController) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ambstudio_ctrl_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const SystemParameters base = load_system("sensed");
  io::write_model((dir / "pd.json").string(), pid_state_space(base.kp, 0, base.kd, 1.0 / base.control_frequency));
  std::ofstream(dir / "system.json") << R"({"format": 1, "base": "sensed", "controller": "pd.json"})";
  const SystemParameters p = load_system((dir / "system.json").string());
  EXPECT_EQ(std::filesystem::path(p.controller), dir / "pd.json");
  EXPECT_NE(make_position_controller(p, nullptr)->description().find("state space"), std::string::npos);
  std::ofstream(dir / "missing.json") << R"({"format": 1, "base": "sensed", "controller": "nowhere.json"})";
  SimulationRequest r;
  r.system = (dir / "missing.json").string();
  const std::vector<std::string> problems = r.problems();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("nowhere.json"), std::string::npos) << problems[0];
  std::filesystem::remove_all(dir);
}

TEST(SimulationRequest, JsonAndKeyValueFormsRoundTrip) {
  SimulationRequest r;
  r.system = "self_sensing";
  r.overrides = {{"mass", "2.5"}, {"saturation", "true"}};
  r.excitation = "sweep:amplitude=50e-6,f0=5,f1=300";
  r.seed = 42, r.point = 2, r.axis = "xy", r.duration_s = 0.25, r.rate_hz = 20000;
  r.signals = {"y", "y_dcm"};
  r.clamp = true;
  const SimulationRequest back = simulation_request_from_json(to_json(r), "test");
  EXPECT_EQ(to_json(back), to_json(r));
  const SimulationRequest kv = simulation_request_from_key_values(
      {"system=self_sensing", "set.mass=2.5", "set.saturation=true", "excitation=sweep:amplitude=50e-6,f0=5,f1=300",
       "seed=42", "point=2", "axis=xy", "duration_s=0.25", "rate_hz=20000", "signals=y,y_dcm", "clamp=true"},
      "test");
  EXPECT_EQ(to_json(kv), to_json(r));
}

TEST(SimulationRequest, ProblemsAreListedBeforeAnythingRuns) {
  SimulationRequest r;
  r.point = 4, r.axis = "z", r.duration_s = -1, r.rate_hz = 300000;
  r.signals = {"y", "y", "nonsense"};
  r.overrides = {{"mass", "-1"}};
  const std::vector<std::string> p = r.problems();
  std::string all;
  for (const auto& line : p) all += line + "\n";
  for (const char* expected : {"point: 4", "axis: 'z'", "duration_s", "rate_hz: 300000", "'y' is listed twice", "mass"})
    EXPECT_NE(all.find(expected), std::string::npos) << expected << " not in:\n" << all;
  EXPECT_THROW(prepare(r), InvalidInput);
  std::string error;
  EXPECT_FALSE(r.is_valid(&error));
  EXPECT_EQ(error.back(), all[all.size() - 2]);  // the same lines
  const auto message = ambstudio::testing::invalid_input_message;
  EXPECT_NE(message([] { simulation_request_from_json({{"duration", 1}}, "req.json"); }).find("req.json: field 'duration': unknown"),
            std::string::npos);
  EXPECT_NE(message([] { simulation_request_from_json({{"point", 2.5}}, "req.json"); }).find("whole number"), std::string::npos);
  EXPECT_NE(message([] { simulation_request_from_key_values({"seed"}, "box"); }).find("expected key=value"), std::string::npos);
  EXPECT_NE(message([] { simulation_request_from_key_values({"rate_hz=fast"}, "box"); }).find("not a number"), std::string::npos);
  SimulationRequest longest;
  longest.duration_s = 1e308;  // would overflow the period count
  EXPECT_NE(longest.problems().at(0).find("duration_s"), std::string::npos);
  longest.duration_s = 0.1, longest.rate_hz = 1e-300;
  EXPECT_NE(longest.problems().at(0).find("rate_hz"), std::string::npos);
  SimulationRequest largest_seed;
  largest_seed.seed = 18446744073709551615ull;  // 2^64 − 1 round-trips through the JSON form
  EXPECT_EQ(simulation_request_from_json(to_json(largest_seed), "test").seed, largest_seed.seed);
  EXPECT_NE(message([] { simulation_request_from_json({{"seed", -1}}, "req.json"); }).find("whole number"), std::string::npos);
  SimulationRequest ok;
  ok.signals = {"nonsense"};
  EXPECT_NE(ok.problems().at(0).find("no signal named 'nonsense'"), std::string::npos);
}

// The record carries the units of the signal table.
TEST(SimulationRequest, RecordsCarryTheirUnits) {
  SimulationRequest r;
  r.duration_s = 0.002;
  r.signals = {"y", "vy", "u_y", "v1", "duty1", "i1", "force_y", "B1"};
  PreparedSimulation run = prepare(r);
  TimeSeriesSink sink;
  simulate(run.system, run.options, sink);
  EXPECT_EQ(sink.record().units, (std::vector<std::string>{"m", "m/s", "A", "V", "1", "A", "N", "T"}));
  EXPECT_EQ(sink.record().samples(), 20);
}

// The memory estimate before a run: the streaming anti-alias filter holds 2 × taps rows of every recorded
// signal (taps = 8 × factor + 1, spectral::automatic_filter_order), the excitation 24 B a sample and
// channel, an in-memory record 8 B a sample and column. A 240 GB excitation exceeds any budget here and is
// a problem of the request, with the estimate in its message.
TEST(SimulationRequest, MemoryIsEstimatedBeforeARunAndOversizedRequestsAreRefused) {
  SimulationRequest r;
  r.rate_hz = 100;  // factor 10^4
  r.signals = {"x", "y"};
  const SystemParameters p = load_system("sensed");
  ResourceEstimate e = estimate_resources(r, p);
  EXPECT_DOUBLE_EQ(e.filter_bytes, 16.0 * (8 * 10000 + 1) * 2);
  EXPECT_EQ(e.excitation_bytes, 0);
  EXPECT_EQ(e.record_bytes, 0);
  EXPECT_GT(e.budget_bytes, 0);
  r.record_in_memory = true;
  r.duration_s = 2;
  EXPECT_DOUBLE_EQ(estimate_resources(r, p).record_bytes, 8.0 * 200 * 3);
  r.excitation = "white:amplitude=1e-6,f1=100,rate=1e10,duration=1";
  e = estimate_resources(r, p);
  EXPECT_DOUBLE_EQ(e.excitation_bytes, 24.0 * 1e10);
  ASSERT_GT(e.total(), e.budget_bytes);
  const std::vector<std::string> problems = r.problems();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("resources: the run needs about 240 GB of memory", 0), 0u) << problems[0];
}
