// The residual-to-effect workflow with the simulator as the model (pipeline/simulator_discrepancy, issue 12):
// each record is the bundled sensed bearing with one undeclared-effect key switched on, excited at point 1;
// the model is the bundled system without it. Reference: the key's value set here (a closed form of the
// data's origin) — the search must find the effect first and its value within the stated tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "pipeline/simulator_discrepancy.hpp"

namespace ambstudio::pipeline {
namespace {

/// 0.5 s of independent random-phase multisines on x and y at point 1, 8 µm per line, lines 5 … 150 Hz.
AmbExperiment experiment() {
  AmbExperiment e;
  e.name = "discrepancy", e.point = amb::InjectionPoint::Reference, e.excitation_rate_hz = 10000;
  const Eigen::Index N = 5000;
  e.excitation = Eigen::MatrixXd::Zero(N, 2);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> phase(0, 2 * M_PI);
  for (int c = 0; c < 2; ++c)
    for (double f = 5; f <= 150; f += 5) {
      const double p = phase(rng);
      for (Eigen::Index k = 0; k < N; ++k) e.excitation(k, c) += 8e-6 * std::sin(2 * M_PI * f * k / 1e4 + p);
    }
  return e;
}

ExperimentOptions recording() {
  ExperimentOptions o;
  o.signals = {"x", "y"};
  return o;
}

SimulatorDiscrepancyResult analyse(const std::map<std::string, std::string>& effect) {
  const AmbExperiment e = experiment();
  const ExperimentRecord measured = run_experiment(amb::load_system("sensed", effect), e, recording());
  SimulatorDiscrepancyOptions o;
  o.experiment = recording();
  const SimulatorDiscrepancyResult r = simulator_discrepancy(amb::load_system("sensed"), e, measured.deviations, o);
  std::printf("[corpus] simulator %s: NRMSE %.4f -> %.4f, %d simulations", effect.empty() ? "nothing" : effect.begin()->first.c_str(),
              r.baseline.combined, r.final.combined, r.simulations);
  for (const discrepancy::FoundEffect& f : r.effects) std::printf(" | %s %s", f.name.c_str(), f.params.dump().c_str());
  std::printf("\n");
  return r;
}

class SimulatorDiscrepancy : public ::testing::Test {
 protected:
  void SetUp() override {
#ifdef AMBSTUDIO_SANITIZED_BUILD
    GTEST_SKIP() << "about 80 simulations per case take many minutes instrumented; the release run has them";
#endif
  }
};

TEST_F(SimulatorDiscrepancy, SensorDelayIsFound) {
  const SimulatorDiscrepancyResult r = analyse({{"sensor_delay", "2e-4"}});
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "sensor_delay");
  EXPECT_NEAR(r.fitted.at("sensor_delay"), 2e-4, 1e-9);
}

TEST_F(SimulatorDiscrepancy, SensorGainErrorIsFound) {
  const SimulatorDiscrepancyResult r = analyse({{"sensor_gain_error", "0.1"}});
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "sensor_gain_error");
  EXPECT_NEAR(r.fitted.at("sensor_gain_error"), 0.1, 0.005);  // the golden section's last bracket: ±0.0015
}

TEST_F(SimulatorDiscrepancy, ImbalanceIsFoundAtItsSpeed) {
  // 180 Hz: above the excitation's lines, so that the peak is not input-coherent.
  const SimulatorDiscrepancyResult r = analyse({{"imbalance_force", "3"}, {"rotation_speed", "180"}});
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "imbalance");
  EXPECT_NEAR(r.fitted.at("rotation_speed"), 180, 0.5);
  EXPECT_NEAR(r.fitted.at("imbalance_force"), 3, 0.15);
}

TEST_F(SimulatorDiscrepancy, AmplifierDeadTimeIsFound) {
  const SimulatorDiscrepancyResult r = analyse({{"amplifier_dead_time", "3e-6"}});
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "amplifier_dead_time");
  EXPECT_NEAR(r.fitted.at("amplifier_dead_time"), 3e-6, 0.15e-6);
}

TEST_F(SimulatorDiscrepancy, EddyCurrentsAreFound) {
  const SimulatorDiscrepancyResult r = analyse({{"eddy_currents", "true"}, {"eddy_resistance", "100"}});
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "eddy_currents");
  EXPECT_NEAR(r.fitted.at("eddy_resistance"), 100, 5);
}

TEST_F(SimulatorDiscrepancy, HysteresisIsFound) {
  const SimulatorDiscrepancyResult r = analyse({{"hysteresis", "true"}, {"coercive_field", "300"}});
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "hysteresis");
  EXPECT_NEAR(r.fitted.at("coercive_field"), 300, 15);
}

