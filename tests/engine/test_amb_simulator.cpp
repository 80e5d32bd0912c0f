// Nonlinear AMB simulation against closed forms: static equilibrium under gravity (differential driving
// force law), integral action of the PID, current ripple V·T/(2L) of (2.5), determinism, delevitation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <map>

#include "amb/batch_runner.hpp"
#include "amb/dense_trajectory.hpp"
#include "amb/pwm_period.hpp"
#include "amb/simulator.hpp"
#include "core/errors.hpp"
#include "signals/excitation.hpp"
#include "stats/fit_measures.hpp"
#include "invalid_input.hpp"

using namespace ambstudio;
using namespace ambstudio::amb;

namespace {

TimeSeriesSink run(const SystemParameters& p, SimulationOptions o) {
  TimeSeriesSink sink;
  const SimulationSummary s = simulate(p, o, sink);
  EXPECT_EQ(s.samples, sink.record().samples());
  return sink;
}

double tail_mean(const Eigen::VectorXd& v, Eigen::Index n) { return v.tail(n).mean(); }

Eigen::MatrixXd signals_multisine_20um(double duration) {
  return signals::multisine({.amplitude = 20e-6, .f0_hz = 5, .f1_hz = 50, .timing = {duration, 10000.0},
                             .phases = signals::MultisinePhases::Schroeder})
      .values;
}

}  // namespace

// Sensed AMB (table 2.1, PD) under gravity: the rotor settles where the magnetic force of differential
// driving balances m g, with the controller's static current i_y = −kp·y. With decoupled magnets and no
// iron the force law is exact: k[(i0 + i_y)²/(g0 − c y)² − (i0 − i_y)²/(g0 + c y)²], k = μ0 N² A c / 4.
TEST(AmbSimulator, SensedRotorSagsToTheStaticEquilibriumUnderGravity) {
  const SystemParameters p = load_system("sensed", {{"cross_coupling", "false"}, {"iron_reluctance", "false"}});
  SimulationOptions o;
  o.duration = 0.25;
  o.output_rate_hz = 10000;
  const TimeSeriesSink rec = run(p, o);
  const double y_sim = tail_mean(rec.record().signal("y"), 500);

  const double N = p.turns_per_magnet(), A = p.pole_width * p.axial_length, g0 = p.nominal_air_gap();
  const double c = std::cos(M_PI / 8), k = kMu0 * N * N * A * c / 4, i0 = p.bias_current;
  auto net_force = [&](double y) {
    const double iy = -p.kp * y;
    return k * (std::pow(i0 + iy, 2) / std::pow(g0 - c * y, 2) - std::pow(i0 - iy, 2) / std::pow(g0 + c * y, 2)) -
           p.mass * p.gravitational_acceleration;
  };
  double lo = -200e-6, hi = 0;
  for (int i = 0; i < 100; ++i) (net_force(0.5 * (lo + hi)) < 0 ? hi : lo) = 0.5 * (lo + hi);  // F(lo) > 0 > F(hi)
  const double y_eq = 0.5 * (lo + hi);
  EXPECT_NEAR(y_sim, y_eq, 0.01 * std::abs(y_eq)) << "simulated " << y_sim << " m, equilibrium " << y_eq << " m";
  // Footnote 13 of section 3.2.1: the gravity offset is visible, tens of micrometres (linearized: m g / (ki kp − ks)).
  const double ki = 4 * k * i0 / (g0 * g0), ks = 4 * k * i0 * i0 * c / std::pow(g0, 3);
  EXPECT_NEAR(y_sim, -p.mass * p.gravitational_acceleration / (ki * p.kp - ks), 0.05 * std::abs(y_sim));
  EXPECT_NEAR(tail_mean(rec.record().signal("x"), 500), 0.0, 1e-9);
}

TEST(AmbSimulator, SelfSensingParameterSetWithPidRemovesTheGravityOffset) {
  // Table 2.2 (PID, 30 kHz amplifiers, 3.86 kg), full network with iron and eddy currents; ideal position
  // sensors on both axes here (DCM is tested below).
  const SystemParameters p = load_system("self_sensing", {{"dcm_self_sensing", "false"}});
  SimulationOptions o;
  o.duration = 0.3;
  o.output_rate_hz = 10000;
  TimeSeriesSink rec;
  const SimulationSummary s = simulate(p, o, rec);
  EXPECT_TRUE(s.levitated);
  EXPECT_LT(s.max_radial_m, 100e-6);
  EXPECT_NEAR(tail_mean(rec.record().signal("y"), 200), 0.0, 0.2e-6);
  // The top coil carries the gravity load: i1 − i3 = 2 i_y = 2 m g / k_i at y = 0 (k_i ≈ 56 N/A).
  const double di = tail_mean(rec.record().signal("i1"), 200) - tail_mean(rec.record().signal("i3"), 200);
  EXPECT_NEAR(di, 2 * p.mass * p.gravitational_acceleration / 56.0, 0.05 * di);
}

// (2.5) with the rotor at rest and R i ≪ V: the coil current rises at V/L for d·T, so the peak-to-peak
// ripple at d ≈ ½ is V·T/(2L), L = N² P(x, y) from the magnetic circuit.
TEST(AmbSimulator, CurrentRippleMatchesVTOverTwoL) {
  const SystemParameters p = load_system("sensed", {{"cross_coupling", "false"}});
  SimulationOptions o;
  o.duration = 0.03;
  o.output_rate_hz = 1e6;
  const TimeSeriesSink rec = run(p, o);
  const Eigen::VectorXd i1 = rec.record().signal("i1"), d1 = rec.record().signal("duty1"), y = rec.record().signal("y");
  const int per = static_cast<int>(std::lround(1e6 / p.switching_frequency));
  double pp = 0;
  const int periods = 50;
  for (int k = 0; k < periods; ++k) {
    const Eigen::VectorXd seg = i1.segment(i1.size() - (k + 1) * per - 1, per);
    pp += (seg.maxCoeff() - seg.minCoeff()) / periods;
  }
  const ReluctanceNetwork net(p);
  const double L = std::pow(p.turns_per_magnet(), 2) * net.permeance(0, tail_mean(y, 1000))(0, 0);
  const double T = 1 / p.switching_frequency, d = tail_mean(d1, 1000), i = tail_mean(i1, 1000);
  EXPECT_NEAR(pp, p.supply_voltage * T / (2 * L), 0.05 * pp);
  // Sharper: the rise (V − R i)·d·T/L of the centre-aligned on-interval, less what 1 MHz samples can miss
  // of the two extremes (up to one microsecond of slope V/L at each).
  const double rise = (p.supply_voltage - p.coil_resistance * i) * d * T / L, miss = 2 * p.supply_voltage / L * 1e-6;
  EXPECT_LE(pp, rise * 1.001);
  EXPECT_GE(pp, rise - miss);
}

