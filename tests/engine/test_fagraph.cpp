// engine/fagraph: region detection (reference section 3.2.3, steps 2–7) on synthetic traces whose onsets
// are known by construction, the sweep schedule, consistency checking, and short graphs on the simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "amb/system_parameters.hpp"
#include "fagraph/excitation_design.hpp"
#include "fagraph/excitation_evaluation.hpp"
#include "fagraph/frequency_amplitude_graph.hpp"
#include "fagraph/graph_json.hpp"
#include "fagraph/two_tone_test.hpp"
#include "invalid_input.hpp"

using namespace ambstudio;
using namespace ambstudio::fagraph;
using ambstudio::testing::invalid_input_message;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRate = 10000;  // Hz, the graph's recording rate

// A trace of `seconds` at kRate with y = f(t), the instantaneous frequency `frequency(t)`, radial = |y|.
template <class Y, class F>
RegionTrace synthetic(double seconds, Y y, F frequency) {
  RegionTrace tr;
  for (int i = 0; i < int(seconds * kRate); ++i) {
    const double t = i / kRate;
    tr.time_s.push_back(t);
    tr.y_m.push_back(y(t));
    tr.radial_m.push_back(std::abs(y(t)));
    tr.frequency_hz.push_back(frequency(t));
  }
  return tr;
}

double constant_50(double) { return 50.0; }

}  // namespace

// Reference: a bias that starts to move at t0 = 0.5 s (1e-4 m/s, i.e. 2e-6 m per 20 ms period, far above
// ζ) under a 50 µm, 50 Hz sine; before t0 the period means are the bias exactly. B must start in the
// period containing t0 (tolerance one period, 20 ms); no C, no D.
TEST(RegionDetection, BiasRampStartsRegionB) {
  const double t0 = 0.5;
  const RegionTrace tr = synthetic(
      1.0, [&](double t) { return -40e-6 + 50e-6 * std::sin(2 * kPi * 50 * t) + (t > t0 ? 1e-4 * (t - t0) : 0.0); },
      constant_50);
  const RegionOnsets r = detect_regions(tr);
  ASSERT_TRUE(r.t_ab_s);
  EXPECT_NEAR(*r.t_ab_s, t0, 0.02);
  EXPECT_EQ(*r.f_ab_hz, 50.0);
  EXPECT_FALSE(r.t_bc_s);
  EXPECT_FALSE(r.t_d_s);
}

// Reference: the oscillation's period jumps from 20 ms (50 Hz) to 100 ms (10 Hz) at t0 = 0.6 s, a whole
// number of periods in (phase continuous). C starts at the falling crossing that begins the first long
// period, the last one before t0 (at phase π, half an old period before it): tolerance one old period.
TEST(RegionDetection, PeriodJumpStartsRegionC) {
  const double t0 = 0.6;
  const RegionTrace tr = synthetic(
      1.5,
      [&](double t) { return 30e-6 * std::sin(t < t0 ? 2 * kPi * 50 * t : 2 * kPi * 50 * t0 + 2 * kPi * 10 * (t - t0)); },
      [](double t) { return 100 + 10 * t; });
  const RegionOnsets r = detect_regions(tr);
  ASSERT_TRUE(r.t_bc_s);
  EXPECT_LE(*r.t_bc_s, t0);
  EXPECT_GE(*r.t_bc_s, t0 - 0.02);
  EXPECT_NEAR(*r.f_bc_hz, 100 + 10 * *r.t_bc_s, 10 / kRate + 1e-9);
  EXPECT_NEAR(r.largest_period_ratio, 3.0, 0.01);  // 60 ms (half a 50 Hz and half a 10 Hz period) over 20 ms
}

// Reference: the radial position ramps through the 250 µm clearance at a known instant (t = 0.75 s) with
// no simulator contact time given: D at the first sample at or beyond it (tolerance one sample), and the
// analysis of B and C stops there.
TEST(RegionDetection, DelevitationStartsRegionD) {
  RegionTrace tr = synthetic(1.0, [](double t) { return 20e-6 * std::sin(2 * kPi * 50 * t); }, constant_50);
  for (std::size_t i = 0; i < tr.time_s.size(); ++i) tr.radial_m[i] = 250e-6 * tr.time_s[i] / 0.75;
  const RegionOnsets r = detect_regions(tr);
  ASSERT_TRUE(r.t_d_s);
  EXPECT_NEAR(*r.t_d_s, 0.75, 1 / kRate);
  EXPECT_EQ(r.end_frequency_hz, 50.0);
  // The simulator's contact instant, when given, is used as it is.
  tr.delevitation_time_s = 0.6123;
  EXPECT_EQ(*detect_regions(tr).t_d_s, 0.6123);
}

