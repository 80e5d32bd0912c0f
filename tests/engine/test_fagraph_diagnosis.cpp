// Issue 14: "the design helper's signal gives an identification data set that the run test accepts as
// stationary" — fagraph::design_excitation's multisine injected at point 2 of the self-sensing bearing
// (engine/amb), the record diagnosed by ident::diagnose's run test (section 3.1.2).
#include <gtest/gtest.h>

#include "amb/simulator.hpp"
#include "amb/system_parameters.hpp"
#include "fagraph/excitation_design.hpp"
#include "ident/data_diagnosis.hpp"
#include "signals/excitation.hpp"

namespace ambstudio::fagraph {
namespace {

// The self-sensing bearing simulated with `so`, and the diagnosis of [u_y, y] over samples [skip, skip + n).
ident::DataDiagnosis diagnose_point_2(const amb::SimulationOptions& so, Eigen::Index skip, Eigen::Index n, int segments) {
  amb::TimeSeriesSink sink;
  const amb::SimulationSummary summary = amb::simulate(amb::load_system("self_sensing"), so, sink);
  EXPECT_TRUE(summary.levitated);
  const io::TimeSeries& r = sink.record();
  EXPECT_GE(r.samples(), skip + n);
  const ident::IdentificationData data{r.columns({"u_y"}).middleRows(skip, n), r.columns({"y"}).middleRows(skip, n),
                                       1 / so.output_rate_hz, {"u_y"}, {"y"}};
  ident::DiagnosisOptions o;
  o.run_test.segments = segments;
  return ident::diagnose(data, std::nullopt, o);
}

// Reference: this module's measured self-sensing graph at point 2 (README: region A up to 0.70 A, f_ab 50 Hz
// at 1.03 A, 30 Hz at 1.5 A) as rows, and the run test's premise (section 3.1.2) that segments much longer
// than the process's fundamental period see a stationary process (20 segments of 0.4 s, twice the period of
// the multisine's lowest line, 2000 samples each), and a chirp over the same band as a non-stationary contrast.
TEST(DesignedExcitation, GivesARecordTheRunTestAcceptsAsStationary) {
  const std::vector<BoundaryRow> rows = {{0.7, std::nullopt, std::nullopt, std::nullopt, 600},
                                         {1.03, 50.0, std::nullopt, std::nullopt, 600},
                                         {1.5, 30.0, std::nullopt, std::nullopt, 600}};
  const double rate = 5000, record_s = 8, settle = 0.2;
  const int segments = 20;
  // One period of the multisine is the record (line spacing 1/8 Hz): each 0.4 s segment, two periods of its
  // lowest line, sees another mix of the random phases.
  const ExcitationDesign d =
      design_excitation(rows, {.amplitude = 0.8, .f_min_hz = 5, .duration_s = record_s, .rate_hz = rate, .seed = 3});
  EXPECT_EQ(d.band_high_hz, 50.0);
  EXPECT_NEAR(d.multisine.evaluation.share_a, 1.0, 1e-9);
  const Eigen::VectorXd& period = d.multisine.excitation.values;
  const Eigen::Index n = Eigen::Index(std::llround(record_s * rate)), skip = Eigen::Index(std::llround(settle * rate));
  ASSERT_EQ(period.size(), n);
  amb::SimulationOptions so;
  so.duration = settle + record_s;
  so.output_rate_hz = rate;
  so.signals = {"u_y", "y"};
  so.point = amb::InjectionPoint::ControllerOutput;
  so.axis = amb::InjectionAxis::Y;
  so.injection.resize(skip + n, 1);
  so.injection << period.tail(skip), period;  // the periodic continuation settles the loop first
  so.injection_rate_hz = rate;
  const ident::DataDiagnosis designed = diagnose_point_2(so, skip, n, segments);
  for (const ident::SignalStationarity& s : designed.signals) {
    EXPECT_EQ(s.test.verdict, stats::StationarityVerdict::Stationary) << s.name << ": " << s.test.votes_stationary << " of 4";
  }
  EXPECT_TRUE(designed.signals_stationary);
  EXPECT_TRUE(designed.gain_steady);
  EXPECT_TRUE(designed.stationary);
  // Closed-loop current-to-position data: the plant fitted to it is unstable, so R² and γ are not measured.
  EXPECT_FALSE(designed.linearity.measured);

  // Contrast: a chirp of the same amplitude over the same band is no stationary excitation (its frequency, and
  // with it the response's spread, moves through the record): the run test rejects it.
  so.injection = signals::chirp({.amplitude = 0.8, .f0_hz = 5, .f1_hz = 45,
                                 .timing = {.duration = settle + record_s, .rate_hz = rate}})
                     .values;
  const ident::DataDiagnosis swept = diagnose_point_2(so, skip, n, segments);
  EXPECT_FALSE(swept.signals_stationary);
  EXPECT_FALSE(swept.stationary);
}

}  // namespace
}  // namespace ambstudio::fagraph