TEST(AmbSimulator, DeterministicAndEddyCurrentsMakeTheCurrentJump) {
  const SystemParameters p = load_system("sensed");
  SimulationOptions o;
  o.duration = 0.004;
  const TimeSeriesSink a = run(p, o), b = run(p, o);
  EXPECT_EQ(a.record().values, b.record().values);  // bit-identical
  // Eddy currents: at each voltage edge the current steps by 2V/(R_e + R) (section 2.1.2, figure 2.6).
  const SystemParameters pe = load_system("sensed", {{"eddy_currents", "true"}});
  const TimeSeriesSink e = run(pe, o);
  const Eigen::VectorXd i = e.record().signal("i1"), v = e.record().signal("v1");
  double jump = 0;
  for (Eigen::Index k = 1; k < i.size(); ++k)
    if (v(k) != v(k - 1)) jump = std::max(jump, std::abs(i(k) - i(k - 1)));
  const double expected = 2 * pe.supply_voltage / (pe.eddy_resistance + pe.coil_resistance);
  EXPECT_GT(jump, 0.8 * expected);
  EXPECT_LT(jump, expected + 0.02);  // plus at most 1 µs of ordinary ripple slope
}

TEST(AmbSimulator, LargeControllerOutputInjectionDelevitates) {
  const SystemParameters p = load_system("sensed");
  SimulationOptions o;
  o.duration = 0.05;
  o.output_rate_hz = 10000;
  o.point = InjectionPoint::ControllerOutput;
  o.axis = InjectionAxis::Y;
  o.injection = Eigen::MatrixXd::Constant(1000, 1, 6.0);  // 6 A extra on the top coil, held 0.05 s
  o.injection_rate_hz = 20000;
  TimeSeriesSink rec;
  const SimulationSummary s = simulate(p, o, rec);
  EXPECT_FALSE(s.levitated);
  EXPECT_GT(s.delevitation_time, 0.0);
  EXPECT_LT(s.delevitation_time, 0.05);
  EXPECT_LT(s.simulated_time, 0.05);  // stopped at contact
  EXPECT_NEAR(s.max_radial_m, p.retainer_clearance, 5e-6);
}

TEST(AmbSimulator, BadOptionsAreRejected) {
  TimeSeriesSink sink;
  SimulationOptions o;
  o.duration = 0.001;
  EXPECT_THROW(simulate(load_system("sensed", {{"control_frequency", "7000"}}), o, sink), InvalidInput);
  o.output_rate_hz = 300000;
  EXPECT_THROW(simulate(load_system("sensed"), o, sink), InvalidInput);
  o.output_rate_hz = 1e6;
  o.duration = -1;
  EXPECT_THROW(simulate(load_system("sensed"), o, sink), InvalidInput);
  o.duration = 0.001;
  o.injection = Eigen::MatrixXd::Zero(10, 1);
  EXPECT_THROW(simulate(load_system("sensed"), o, sink), InvalidInput);  // no injection rate
  o.injection.resize(0, 0);
  o.rotor_position = {std::nan(""), 0.0};
  EXPECT_THROW(simulate(load_system("sensed"), o, sink), InvalidInput);
}

// Reference: resources/systems/sensed.json (table 2.1 of the reference: m = 3 kg, i0 = 3 A, 50 turns).
TEST(SystemParameters, NumberValueReadsEveryNumberKeyAndRefusesOthers) {
  const SystemParameters p = load_system("sensed");
  EXPECT_EQ(number_value(p, "mass"), 3.0);
  EXPECT_EQ(number_value(p, "bias_current"), 3.0);
  EXPECT_EQ(number_value(p, "coil_turns"), 50.0);
  EXPECT_EQ(number_value(load_system("sensed", {{"kp", "12345"}}), "kp"), 12345.0);
  for (const auto& info : parameter_catalogue()) {
    if (!info.is_switch) {
      EXPECT_NO_THROW(number_value(p, info.key)) << info.key;
    }
  }
  EXPECT_THROW(number_value(p, "saturation"), InvalidInput);  // a switch
  EXPECT_THROW(number_value(p, "no_such_key"), InvalidInput);
}

TEST(SystemParameters, SetNumberValueWritesTheKeyNumberValueReads) {
  SystemParameters p = load_system("sensed");
  for (const auto& info : parameter_catalogue()) {
    if (info.is_switch) continue;
    set_number_value(p, info.key, number_value(p, info.key) + 0.5);
    EXPECT_EQ(number_value(p, info.key), number_value(load_system("sensed"), info.key) + 0.5) << info.key;
  }
  EXPECT_EQ(p.kd, 38.5);  // sensed.json: kd = 38
  EXPECT_THROW(set_number_value(p, "saturation", 1), InvalidInput);
  EXPECT_THROW(set_number_value(p, "no_such_key", 1), InvalidInput);
}