TEST_F(SimulatorDiscrepancy, MisalignmentIsFoundFromTheOffsetItLeaves) {
  // The record as `simulate` writes it (from the simulator's start, absolute values): a deviation record
  // subtracts the operating point, and with it almost all that misalignment does. Reference: the force law of
  // test_amb_simulator's MisalignmentNeedsTheCurrentThatBalancesTheOffsetGaps balances at u_x = −i0 cosα (x + m)/g0
  // with the rotor at x in the sensor frame; the sensed bearing's PD (ki = 0) gives u_x = −kp x, so the rotor
  // settles at x = i0 cosα m / (g0 kp − i0 cosα), 0.27 m for the bundled values. That law is of air gaps
  // alone: checked on the bearing without iron and cross-coupling, then the search runs on the full one.
  const double mx = 40e-6, my = -25e-6;
  const AmbExperiment e = experiment();
  const ExperimentOptions rec = recording();
  amb::SimulationOptions s;  // the run as absolute_record means it: the excitation from t = 0, no lead-in
  s.injection = e.excitation, s.injection_rate_hz = e.excitation_rate_hz, s.point = e.point, s.axis = amb::InjectionAxis::XY;
  s.duration = static_cast<double>(e.excitation.rows()) / e.excitation_rate_hz, s.output_rate_hz = rec.rate_hz;
  s.signals = rec.signals;
  const auto run = [&s](const amb::SystemParameters& p) {
    amb::TimeSeriesSink sink;
    EXPECT_TRUE(amb::simulate(p, s, sink).levitated);
    return sink.take_record();
  };
  const std::map<std::string, std::string> keys = {{"misalignment_x", std::to_string(mx)}, {"misalignment_y", std::to_string(my)}};
  const std::map<std::string, std::string> air_gaps = {{"misalignment_x", std::to_string(mx)}, {"cross_coupling", "false"},
                                                       {"iron_reluctance", "false"}, {"gravity", "false"}};
  const amb::SystemParameters simple = amb::load_system("sensed", air_gaps);
  s.signals = {"x", "u_x"};
  const io::TimeSeries balanced = run(simple);
  s.signals = rec.signals;
  const double c = std::cos(M_PI / 8), i0 = simple.bias_current, g0 = simple.nominal_air_gap();
  const double settled_x = balanced.signal("x").tail(2000).mean(), settled_u = balanced.signal("u_x").tail(2000).mean();
  const double expected_x = i0 * c * mx / (g0 * simple.kp - i0 * c);
  const io::TimeSeries measured = run(amb::load_system("sensed", keys));
  std::printf("[corpus] misalignment 40 um: settled x %.3f um, u_x %.5f A (air gaps only; closed form x %.3f um), x %.3f um "
              "(full model)\n", settled_x * 1e6, settled_u, expected_x * 1e6, measured.signal("x").tail(2000).mean() * 1e6);
  EXPECT_NEAR(settled_u, -simple.kp * settled_x, 1e-3 * std::abs(settled_u));  // the PD at rest
  // Measured 6.3 % above the law: the two-state amplifiers' current ripple and the poles' angular width are
  // not in it (test_amb_simulator's PID case has x = 0 and is within 1 %).
  EXPECT_NEAR(settled_x, expected_x, 0.1 * expected_x);

  SimulatorDiscrepancyOptions o;
  o.experiment = rec;
  o.absolute_record = true;
  const SimulatorDiscrepancyResult r = simulator_discrepancy(amb::load_system("sensed"), e, measured, o);
  std::printf("[corpus] simulator misalignment: NRMSE %.4f -> %.4f, %d simulations", r.baseline.combined, r.final.combined,
              r.simulations);
  for (const discrepancy::FoundEffect& f : r.effects) std::printf(" | %s %s", f.name.c_str(), f.params.dump().c_str());
  std::printf("\n");
  ASSERT_FALSE(r.effects.empty());
  EXPECT_EQ(r.effects[0].name, "misalignment");
  // Two golden-section passes per axis on ±162 µm: the last bracket is 325 µm · 0.618^24 ≈ 3 nm (measured 0.4 nm off).
  EXPECT_NEAR(r.fitted.at("misalignment_x"), mx, 0.05e-6);
  EXPECT_NEAR(r.fitted.at("misalignment_y"), my, 0.05e-6);
  EXPECT_LT(r.final.combined, 1e-3);  // measured 27.7 % → 0.00 %
  EXPECT_GT(r.baseline.combined, 0.2);
}

TEST_F(SimulatorDiscrepancy, TheRightModelGetsNoEffect) {
  const SimulatorDiscrepancyResult r = analyse({});
  EXPECT_TRUE(r.effects.empty());
  EXPECT_LT(r.baseline.combined, 1e-9);  // the simulator is deterministic: its own record is reproduced exactly
}

TEST(SimulatorDiscrepancyInput, RefusesAnUnknownEffectAndMissingOutputs) {
  const AmbExperiment e = experiment();
  io::TimeSeries wrong = io::layout_of({"x", "z"}, {"m", "m"}, 1e4);
  wrong.values = Eigen::MatrixXd::Zero(e.excitation.rows(), 2);
  SimulatorDiscrepancyOptions o;
  o.experiment = recording();
  EXPECT_THROW(simulator_discrepancy(amb::load_system("sensed"), e, wrong, o), InvalidInput);
  o.effects = {"sensor_delay", "gremlins"};
  wrong.names = {"x", "y"};
  EXPECT_THROW(simulator_discrepancy(amb::load_system("sensed"), e, wrong, o), InvalidInput);
}

}  // namespace
}  // namespace ambstudio::pipeline
