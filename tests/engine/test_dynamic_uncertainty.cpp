// Dynamic uncertainty in a subsystem of the identified AMB loop (engine/pipeline/dynamic_uncertainty.hpp,
// reference sections 4.4.2, 5.3), its augmented model (augmented_sweep.hpp, sections 4.4.4, 4.5) and the
// position-information check of the amplifier model (position_information.hpp, figure 3.15): each test names
// its independent reference.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "invalid_input.hpp"
#include "lti/analysis.hpp"
#include "lti/frequency_response.hpp"
#include "lti/interconnect.hpp"
#include "mu/block_structure.hpp"
#include "mu/upper_bound.hpp"
#include "pipeline/augmented_sweep.hpp"
#include "pipeline/dynamic_uncertainty.hpp"
#include "pipeline/position_information.hpp"
#include "pipeline/subsystem_identification.hpp"

using namespace ambstudio;
using namespace ambstudio::pipeline;
using ambstudio::testing::invalid_input_message;
using cd = std::complex<double>;

namespace {

constexpr double kTs = 1e-4;

// W(s) = k (s + a)/(s + b), a first-order weight given directly (not fitted).
uncertainty::WeightFit lead_lag(double k, double a, double b) {
  uncertainty::WeightFit w;
  w.weight.zeros = {cd(-a, 0)}, w.weight.poles = {cd(-b, 0)}, w.weight.gain = k;
  w.order_num = 1, w.order_den = 1;
  return w;
}

cd lead_lag_at(double k, double a, double b, double omega) { return k * (cd(0, omega) + a) / (cd(0, omega) + b); }

}  // namespace

// Each model of table 4.1 with Δ = 1, (4.12)–(4.17), builds G from Ḡ and W; mismatch_magnitude must give |W|
// back (the model equations are the reference; the inversions (4.18), (4.21), (4.24)–(4.27) are under test).
TEST(MismatchModels, EachRecoversTheWeightFromItsOwnModelEquation) {
  const Eigen::VectorXcd Gn = (Eigen::VectorXcd(3) << cd(2, -1), cd(-0.3, 0.8), cd(5e-4, 2e-4)).finished();
  const Eigen::VectorXcd W = (Eigen::VectorXcd(3) << cd(0.1, 0.05), cd(-0.2, 0.1), cd(0.03, -0.4)).finished();
  const Eigen::ArrayXcd g = Gn.array(), w = W.array();
  const std::vector<std::pair<MismatchModel, Eigen::ArrayXcd>> cases = {
      {MismatchModel::Additive, g + w},
      {MismatchModel::MultiplicativeInput, g * (1.0 + w)},
      {MismatchModel::MultiplicativeOutput, (1.0 + w) * g},
      {MismatchModel::InverseAdditive, g / (1.0 - w * g)},
      {MismatchModel::InverseMultiplicativeInput, g / (1.0 - w)},
      {MismatchModel::InverseMultiplicativeOutput, g / (1.0 - w)}};
  for (const auto& [model, G] : cases) {
    const Eigen::VectorXd m = mismatch_magnitude(model, G.matrix(), Gn);
    for (Eigen::Index k = 0; k < 3; ++k) EXPECT_NEAR(m(k), std::abs(W(k)), 1e-12 * (1 + std::abs(W(k)))) << to_string(model);
  }
  EXPECT_EQ(kMismatchModels.size(), 6u);
}