// Every number key has a range; values outside it are refused before a run, with the range and unit in
// the message (1e308 printed as 1e+308, not as 309 digits). The coils' L/R must exceed the fixed step:
// one turn per pole gives L = N²·P(0,0) about 1.3e-5 s at 0.2 ohm, below the 25 us step.
TEST(AmbSimulator, ParametersOutsideTheirRangeAndUnresolvedTimeConstantsAreRefused) {
  using ambstudio::testing::invalid_input_message;
  EXPECT_NE(invalid_input_message([] { load_system("sensed", {{"coil_resistance", "1e308"}}); })
                .find("key 'coil_resistance': must lie in 0 … 100 ohm, got 1e+308"),
            std::string::npos);
  EXPECT_NE(invalid_input_message([] { load_system("sensed", {{"axial_length", "1e-300"}}); })
                .find("must lie in 0.001 … 2 m, got 1e-300"),
            std::string::npos);
  for (const ParameterInfo& info : parameter_catalogue()) {
    if (info.is_switch) continue;
    EXPECT_LT(info.minimum, info.maximum) << info.key;
    EXPECT_THROW(load_system("sensed", {{info.key, "1e308"}}), InvalidInput) << info.key;
  }
  TimeSeriesSink sink;
  SimulationOptions o;
  o.duration = 0.001;
  EXPECT_NE(invalid_input_message([&] { simulate(load_system("sensed", {{"coil_turns", "1"}}), o, sink); })
                .find("electrical time constant L/R = 1.29"),
            std::string::npos);
}

TEST(AmbSimulator, BadSignalSelectionAndStepOptionsAreRejected) {
  TimeSeriesSink sink;
  SimulationOptions o;
  o.duration = 0.001;
  o.signals = {"y", "z"};
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { simulate(load_system("sensed"), o, sink); }).find("no signal named 'z'"),
            std::string::npos);
  o.signals = {"y_dcm"};  // only self-sensing systems have it
  EXPECT_THROW(simulate(load_system("sensed"), o, sink), InvalidInput);
  o.signals = {"y", "x", "y"};
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { simulate(load_system("sensed"), o, sink); }).find("twice"),
            std::string::npos);
  o.signals.clear();
  o.fixed_step = -1e-6;
  EXPECT_THROW(simulate(load_system("sensed"), o, sink), InvalidInput);
  o.fixed_step = 0;
  o.relative_tolerance = 0;
  EXPECT_THROW(simulate(load_system("sensed"), o, sink), InvalidInput);
}

// Second method: fixed steps (one per interval between edges, the default) against adaptive steps with
// error control at a tolerance of 1e-10, on the self-sensing AMB driven by a 20 µm multisine.
TEST(AmbSimulator, FixedStepsBetweenEdgesAgreeWithTightErrorControl) {
  const SystemParameters p = load_system("self_sensing");
  SimulationOptions o;
  o.duration = 0.03;
  o.injection = signals_multisine_20um(o.duration);
  o.injection_rate_hz = 10000;
  o.signals = {"y", "i1", "force_y", "y_dcm"};
  o.dcm = calibrate_dcm(p);
  const TimeSeriesSink fixed = run(p, o);
  o.fixed_step = 0;
  o.relative_tolerance = 1e-10;
  const TimeSeriesSink adaptive = run(p, o);
  ASSERT_EQ(fixed.record().samples(), adaptive.record().samples());
  EXPECT_LT((fixed.record().signal("y") - adaptive.record().signal("y")).cwiseAbs().maxCoeff(), 1e-10);         // m (range ≈ 40 µm)
  EXPECT_LT((fixed.record().signal("y_dcm") - adaptive.record().signal("y_dcm")).cwiseAbs().maxCoeff(), 1e-10);  // m
  EXPECT_LT((fixed.record().signal("i1") - adaptive.record().signal("i1")).cwiseAbs().maxCoeff(), 1e-5);         // A
  EXPECT_LT((fixed.record().signal("force_y") - adaptive.record().signal("force_y")).cwiseAbs().maxCoeff(), 1e-3);  // N
}

// A selection records the same bits as the full record: it changes what is kept, not the dynamics (also
// when it leaves out the plant's outputs, which are then not evaluated at 1 MHz), with linear and with
// saturating iron.
TEST(AmbSimulator, SignalSelectionKeepsTheFullRecordsColumns) {
  for (const char* saturation : {"false", "true"}) {
    const SystemParameters p = load_system("sensed", {{"eddy_currents", "true"}, {"saturation", saturation}});
    SimulationOptions o;
    o.duration = 0.005;
    o.output_rate_hz = 100000;
    const TimeSeriesSink all = run(p, o);
    for (const std::vector<std::string>& selection : {std::vector<std::string>{"B3", "y", "u_y"}, {"y", "u_y"}}) {
      o.signals = selection;
      const TimeSeriesSink some = run(p, o);
      EXPECT_EQ(some.record().names, o.signals);
      for (const auto& n : o.signals) EXPECT_EQ(some.record().signal(n), all.record().signal(n)) << n << ", saturation " << saturation;
    }
  }
}

TEST(MagneticPlant, FirstOrderNetworkExpansionMatchesTheExactSolve) {
  // Second method: the plant with the expansion (default) against the plant solving the network exactly.
  const SystemParameters p = load_system("sensed", {{"eddy_currents", "true"}});
  const MagneticPlant approx(p), exact(p, {.network_refresh_distance = 0});
  PlantContext ca = approx.make_context(), ce = exact.make_context();
  PlantState s = approx.state_with_currents(30e-6, -50e-6, Eigen::Vector4d(3.4, 2.9, 2.6, 3.1));
  approx.outputs(ca, s, Eigen::Vector4d::Constant(50));  // expansion point here
  position(s) += Eigen::Vector2d(0.3e-6, -0.35e-6);       // within the 0.5 µm refresh distance
  const PlantOutputs a = approx.outputs(ca, s, Eigen::Vector4d(50, -50, 50, -50));
  const PlantOutputs b = exact.outputs(ce, s, Eigen::Vector4d(50, -50, 50, -50));
  EXPECT_LT((a.current - b.current).norm(), 1e-6 * b.current.norm());
  EXPECT_LT((a.magnetic.force - b.magnetic.force).norm(), 1e-5 * b.magnetic.force.norm() + 1e-6);
}