// Reference: an LTI system (first-order low-pass, corner 80 Hz, exact discretisation) driven by the
// graph's own sweep at 100 µm from 5 to 300 Hz: its response is bias + filtered sine, so no region B, C or
// D may be found; the largest gradient change stays an order of magnitude below ζ.
TEST(RegionDetection, LinearFilterOfTheSweepShowsNoRegion) {
  SweepOptions so;
  so.f_max_hz = 300;
  const SweepSchedule schedule(so);
  const signals::Excitation e = schedule.excitation(100e-6);
  const double a = std::exp(-2 * kPi * 80 / so.sample_rate_hz);
  RegionTrace tr;
  double y = 0;
  for (Eigen::Index i = 0; i < e.values.rows(); ++i) {
    y = a * y + (1 - a) * e.values(i, 0);
    const double t = double(i) / so.sample_rate_hz;
    tr.time_s.push_back(t);
    tr.y_m.push_back(-30e-6 + y);
    tr.frequency_hz.push_back(schedule.frequency_at(t));
  }
  RegionDetectionOptions o;
  o.analysis_start_s = schedule.analysis_start_s();
  const RegionOnsets r = detect_regions(tr, o);
  EXPECT_FALSE(r.t_ab_s) << "B at " << *r.f_ab_hz << " Hz";
  EXPECT_FALSE(r.t_bc_s);
  EXPECT_FALSE(r.t_d_s);
  EXPECT_LT(r.largest_gradient_change_m, 0.1 * o.zeta_m);
  EXPECT_GT(r.periods, 100);
}

TEST(RegionDetection, RefusesBadTraces) {
  RegionTrace tr = synthetic(0.1, [](double t) { return std::sin(t); }, constant_50);
  tr.frequency_hz.pop_back();
  EXPECT_NE(invalid_input_message([&] { detect_regions(tr); }).find("trace.frequency_hz"), std::string::npos);
  tr = synthetic(0.1, [](double t) { return std::sin(t); }, constant_50);
  tr.y_m[3] = NAN;
  EXPECT_NE(invalid_input_message([&] { detect_regions(tr); }).find("trace.y_m"), std::string::npos);
  tr.y_m[3] = 0;
  RegionDetectionOptions o;
  o.zeta_m = -1;
  EXPECT_NE(invalid_input_message([&] { detect_regions(tr, o); }).find("zeta"), std::string::npos);
}

// Reference: the construction of SweepSchedule — every step one whole period, increments bounded, and a
// sweep to a lower f_max is a prefix of the longer one, sample for sample (step 7).
TEST(SweepSchedule, TruncationIsAPrefix) {
  SweepOptions so;
  so.f_max_hz = 200;
  const SweepSchedule full(so);
  const auto& f = full.step_frequencies_hz();
  for (std::size_t k = 1; k < f.size(); ++k) {
    EXPECT_LE(f[k] - f[k - 1], so.step_hz);
    EXPECT_NEAR(full.step_start_s(k + 1) - full.step_start_s(k), 1 / f[k], 1e-12);
  }
  const SweepSchedule part = full.truncated(f[f.size() / 2]);
  EXPECT_EQ(part.step_frequencies_hz().back(), f[f.size() / 2]);
  const Eigen::VectorXd a = full.excitation(1e-5).values.col(0), b = part.excitation(1e-5).values.col(0);
  ASSERT_LT(b.size(), a.size());
  EXPECT_EQ(b, a.head(b.size()));
  EXPECT_NE(invalid_input_message([&] { SweepSchedule({.f_max_hz = 0}); }).find("fmax"), std::string::npos);
  EXPECT_NE(invalid_input_message([&] { SweepSchedule({.f_min_hz = NAN}); }).find("fmin"), std::string::npos);
}

// Reference: hand-made rows, one failure of each kind.
TEST(Consistency, ReportsOrderAndMonotonicityFailures) {
  std::vector<BoundaryRow> rows = {{1e-5, 100.0, 200.0, 300.0, 300}, {2e-5, 90.0, 80.0, 250.0, 250},
                                   {3e-5, 95.0, 70.0, std::nullopt, 400}};
  const Consistency c = check_consistency(rows, {.tolerance_hz = 2});
  EXPECT_FALSE(c.consistent);
  ASSERT_EQ(c.issues.size(), 4u);
  // row 1: f_ab 90 above f_bc 80 by 10 Hz
  EXPECT_EQ(c.issues[0].kind, ConsistencyIssue::Kind::Order);
  EXPECT_EQ(c.issues[0].row, 1);
  EXPECT_DOUBLE_EQ(c.issues[0].excess_hz, 10);
  // row 2: f_ab 95 above f_bc 70 (order; f_bc 70 with f_d not reached is no order failure), f_ab 95 above
  // 90 at row 1 (monotonic), f_d not reached below 400 Hz though 250 Hz at row 1 (monotonic, ≥ 150 Hz)
  EXPECT_EQ(c.issues[1].row, 2);
  EXPECT_EQ(c.issues[2].kind, ConsistencyIssue::Kind::Monotonic);
  EXPECT_DOUBLE_EQ(c.issues[2].excess_hz, 5);
  EXPECT_EQ(c.issues[2].other_row, 1);
  EXPECT_EQ(c.issues[3].boundary, Boundary::D);
  EXPECT_TRUE(c.issues[3].at_least);
  EXPECT_DOUBLE_EQ(c.issues[3].excess_hz, 150);
  EXPECT_TRUE(check_consistency({{1e-5, 100.0, 200.0, 300.0, 300}, {2e-5, 101.0, 150.0, 290.0, 290}}, {.tolerance_hz = 2})
                  .consistent);
}