// The weighted subsystem closed with Δ = diag(δ1, δ2) (lti::lft_upper) is G + δ_k W_k on the weighted entries
// and G elsewhere (definition (4.29)); the weight is discretized by Tustin, so at frequency f the discrete
// weight equals the continuous one at the prewarped ω = (2/T) tan(πfT) (closed form).
TEST(AdditiveWeights, ClosedWithDeltaAreTheSubsystemPlusTheWeightedChannels) {
  Eigen::MatrixXd A(2, 2), B(2, 2), C(2, 2);
  A << 0.9, 0.05, -0.02, 0.8;
  B << 1, 0.5, 0, 1;
  C << 1, 0, 0.3, 1;
  lti::StateSpace G(A, B, C, Eigen::MatrixXd::Zero(2, 2), kTs);
  G.set_input_names({"i1", "i2"});
  G.set_output_names({"x", "y"});
  std::vector<ChannelMismatch> channels(2);
  channels[0].input = "i2", channels[0].output = "x", channels[0].weight = lead_lag(0.2, 100, 2000);
  channels[1].input = "i1", channels[1].output = "y", channels[1].weight = lead_lag(0.05, 10, 300);
  const double scale = 0.5;
  const lti::StateSpace M = with_additive_weights(G, channels, scale);
  ASSERT_EQ(M.num_inputs(), 4);
  EXPECT_EQ(M.inputs()[0].name, "w_x_i2");
  EXPECT_EQ(M.outputs()[1].name, "z_y_i1");
  const cd d1(0.6, -0.3), d2(-0.8, 0.1);
  Eigen::MatrixXcd Delta = Eigen::MatrixXcd::Zero(2, 2);
  Delta(0, 0) = d1, Delta(1, 1) = d2;
  const lti::TransferMatrixEvaluator m(M), g(G);
  for (const double f : {3.0, 40.0, 900.0}) {
    // F_u(M, Δ) = M22 + M21 Δ (I − M11 Δ)⁻¹ M12 at this frequency.
    const Eigen::MatrixXcd Mf = m.at_frequency(f);
    const Eigen::MatrixXcd closed = Mf.bottomRightCorner(2, 2) + Mf.bottomLeftCorner(2, 2) * Delta *
                                                                     (Eigen::MatrixXcd::Identity(2, 2) - Mf.topLeftCorner(2, 2) * Delta).inverse() *
                                                                     Mf.topRightCorner(2, 2);
    const double omega = 2 / kTs * std::tan(std::numbers::pi * f * kTs);
    Eigen::MatrixXcd expected = g.at_frequency(f);
    expected(0, 1) += d1 * scale * lead_lag_at(0.2, 100, 2000, omega);
    expected(1, 0) += d2 * scale * lead_lag_at(0.05, 10, 300, omega);
    EXPECT_LT((closed - expected).norm(), 1e-9 * expected.norm()) << f << " Hz";
  }
  EXPECT_NE(invalid_input_message([&] {
              std::vector<ChannelMismatch> bad = channels;
              bad[0].input = "i7";
              with_additive_weights(G, bad);
            }).find("no input named 'i7'"),
            std::string::npos);
}

namespace {

const amb::SystemParameters& sensed() {
  static const amb::SystemParameters s = amb::load_system("sensed");
  return s;
}

const AmbLoopModels& sensed_chain() {
  static const AmbLoopModels m = [] {
    AmbIdentificationOptions o;
    o.plant.orders = {4, 6};
    const AmbIdentificationResult r = identify_amb(sensed(), o);
    return loop_models(r, sensed());
  }();
  return m;
}

const DynamicUncertaintyStudy& sensed_study() {
  static const DynamicUncertaintyStudy s = dynamic_uncertainty_study(sensed(), sensed_chain(), DynamicUncertaintyOptions{});
  return s;
}

}  // namespace