TEST(MagneticPlant, SaturatedExpansionFollowsTheIteratedNetwork) {
  // Second method: the expanded saturated network against iterating it at every evaluation, along a path
  // that moves the rotor by 20 µm and the fluxes by ±15 %, with the bias partly in saturation (B_sat
  // 0.45 T: the iron's permeability is down ≈ 7 % at the 0.29 T bias) and deep in it (B_sat 0.2 T); also
  // with decoupled magnets, whose expansion takes its position derivatives by differences.
  for (const auto& [saturation_flux_density, cross_coupling] :
       {std::pair<const char*, const char*>{"0.45", "true"}, {"0.2", "true"}, {"0.45", "false"}}) {
    const SystemParameters p = load_system("sensed", {{"saturation", "true"}, {"cross_coupling", cross_coupling},
                                                      {"saturation_flux_density", saturation_flux_density}});
    const MagneticPlant approx(p, {.min_evaluations_per_expansion = 0}), exact(p, {.network_refresh_distance = 0});
    PlantContext ca = approx.make_context(), ce = exact.make_context();
    const PlantState start = exact.state_with_currents(30e-6, -50e-6, Eigen::Vector4d(3.4, 2.9, 2.6, 3.1));
    const Eigen::Vector4d v(50, -50, 50, -50);
    double worst_current = 0, worst_force = 0;
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      PlantState s = start;
      fluxes(s).array() *= 1 + 0.15 * Eigen::Array4d(std::sin(3 * a), std::cos(5 * a), std::sin(7 * a + 1), std::cos(2 * a));
      position(s) += 20e-6 * Eigen::Vector2d(std::sin(a), 1 - std::cos(a));
      const PlantOutputs e = exact.outputs(ce, s, v), x = approx.outputs(ca, s, v);
      worst_current = std::max(worst_current, (x.magnetizing - e.magnetizing).cwiseAbs().maxCoeff() / e.magnetizing.cwiseAbs().maxCoeff());
      worst_force = std::max(worst_force, (x.magnetic.force - e.magnetic.force).norm() / e.magnetic.force.norm());
    }
    const NetworkStatistics& stats = ca.statistics;
    std::cout << "B_sat " << saturation_flux_density << " T, cross coupling " << cross_coupling << ": " << stats.expansions << " expansion points for " << n
              << " evaluations; worst relative error: magnetizing current " << worst_current << ", force "
              << worst_force << "; the expansions' own check " << stats.largest_error << "\n";
    // The tolerance (1e-6) is checked along the directions the state last moved in, and again only once
    // the iron is 2 % deeper in saturation; the path turns away from those directions, and the net force
    // is a difference of pole forces several times larger than it.
    EXPECT_LT(worst_current, 5e-6);
    EXPECT_LT(worst_force, 3e-5);
    EXPECT_LE(stats.largest_error, PlantOptions{}.saturation_tolerance);
    EXPECT_EQ(stats.iterated, 0);
    if (std::string(saturation_flux_density) == "0.45") {
      EXPECT_LT(stats.expansions, n / 3);
    }
  }
}

TEST(BatchRunner, ResultsIndependentOfThreadCount) {
  std::vector<SimulationJob> jobs;
  for (int k = 0; k < 3; ++k) {
    SimulationJob j{load_system("sensed", {{"mass", std::to_string(2.0 + k)}}), {}};
    j.options.duration = 0.01;
    j.options.output_rate_hz = 10000;
    jobs.push_back(j);
  }
  jobs::ThreadPool one(1), two(2);
  const auto a = run_simulations(jobs, one, {.keep_records = true});
  const auto b = run_simulations(jobs, two, {.keep_records = true});
  for (size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(a[i].record.values, b[i].record.values);
    EXPECT_EQ(a[i].summary.max_radial_m, b[i].summary.max_radial_m);
  }
  EXPECT_GT(a[2].summary.max_radial_m, a[0].summary.max_radial_m);  // heavier rotor sags further
}

// DCM self-sensing (section 2.1.4). Closed form from (2.5)/(2.6): at a fixed 50 % duty the coil current
// rises for T/2 at (V − R i)/L, so i_max = max − mean = (V − R i) T/(4 L), and with
// 1/L = 2 (g0 − y cos α)/(μ0 N² A) (two gaps, iron neglected) the conversion constant at the bias current is
// k_dcm = d i_max/dy = −(V − R i0) T cos α / (2 μ0 N² A).
TEST(DcmSelfSensing, CalibrationMatchesTheRippleClosedForm) {
  const SystemParameters p = load_system(
      "self_sensing", {{"cross_coupling", "false"}, {"iron_reluctance", "false"}, {"eddy_currents", "false"}});
  const DcmCalibration c = calibrate_dcm(p);
  const double A = p.pole_width * p.axial_length, N = p.turns_per_magnet();
  const double expected = -(p.supply_voltage - p.coil_resistance * p.bias_current) / p.switching_frequency *
                          std::cos(M_PI / 8) / (2 * kMu0 * N * N * A);
  EXPECT_NEAR(c.k_dcm, expected, 0.002 * std::abs(expected));
  EXPECT_GT(c.r_squared, 0.999);
  EXPECT_EQ(c.points, 35);
  // The bundled self-sensing system (eddy currents, full network) stays within a few percent of it.
  const DcmCalibration full = calibrate_dcm(load_system("self_sensing"));
  EXPECT_NEAR(full.k_dcm, expected, 0.05 * std::abs(expected));
}

TEST(DcmSelfSensing, EstimateTracksTheRotorInRegionA) {
  // Table 2.2 system, y from DCM only, a 20 µm Schroeder multisine (5–50 Hz) at the reference: small,
  // slow excitation keeps the AMB in region A (section 3.2.3).
  const SystemParameters p = load_system("self_sensing");
  SimulationOptions o;
  o.duration = 0.3;
  o.output_rate_hz = 10000;
  o.injection = signals_multisine_20um(o.duration);
  o.injection_rate_hz = 10000;
  TimeSeriesSink rec;
  const SimulationSummary s = simulate(p, o, rec);
  ASSERT_TRUE(s.levitated);
  ASSERT_TRUE(s.dcm.has_value());
  const Eigen::Index skip = 600;  // settling
  const Eigen::VectorXd y = rec.record().signal("y").tail(rec.record().samples() - skip), e = rec.record().signal("y_dcm").tail(rec.record().samples() - skip);
  const double corr = ((y.array() - y.mean()) * (e.array() - e.mean())).sum() /
                      std::sqrt((y.array() - y.mean()).square().sum() * (e.array() - e.mean()).square().sum());
  EXPECT_GE(corr, 0.9);
  EXPECT_GT(y.maxCoeff() - y.minCoeff(), 10e-6);  // the rotor really moved
}