namespace {

GraphOptions short_graph(std::vector<double> amplitudes) {
  GraphOptions o;
  o.amplitudes = std::move(amplitudes);
  o.sweep.f_min_hz = 20;
  o.sweep.f_max_hz = 320;
  o.sweep.step_hz = 4;
  o.wave_size = 3;
  return o;
}

}  // namespace

// On the simulator (sensed bearing, point 1, y), a short sweep from 20 to 320 Hz at 4 Hz per period:
// each row's boundaries are ordered, and a larger amplitude has no higher boundary (tolerance: one step,
// the schedule's resolution; a boundary not reached counts as above the row's end frequency). Reference:
// the two criteria of section 3.2.3. The larger amplitudes must leave region A within the sweep.
TEST(FrequencyAmplitudeGraph, SensedBearingIsOrderedAndMonotonic) {
  jobs::ThreadPool pool(2);
  std::vector<std::size_t> reported;
  GraphOptions o = short_graph({150e-6, 50e-6, 100e-6});
  o.on_row = [&](std::size_t i, const GraphRow&) { reported.push_back(i); };
  const FrequencyAmplitudeGraph g = compute_graph(amb::load_system("sensed"), o, pool);
  ASSERT_EQ(g.rows.size(), 3u);
  EXPECT_EQ(g.rows[0].amplitude, 50e-6);
  EXPECT_EQ(reported.size(), 3u);
  for (const ConsistencyIssue& i : g.consistency.issues) ADD_FAILURE() << i.message;
  EXPECT_TRUE(g.rows[2].f_ab_hz);
  EXPECT_TRUE(g.rows[2].f_bc_hz || g.rows[2].f_d_hz);
  const nlohmann::json j = graph_to_json(g);
  EXPECT_EQ(j.at("format"), kGraphFormat);
  EXPECT_EQ(graph_rows_from_json(j, "graph").rows.size(), 3u);
}