// Step 2 of section 4.4.2 on the LTI side: the loop's subsystem signals, simulated in time (lsim) and taken to
// the multisine's lines by the DFT, must satisfy Ȳ = Ḡ(e^{jωT}) X̄ with the nominal model's own frequency
// response (a second method), at every line of both experiments. Also: every weight covers its ETFE ((4.20):
// max_under_db = 0), and the weights' scale factor puts μ at its peak frequency at 1 (μ is homogeneous in
// the weights: a second μ computation on the loop rebuilt with the scaled weights).
TEST(DynamicUncertainty, SensedPlantSpectraWeightsAndScaleFactor) {
#ifdef AMBSTUDIO_SANITIZED_BUILD
  GTEST_SKIP() << "the sensed chain's PEM fits and four simulator runs: run in the release build";
#endif
  const DynamicUncertaintyStudy& s = sensed_study();
  ASSERT_EQ(s.experiments.size(), 2u);
  ASSERT_EQ(s.channels.size(), 4u);  // u_x, u_y → x, y
  const lti::TransferMatrixEvaluator plant(sensed_chain().plant);
  const std::vector<double>& lines = s.channels[0].frequency_hz;
  EXPECT_EQ(lines.front(), 5);
  EXPECT_EQ(lines.back(), 26);
  for (const ExperimentSpectra& e : s.experiments) {
    ASSERT_EQ(e.names, (std::vector<std::string>{"u_x", "u_y", "x", "y"}));
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      const Eigen::VectorXcd predicted = plant.at_frequency(lines[k]) * e.nominal.row(i).head(2).transpose();
      const Eigen::VectorXcd recorded = e.nominal.row(i).tail(2).transpose();
      // Measured: up to 1.2·10⁻⁵ (the identified plant is unstable and mixes metres with amperes: both
      // methods round at that level); a wrong signal, line or sample alignment would be ≥ 10⁻³.
      EXPECT_LT((predicted - recorded).norm(), 1e-4 * recorded.norm()) << e.axis << " experiment, " << lines[k] << " Hz";
    }
  }
  for (const ChannelMismatch& c : s.channels) {
    EXPECT_LE(c.weight.deviation.max_under_db, 1e-9) << c.input << " → " << c.output;
    EXPECT_TRUE(c.weight.within_tolerance) << c.input << " → " << c.output;
    EXPECT_EQ(c.excited_axis, c.input == "u_x" ? "x" : "y");  // each input is excited most on its own axis
  }
  ASSERT_GT(s.scale_factor, 0);
  const double peak_hz = s.mu.at("peak_frequency_hz").get<double>();
  AmbLoopModels scaled = sensed_chain();
  scaled.plant = with_additive_weights(scaled.plant, s.channels, s.scale_factor);
  const lti::StateSpace M = close_amb_loop(scaled);
  const Eigen::MatrixXcd N11 = lti::TransferMatrixEvaluator(M).at_frequency(peak_hz).topLeftCorner(4, 4);
  EXPECT_NEAR(mu::mu_upper_bound(N11, mu::BlockStructure::parse(s.blocks)).value, 1.0, 1e-6);
  EXPECT_GE(s.mu_peak_in_band, 0);
  EXPECT_LE(s.mu_peak_in_band, s.mu.at("mu_upper_peak").get<double>());
}

// Bad requests are refused before any simulation, naming the option or the subsystem.
TEST(DynamicUncertainty, BadRequestsAreRefusedWithTheirField) {
  const lti::StateSpace pid = lti::StateSpace::gain(Eigen::MatrixXd::Identity(2, 2), kTs);
  lti::StateSpace G = lti::StateSpace::gain(Eigen::MatrixXd::Identity(2, 2), kTs);
  G.set_input_names({"u_x", "u_y"});
  G.set_output_names({"x", "y"});
  const AmbLoopModels sensed_models{pid, std::nullopt, G, std::nullopt};
  const auto message = [&](const std::function<void(DynamicUncertaintyOptions&)>& change) {
    DynamicUncertaintyOptions o;
    change(o);
    return invalid_input_message([&] { dynamic_uncertainty_study(sensed(), sensed_models, o); });
  };
  EXPECT_NE(message([](auto& o) { o.periods = 1; }).find("periods"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.f1_hz = 2; }).find("f1_hz"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.period_s = 0.1; }).find("line spacing"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.amplitude_m = NAN; }).find("amplitude_m"), std::string::npos);
  EXPECT_NE(message([](auto& o) { o.subsystem = UncertainSubsystem::SelfSensing; }).find("sensed bearing"), std::string::npos);
  EXPECT_NE(invalid_input_message([] { uncertain_subsystem_from_string("rotor"); }).find("expected amplifier, plant or self_sensing"),
            std::string::npos);
}