// dcm_bandwidth (issue 14's experiment switch): the recorded ŷ must be the first-order low-pass of the raw
// estimate (2.7), which a second method rebuilds from the recorded i_max and B̂ at each new measurement (at
// 1 MHz every 66.7 µs measurement shows as a change of i_max) and filters offline with a = 1 − e^(−2π f_c Δt).
TEST(DcmSelfSensing, BandwidthLowPassesTheEstimateAsAFirstOrderFilter) {
  const SystemParameters p = load_system("self_sensing", {{"dcm_bandwidth", "300"}});
  SimulationOptions o;
  o.duration = 0.02;
  o.output_rate_hz = 1e6;
  o.signals = {"dcm_i_max", "dcm_b_hat", "y_dcm"};
  o.dcm = calibrate_dcm(p);
  TimeSeriesSink rec;
  ASSERT_TRUE(simulate(p, o, rec).levitated);
  const Eigen::VectorXd i_max = rec.record().signal("dcm_i_max"), b = rec.record().signal("dcm_b_hat"), y = rec.record().signal("y_dcm");
  const DcmCalibration& c = *o.dcm;
  const double a = -std::expm1(-2 * M_PI * 300 * 2 / p.switching_frequency);
  double filtered = 0, worst = 0;
  int updates = 0;
  for (Eigen::Index k = 1; k < i_max.size(); ++k) {
    if (i_max(k) == i_max(k - 1)) continue;
    filtered += a * ((i_max(k) - (c.k2 * b(k) * b(k) + c.k1 * b(k) + c.k0)) / c.k_dcm - filtered);
    worst = std::max(worst, std::abs(filtered - y(k)));
    ++updates;
  }
  EXPECT_NEAR(updates, 0.02 * p.switching_frequency / 2, 2);  // one measurement every second period
  EXPECT_LT(worst, 1e-12);  // metres: the same arithmetic in another order
  // Off (the default), ŷ is (2.7) itself, bit for bit as before the switch existed.
  EXPECT_EQ(load_system("self_sensing").dcm_bandwidth, 0.0);
}

// Figures 3.6/3.7: a reference sweep of 100 µm from 5 to 600 Hz (DESIGN.md's example) drives the sensed
// AMB through a drifting bias (the mean position walks away from the gravity sag) into delevitation at a
// few hundred hertz, while the same amplitude at low frequency is tolerated.
TEST(AmbSimulator, HighFrequencySweepDriftsTheBiasAndDelevitates) {
  const SystemParameters p = load_system("sensed");
  SimulationOptions o;
  o.duration = 2.0;
  o.output_rate_hz = 10000;
  o.injection = signals::stepped_sweep({.amplitude = 100e-6, .f0_hz = 5, .f1_hz = 600, .timing = {2.0, 10000.0},
                                        .max_step_hz = (600 - 5) / 200.0})
                    .values;
  o.injection_rate_hz = 10000;
  TimeSeriesSink rec;
  const SimulationSummary s = simulate(p, o, rec);
  ASSERT_FALSE(s.levitated);
  const double f_at_delevitation = 5 + (600 - 5) * s.delevitation_time / 2.0;
  EXPECT_GT(f_at_delevitation, 250.0) << "delevitated at " << s.delevitation_time << " s";
  const Eigen::VectorXd y = rec.record().signal("y");
  const double early_mean = y.segment(1000, 1000).mean();  // 0.1–0.2 s, ≈ 50 Hz
  double lowest_mean = 0;
  for (Eigen::Index k = 0; k + 1000 < y.size() - 500; k += 1000) lowest_mean = std::min(lowest_mean, y.segment(k, 1000).mean());
  EXPECT_LT(lowest_mean, early_mean - 20e-6) << "bias drift from " << early_mean << " to " << lowest_mean;
}

// Effects the nominal sets do not declare, each against a closed form.
namespace {
SystemParameters pid_with_sensors(std::map<std::string, std::string> extra = {}) {
  std::map<std::string, std::string> o = {{"dcm_self_sensing", "false"}, {"cross_coupling", "false"},
                                          {"iron_reluctance", "false"}, {"eddy_currents", "false"}};
  for (auto& [k, v] : extra) o[k] = v;
  return load_system("self_sensing", o);
}
SimulationOptions run_for(double duration) {
  SimulationOptions o;
  o.duration = duration;
  o.output_rate_hz = 10000;
  return o;
}
}  // namespace

TEST(AmbEffects, SensorOffsetAndGainErrorShiftThePidEquilibrium) {
  // Integral action nulls the reading: (1 + g)·y + offset = 0 ⇒ y = −offset/(1 + g).
  const SystemParameters p = pid_with_sensors({{"sensor_offset", "20e-6"}, {"sensor_gain_error", "0.05"}});
  const TimeSeriesSink rec = run(p, run_for(0.3));
  EXPECT_NEAR(tail_mean(rec.record().signal("y"), 300), -20e-6 / 1.05, 0.5e-6);
  EXPECT_NEAR(tail_mean(rec.record().signal("x"), 300), -20e-6 / 1.05, 0.5e-6);
}

TEST(AmbEffects, MisalignmentNeedsTheCurrentThatBalancesTheOffsetGaps) {
  // Rotor held at the sensor origin, stator's magnetic centre 30 µm off in x: the force law balances
  // when (i0 + u)/(g0 − c·m) = (i0 − u)/(g0 + c·m), i.e. u_x = −i0 c m / g0 exactly.
  const SystemParameters p = pid_with_sensors({{"misalignment_x", "30e-6"}});
  const TimeSeriesSink rec = run(p, run_for(0.3));
  const double expected = -p.bias_current * std::cos(M_PI / 8) * 30e-6 / p.nominal_air_gap();
  EXPECT_NEAR(tail_mean(rec.record().signal("u_x"), 300), expected, 0.01 * std::abs(expected));
  EXPECT_NEAR(tail_mean(rec.record().signal("x"), 300), 0.0, 0.2e-6);
}