// Reference: DESIGN.md "same inputs and seed → same bits, whatever the thread count".
TEST(FrequencyAmplitudeGraph, SameResultOnOneAndTwoThreads) {
  GraphOptions o = short_graph({60e-6, 120e-6});
  o.sweep.f_max_hz = 150;
  jobs::ThreadPool one(1), two(2);
  const auto a = compute_graph(amb::load_system("sensed"), o, one);
  const auto b = compute_graph(amb::load_system("sensed"), o, two);
  nlohmann::json ja = graph_to_json(a), jb = graph_to_json(b);
  for (auto* j : {&ja, &jb}) j->erase("wall_s");
  EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(FrequencyAmplitudeGraph, RefusesBadOptionsNamingTheField) {
  jobs::ThreadPool pool(1);
  const amb::SystemParameters p = amb::load_system("sensed");
  const auto message = [&](GraphOptions o) { return invalid_input_message([&] { compute_graph(p, o, pool); }); };
  EXPECT_NE(message(short_graph({})).find("amplitudes"), std::string::npos);
  EXPECT_NE(message(short_graph({1e-5, -1e-5})).find("amplitudes[1]"), std::string::npos);
  EXPECT_NE(message(short_graph({0.0})).find("amplitudes[0]"), std::string::npos);
  EXPECT_NE(message(short_graph({NAN})).find("amplitudes[0]"), std::string::npos);
  GraphOptions o = short_graph({1e-5});
  o.sweep.f_max_hz = 0;
  EXPECT_NE(message(o).find("fmax"), std::string::npos);
  o = short_graph({1e-5});
  o.detection.zeta_m = NAN;
  EXPECT_NE(message(o).find("zeta"), std::string::npos);
  EXPECT_NE(invalid_input_message([] { amb::load_system("no_such_system"); }).find("no_such_system"), std::string::npos);
}

// Reference: excitations whose spectra are known by construction (signals: a multisine's lines lie in its
// band; a sine's power sits at its frequency), against a hand-made graph row.
TEST(ExcitationEvaluation, SharesFollowTheSpectrum) {
  const std::vector<BoundaryRow> rows = {{50e-6, 50.0, 150.0, 300.0, 300}, {100e-6, 40.0, 120.0, std::nullopt, 200}};
  signals::MultisineOptions m;
  m.amplitude = 40e-6;
  m.f0_hz = 5;
  m.f1_hz = 40;
  const ExcitationEvaluation in_a = evaluate_excitation(rows, signals::multisine(m));
  EXPECT_EQ(in_a.row.amplitude, 50e-6);  // the smallest amplitude at or above the multisine's peak
  EXPECT_NEAR(in_a.share_a, 1.0, 1e-9);
  signals::ChirpOptions c;
  c.amplitude = 80e-6;
  c.f0_hz = 130;
  c.f1_hz = 190;
  const ExcitationEvaluation in_c = evaluate_excitation(rows, signals::chirp(c));
  EXPECT_EQ(in_c.row.amplitude, 100e-6);
  EXPECT_GT(in_c.share_c, 0.95);  // 130–190 Hz lies in [f_bc, end) of the 100 µm row
  c.f0_hz = 250;
  c.f1_hz = 400;
  EXPECT_GT(evaluate_excitation(rows, signals::chirp(c)).share_unknown, 0.95);  // above that row's sweep
  c.amplitude = 200e-6;
  EXPECT_NE(invalid_input_message([&] { evaluate_excitation(rows, signals::chirp(c)); }).find("excitation"),
            std::string::npos);
  const AmplitudeSpectrum s = amplitude_spectrum(signals::multisine(m));
  EXPECT_NEAR(s.frequency_hz[1], 1.0, 1e-12);  // 1 s at 10 kHz: 1 Hz bins
}

// Reference: the construction of design_excitation on a hand-made graph — the multisine's lines lie in
// [5 Hz, f_ab) of the row at or above its amplitude, so all its power is in region A.
TEST(ExcitationDesign, MultisineStaysBelowTheRowsAB) {
  const std::vector<BoundaryRow> rows = {{50e-6, 46.5, 150.0, 300.0, 300}, {100e-6, 30.0, 120.0, std::nullopt, 200}};
  const ExcitationDesign d = design_excitation(rows, {.amplitude = 40e-6});
  EXPECT_EQ(d.row.amplitude, 50e-6);
  EXPECT_EQ(d.band_low_hz, 5.0);
  EXPECT_EQ(d.band_high_hz, 46.5);
  EXPECT_EQ(d.multisine.excitation.frequencies_hz.front(), 5.0);
  EXPECT_EQ(d.multisine.excitation.frequencies_hz.back(), 46.0);
  EXPECT_NEAR(d.multisine.evaluation.share_a, 1.0, 1e-9);
  EXPECT_NEAR(d.multisine.excitation.values.cwiseAbs().maxCoeff(), 40e-6, 1e-12);
  EXPECT_GT(d.multisine.excitation.crest_factor, 1.0);
  EXPECT_GT(d.rectangular.evaluation.share_a, 0.9);  // 5 Hz square: 1/k² harmonics, ~97 % below 46.5 Hz
  EXPECT_NE(invalid_input_message([&] { design_excitation(rows, {.amplitude = 2e-4}); }).find("amplitude"),
            std::string::npos);
  EXPECT_NE(invalid_input_message([&] { design_excitation(rows, {.amplitude = 4e-5, .f_min_hz = 50}); }).find("f_min"),
            std::string::npos);
}

// Reference: figure 5.4 and section 5.1.1 — a sensed bearing answers two tones in region A (30 and 50 Hz at
// 30 µm each, below f_ab ≈ 130–250 Hz of the 20–60 µm rows measured by this module) at the tones only, and
// in region B (80 and 100 Hz at 60 µm each, above f_ab ≈ 45 Hz at 100–120 µm, the sum's peak) with
// visible products. Tolerances: < 0.1 % of the response's power off the tones inside A, ten times more
// beyond it.
TEST(TwoToneTest, ProductsAppearOnlyBeyondRegionA) {
  const amb::SystemParameters p = amb::load_system("sensed");
  const TwoToneResult inside = two_tone_test(p, {.tone_amplitude = 30e-6, .f1_hz = 30, .f2_hz = 50, .record_s = 0.5});
  const TwoToneResult beyond = two_tone_test(p, {.tone_amplitude = 60e-6, .f1_hz = 80, .f2_hz = 100, .record_s = 0.5});
  EXPECT_LT(inside.nonlinear_fraction, 1e-3);
  EXPECT_GT(beyond.nonlinear_fraction, 10 * inside.nonlinear_fraction);
  EXPECT_FALSE(inside.lines.empty());
  EXPECT_NE(invalid_input_message([&] { two_tone_test(p, {.tone_amplitude = 1e-5, .f1_hz = 30.5, .f2_hz = 50}); })
                .find("record"),
            std::string::npos);
}