// The augmented model of figure 4.9 on the sensed chain. Δ = 1 is one admissible perturbation of the μ study,
// so the augmented loop must stay stable for every weight scaling below 1/μ_peak (μ's guarantee, an
// independent fact about μ): the bisected stability limit is at least the scale factor, the loop is stable
// just below that limit and unstable just above it, and with the weights scaled to 0 the augmented model is
// the nominal loop (the same response to 1e-12).
TEST(AugmentedSweep, SensedPlantRespectsMusGuaranteeAndReducesToTheNominalLoop) {
#ifdef AMBSTUDIO_SANITIZED_BUILD
  GTEST_SKIP() << "the sensed chain's PEM fits and the simulator runs: run in the release build";
#endif
  const DynamicUncertaintyStudy& s = sensed_study();
  AugmentedSweepOptions o;
  o.duration_s = 0.5;
  const AugmentedSweep at_one = augmented_sweep(sensed(), sensed_chain(), s, o);
  ASSERT_TRUE(at_one.stable_up_to_scale.has_value());
  const double limit = *at_one.stable_up_to_scale;
  EXPECT_GE(limit, s.scale_factor * (1 - 1e-9));
  EXPECT_TRUE(lti::is_stable(augmented_loop(sensed_chain(), s, 0.99 * limit)));
  EXPECT_FALSE(lti::is_stable(augmented_loop(sensed_chain(), s, 1.01 * limit)));
  EXPECT_EQ(at_one.record.names.back(), "y_augmented");
  EXPECT_TRUE(at_one.record.values.allFinite());

  o.weight_scale = 0;
  const AugmentedSweep at_zero = augmented_sweep(sensed(), sensed_chain(), s, o);
  const Eigen::MatrixXd nominal = at_zero.record.columns({"x_nominal", "y_nominal"});
  const Eigen::MatrixXd augmented = at_zero.record.columns({"x_augmented", "y_augmented"});
  EXPECT_LT((nominal - augmented).cwiseAbs().maxCoeff(), 1e-12 * nominal.cwiseAbs().maxCoeff());
  EXPECT_EQ(at_zero.simulator.levitated, at_one.simulator.levitated);  // the simulator does not see the weights

  o.f1_hz = o.f0_hz;
  EXPECT_NE(invalid_input_message([&] { augmented_sweep(sensed(), sensed_chain(), s, o); }).find("sweep f1_hz"), std::string::npos);
}

// Figure 3.15's check on the sensed bearing. Closed form for the simulator's side: at a duty near 50 % a coil's
// ripple is a triangle of half height i_max = (V − R i0) T/(4 L), with 1/L = 2 (g0 − y cos α)/(μ0 N² A) (two gaps,
// iron neglected), so d i_max/dy = −(V − R i0) T cos α/(2 μ0 N² A) (as the DCM calibration test), and the
// demodulated fundamental of a triangle is 8/π² of its half height: the top coil's envelope slope is
// (8/π²) d i_max/dy, the bottom coil's its negative. The LTI amplifier model's envelope is not explained by the
// position at all (R² < 0.05): it carries no position information at the switching frequency.
TEST(PositionInformation, SimulatorRippleFollowsTheGapAndTheLtiAmplifierModelsDoesNot) {
#ifdef AMBSTUDIO_SANITIZED_BUILD
  GTEST_SKIP() << "a 0.6 s simulator run at 250 kHz and an N4SID fit on 10⁵ samples: run in the release build";
#endif
  const amb::SystemParameters& p = sensed();
  const PositionInformationCheck c = position_information_check(p, PositionInformationOptions{});
  ASSERT_EQ(c.coils.size(), 4u);
  const double N = p.turns_per_magnet(), A = p.pole_width * p.axial_length;
  const double di_dy = -(p.supply_voltage - p.coil_resistance * p.bias_current) / p.switching_frequency * std::cos(std::numbers::pi / 8) /
                       (2 * 4e-7 * std::numbers::pi * N * N * A);
  const double expected = 8 / (std::numbers::pi * std::numbers::pi) * di_dy;  // −107.8 A/m
  EXPECT_EQ(c.coils[0].position, "y");
  EXPECT_NEAR(c.coils[0].slope_simulator, expected, 0.05 * std::abs(expected));   // i1, top
  EXPECT_NEAR(c.coils[2].slope_simulator, -expected, 0.05 * std::abs(expected));  // i3, bottom
  EXPECT_NEAR(c.coils[1].slope_simulator, expected, 0.05 * std::abs(expected));   // i2, right, against x
  for (const CoilInformation& k : c.coils) {
    EXPECT_GT(k.r2_simulator, 0.8) << k.coil;
    EXPECT_LT(k.r2_model, 0.05) << k.coil;
  }
  EXPECT_NE(invalid_input_message([&] {
              PositionInformationOptions o;
              o.rate_hz = 50000;  // 2.5 samples per 20 kHz period
              position_information_check(p, o);
            }).find("rate_hz"),
            std::string::npos);
}