TEST(AmbEffects, ImbalanceOrbitFollowsTheClosedLoopCompliance) {
  // |x| = F / |k_i k_p − k_s − m ω² + j k_i k_d ω| for the PD loop (digital delays neglected).
  const SystemParameters p = load_system("sensed", {{"cross_coupling", "false"}, {"iron_reluctance", "false"},
                                                    {"imbalance_force", "5"}, {"rotation_speed", "50"}});
  const TimeSeriesSink rec = run(p, run_for(0.4));
  const Eigen::VectorXd x = rec.record().signal("x").tail(1000);
  const double radius = 0.5 * (x.maxCoeff() - x.minCoeff());
  const double N = p.turns_per_magnet(), A = p.pole_width * p.axial_length, g0 = p.nominal_air_gap(), c = std::cos(M_PI / 8);
  const double k = kMu0 * N * N * A * c / 4, ki = 4 * k * p.bias_current / (g0 * g0),
               ks = 4 * k * p.bias_current * p.bias_current * c / std::pow(g0, 3), w = 2 * M_PI * 50;
  const double expected = 5.0 / std::abs(std::complex<double>(ki * p.kp - ks - p.mass * w * w, ki * p.kd * w));
  EXPECT_NEAR(radius, expected, 0.15 * expected);
}

TEST(AmbEffects, SensorDelayBeyondThePhaseMarginDelevitates) {
  // The PD loop crosses over near 110 Hz with ≈ 50° of phase margin, which a delay of ≈ 1.2 ms consumes.
  SimulationOptions o = run_for(0.3);
  TimeSeriesSink a, b;
  EXPECT_TRUE(simulate(load_system("sensed", {{"sensor_delay", "0.3e-3"}}), o, a).levitated);
  EXPECT_FALSE(simulate(load_system("sensed", {{"sensor_delay", "2e-3"}}), o, b).levitated);
}

TEST(AmbEffects, DeadTimeIsCompensatedByALongerDuty) {
  // Centre-aligned PWM loses t_d of +V per period for positive current; the PI loop restores the mean
  // voltage with Δd = t_d / T.
  const SimulationOptions o = run_for(0.15);
  const TimeSeriesSink a = run(load_system("sensed"), o);
  const TimeSeriesSink b = run(load_system("sensed", {{"amplifier_dead_time", "1e-6"}}), o);
  const double dd = tail_mean(b.record().signal("duty1"), 500) - tail_mean(a.record().signal("duty1"), 500);
  EXPECT_NEAR(dd, 1e-6 * 20000, 0.1 * 0.02);
}

TEST(AmbEffects, OvercurrentComparatorEndsThePulseAtTheLimit) {
  // A cycle-by-cycle comparator: root finding puts each event where the coil current equals the limit, so
  // the current never exceeds it (checked at 1 MHz), whereas without the limit the PI loop drives coil 1
  // past 4.3 A (bias 3 A + a 1.5 A step at the controller output, before the position loop answers).
  SimulationOptions o;
  o.duration = 0.02;
  o.output_rate_hz = 1e6;
  o.point = InjectionPoint::ControllerOutput;
  o.injection = Eigen::MatrixXd::Constant(1, 1, 1.5);
  o.injection_rate_hz = 1.0 / o.duration;
  o.signals = {"i1", "duty1"};
  const TimeSeriesSink free = run(load_system("sensed"), o);
  TimeSeriesSink limited;
  const SimulationSummary s = simulate(load_system("sensed", {{"amplifier_current_limit", "4.0"}}), o, limited);
  EXPECT_GT(free.record().signal("i1").maxCoeff(), 4.3);
  EXPECT_LT(limited.record().signal("i1").maxCoeff(), 4.0 + 1e-6);
  EXPECT_GT(limited.record().signal("i1").maxCoeff(), 4.0 - 1e-3);  // it does reach the limit
  EXPECT_GT(s.comparator_events, 10);  // during the transient; then the position loop takes the step back
  EXPECT_THROW(load_system("sensed", {{"amplifier_current_limit", "2.0"}}), InvalidInput);  // below the bias
  EXPECT_THROW(load_system("sensed", {{"amplifier_current_limit", "-1"}}), InvalidInput);
}

// With eddy currents the coil current jumps at every edge (the eddy branch's share of the voltage step),
// which the comparators' root functions must not see at a step's end: a turn-off edge would pull a current
// that passed the limit back below it. Second method: steps 50 times shorter (0.5 µs, many steps per
// pulse) find the same events, and the motion agrees; a 1.2 A, 100 Hz sine at the controller output trips
// the comparator in about half of the periods.
TEST(AmbEffects, ComparatorEventsWithEddyCurrentsDoNotDependOnTheStep) {
  const SystemParameters p = load_system("sensed", {{"eddy_currents", "true"}, {"amplifier_current_limit", "4.0"}});
  SimulationOptions o;
  o.duration = 0.02;
  o.output_rate_hz = 1e6;
  o.point = InjectionPoint::ControllerOutput;
  o.injection_rate_hz = 10000;
  o.injection = (2 * M_PI * 100 / o.injection_rate_hz * Eigen::VectorXd::LinSpaced(200, 0, 199)).array().sin() * 1.2;
  o.signals = {"y", "i1"};
  TimeSeriesSink coarse, fine;
  const SimulationSummary a = simulate(p, o, coarse);
  o.fixed_step = 0.5e-6;
  const SimulationSummary b = simulate(p, o, fine);
  EXPECT_GT(a.comparator_events, 100);
  EXPECT_EQ(a.comparator_events, b.comparator_events);
  EXPECT_LT((coarse.record().signal("y") - fine.record().signal("y")).cwiseAbs().maxCoeff(), 1e-9);  // m (range ≈ 180 µm)
  EXPECT_LT(coarse.record().signal("i1").maxCoeff(), 4.0 + 1e-6);
}

TEST(AmbEffects, SensorNoiseIsSeeded) {
  const SystemParameters p = load_system("sensed", {{"sensor_noise", "1e-6"}});
  SimulationOptions o = run_for(0.01);
  const TimeSeriesSink a = run(p, o), b = run(p, o);
  o.seed = 2;
  const TimeSeriesSink c = run(p, o);
  EXPECT_EQ(a.record().values, b.record().values);
  EXPECT_NE(a.record().values, c.record().values);
}

TEST(AmbSimulator, SaturatingIronLevitatesAndBarelyChangesTheSensedResponse) {
  // Section 3.2.1: saturation hardly matters for a sensed AMB in typical operation (bias ≈ 0.29 T ≪ 1.2 T).
  SimulationOptions o = run_for(0.02);
  const TimeSeriesSink lin = run(load_system("sensed"), o);
  TimeSeriesSink sat;
  const SimulationSummary s = simulate(load_system("sensed", {{"saturation", "true"}}), o, sat);
  EXPECT_TRUE(s.levitated);
  const double diff = (lin.record().signal("y") - sat.record().signal("y")).cwiseAbs().maxCoeff();
  EXPECT_LT(diff, 0.01 * lin.record().signal("y").cwiseAbs().maxCoeff());
}

TEST(AmbSimulator, SaturatedExpansionAgreesWithIteratingTheNetwork) {
  // Second method: the same run with the saturated network iterated at every evaluation. Partly saturated
  // iron (B_sat 0.45 T), eddy currents, hysteresis, a 20 µm multisine on the reference.
  const SystemParameters p = load_system("sensed", {{"saturation", "true"}, {"saturation_flux_density", "0.45"},
                                                    {"eddy_currents", "true"}, {"hysteresis", "true"}});
  SimulationOptions o;
  o.duration = 0.03;
  o.output_rate_hz = 100000;
  o.injection = signals_multisine_20um(o.duration);
  o.injection_rate_hz = 10000;
  o.signals = {"y", "i1", "force_y"};
  TimeSeriesSink expanded, iterated;
  const SimulationSummary s = simulate(p, o, expanded);
  o.plant.network_refresh_distance = 0;
  simulate(p, o, iterated);
  const double dy = (expanded.record().signal("y") - iterated.record().signal("y")).cwiseAbs().maxCoeff();
  const double di = (expanded.record().signal("i1") - iterated.record().signal("i1")).cwiseAbs().maxCoeff();
  const double df = (expanded.record().signal("force_y") - iterated.record().signal("force_y")).cwiseAbs().maxCoeff();
  std::cout << "expanded vs iterated: |dy| " << dy << " m, |di1| " << di << " A, |dF_y| " << df << " N; "
            << s.network.expansions << " expansion points\n";
  EXPECT_LT(dy, 1e-9);   // m (the rotor moves ≈ 40 µm)
  EXPECT_LT(di, 1e-4);   // A (of ≈ 3 A)
  EXPECT_LT(df, 1e-2);   // N (of ≈ 30 N)
}

TEST(Hysteresis, PlayOperatorGivesALoopOfHalfWidthCoerciveMmf) {
  // Rising flux needs H_c·l more MMF than the hysteresis-free circuit, falling flux H_c·l less (l = the
  // magnet's iron path: two poles, a back-iron and a rotor segment).
  const SystemParameters p = load_system("sensed", {{"hysteresis", "true"}});
  const MagneticPlant plant(p), plain(load_system("sensed"));
  PlantContext c = plant.make_context(), c_plain = plain.make_context();
  const auto& g = plant.network().geometry();
  const double l = 2 * g.pole_length + g.backiron_length + g.rotor_length, N = p.turns_per_magnet();
  PlantState low = plain.state_with_currents(0, 0, Eigen::Vector4d::Constant(2.0));
  PlantState high = plain.state_with_currents(0, 0, Eigen::Vector4d::Constant(4.0));  // ΔB ≫ width
  const Eigen::Vector4d v = Eigen::Vector4d::Zero();
  c.hysteresis = plant.moved_hysteresis(c.hysteresis, fluxes(low), fluxes(high));
  EXPECT_NEAR(plant.outputs(c, high, v).current(0) - plain.outputs(c_plain, high, v).current(0), p.coercive_field * l / N, 1e-9);
  c.hysteresis = plant.moved_hysteresis(c.hysteresis, fluxes(high), fluxes(low));
  EXPECT_NEAR(plant.outputs(c, low, v).current(0) - plain.outputs(c_plain, low, v).current(0), -p.coercive_field * l / N, 1e-9);
  EXPECT_DOUBLE_EQ(c.hysteresis(0), -1.0);
}

TEST(Hysteresis, ChangesTheSensedResponseOnlySlightly) {
  // Figure 3.5: including hysteresis makes little difference to a sensed AMB.
  SimulationOptions o = run_for(0.1);
  o.injection = signals_multisine_20um(o.duration);
  o.injection_rate_hz = 10000;
  const TimeSeriesSink a = run(load_system("sensed"), o);
  const TimeSeriesSink b = run(load_system("sensed", {{"hysteresis", "true"}}), o);
  const Eigen::VectorXd ya = a.record().signal("y"), yb = b.record().signal("y");
  const double diff = (ya - yb).cwiseAbs().maxCoeff(), range = ya.maxCoeff() - ya.minCoeff();
  EXPECT_GT(diff, 1e-9);          // it is there …
  EXPECT_LT(diff, 0.1 * range);   // … but small (a tenth of the motion, H_c = 40 A/m of electrical steel)
}

// The hysteresis memory moves every period and is carried into the next one by ARKODE's last stage, with
// no restart at the period starts. Second method: the same run with steps 50 times shorter, whose 1 MHz
// record of the coil current (Hermite pieces between the steps) must agree to within their interpolation
// error. (Before the memory was carried, a period's first piece could start from the derivative with the
// old memory: 1.0e-6 A off.)
TEST(Hysteresis, MemoryCarriedAcrossPeriodStartsWithoutRestarts) {
  const SystemParameters p = load_system("sensed", {{"hysteresis", "true"}, {"eddy_currents", "true"}});
  SimulationOptions o;
  o.duration = 0.02;
  o.output_rate_hz = 1e6;
  o.injection = signals_multisine_20um(o.duration);
  o.injection_rate_hz = 10000;
  o.signals = {"y", "i1"};
  TimeSeriesSink coarse, fine;
  const SimulationSummary s = simulate(p, o, coarse);
  EXPECT_LE(s.restarts, 1);  // the initial start only, of 400 periods
  o.fixed_step = 0.5e-6;
  simulate(p, o, fine);
  EXPECT_LT((coarse.record().signal("i1") - fine.record().signal("i1")).cwiseAbs().maxCoeff(), 1e-7);  // A (ripple ≈ 0.2 A)
  EXPECT_LT((coarse.record().signal("y") - fine.record().signal("y")).cwiseAbs().maxCoeff(), 1e-11);   // m
}

// Centre-aligned PWM (section 2.1.2): the mean voltage over a period is V(2d − 1), the pulse is centred on
// T/2, and a turn-on delay shortens it by exactly the delay.
TEST(PwmPeriod, CentreAlignedPulsesHaveTheDutysMeanVoltage) {
  const double T = 50e-6, V = 50, t0 = 1e-3;
  const Eigen::Vector4d duty(0.25, 0.5, 0.6, 0.75), delay(0, 0, 1e-6, 0);
  const PwmPeriod pwm = PwmPeriod::centre_aligned(t0, T, V, duty, delay);
  const int n = 100000;
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  for (int k = 0; k < n; ++k) mean += pwm.voltage(t0 + (k + 0.5) * T / n) / n;  // midpoint rule
  for (int m = 0; m < 4; ++m) {
    const double on_time = duty(m) * T - delay(m);
    EXPECT_NEAR(mean(m), V * (2 * on_time / T - 1), 2 * V / n) << m;
  }
  EXPECT_NEAR(0.5 * (pwm.on(0) + pwm.off(0)), t0 + T / 2, 1e-18);
  const auto edges = pwm.sorted_edges();
  EXPECT_TRUE(std::is_sorted(edges.begin(), edges.end()));
  EXPECT_EQ(pwm.voltage(pwm.on(1))(1), V);    // an edge's new level from the edge on
  EXPECT_EQ(pwm.voltage(pwm.off(1))(1), -V);
}

// Cubic Hermite pieces reproduce a cubic exactly (the interpolant's degree), and queries in any order.
TEST(DenseTrajectory, HermitePiecesAreExactForCubics) {
  auto y = [](double t) { return PlantState::Constant(2 * t * t * t - t * t + 3 * t - 1); };
  auto f = [](double t) { return PlantState::Constant(6 * t * t - 2 * t + 3); };
  DenseTrajectory d;
  for (double a : {0.0, 0.4, 0.7}) {
    const double b = a == 0.7 ? 1.0 : (a == 0.0 ? 0.4 : 0.7);
    d.add({a, b, y(a), y(b), f(a), f(b)});
  }
  for (double t : {0.05, 0.39, 0.4, 0.55, 0.99, 0.2})
    EXPECT_NEAR(d.at(t)(0), y(t)(0), 1e-13) << t;
  EXPECT_EQ(d.at(-1.0), y(0.0));  // clamped to the span
}

// The spiral test of section 3.2.1 (figures 3.2–3.4): the sensed AMB's reference moves on an outward spiral
// (1 Hz, 150 µm: with the PD loop's static gain k_i·kp/(k_i·kp − k_s) ≈ 1.27 and the gravity sag the rotor
// reaches ≈ 225 µm of the 250 µm clearance). A least-squares hyperplane (3.2) of the electromagnetic force's
// magnitude against the rotor position, and against the currents of coils 1 and 2, explains most but not all
// of its variance (3.7): the reference reports 96.26 % and 96.59 %. In closed loop the force is m|a + g|, so
// what the plane explains is the motion's centripetal part; the record is at 1 kHz, as the PWM ripple of the
// force (≈ ±0.8 N at 1 MHz) would otherwise swamp the ≈ 0.05 N the spiral changes.
TEST(AmbSimulator, SpiralTestForceIsNearlyAHyperplaneOfPositionAndOfCurrents) {
  const SystemParameters p = load_system("sensed");
  SimulationOptions o;
  o.duration = 2.0;
  o.output_rate_hz = 1000;
  o.axis = InjectionAxis::XY;
  o.injection = signals::spiral({.amplitude = 150e-6, .frequency_hz = 1.0, .timing = {o.duration, 10000.0}}).values;
  o.injection_rate_hz = 10000;
  o.signals = {"x", "y", "force_x", "force_y", "i1", "i2"};
  const TimeSeriesSink r = run(p, o);
  const Eigen::Index skip = r.record().samples() / 10, n = r.record().samples() - skip;  // the first 0.2 s: start-up
  Eigen::MatrixXd force(n, 1), position(n, 2), currents(n, 2);
  force.col(0) = r.record().signal("force_x").tail(n).cwiseAbs2() + r.record().signal("force_y").tail(n).cwiseAbs2();
  force = force.cwiseSqrt();
  position << r.record().signal("x").tail(n), r.record().signal("y").tail(n);
  currents << r.record().signal("i1").tail(n), r.record().signal("i2").tail(n);
  EXPECT_GT(position.rowwise().norm().maxCoeff(), 180e-6);  // a large part of the operating range
  const double by_position = stats::fit_hyperplane(position, force).r_squared;
  const double by_currents = stats::fit_hyperplane(currents, force).r_squared;
  EXPECT_GT(by_position, 0.90);
  EXPECT_LT(by_position, 0.995);
  EXPECT_GT(by_currents, 0.90);
  EXPECT_LT(by_currents, 0.995);
  std::cout << "spiral test: R² of |F| on (x, y) " << by_position << ", on (i1, i2) " << by_currents << "\n";
}
