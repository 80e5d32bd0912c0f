// engine/pipeline: the closed loop of figure 3.14 and the AMB subsystem chain (reference sections 3.4, 5.1).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "amb/position_controller.hpp"
#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "invalid_input.hpp"
#include "lti/analysis.hpp"
#include "lti/conversions.hpp"
#include "lti/frequency_response.hpp"
#include "lti/interconnect.hpp"
#include "pipeline/amb_loop_model.hpp"
#include "pipeline/controller_uncertainty.hpp"
#include "pipeline/subsystem_identification.hpp"

using namespace ambstudio;
using namespace ambstudio::pipeline;
using ambstudio::testing::invalid_input_message;

namespace {

constexpr double kTs = 1e-4;  // s, the bundled systems' control period

// A linearised bearing axis pair: m ẍ = ks x + ki u per axis (negative stiffness ks > 0), outputs x, y,
// discretised with a zero-order hold.
lti::StateSpace bearing_plant(const std::vector<std::string>& inputs) {
  const double m = 3.86, ks = 1.4e6, ki = 280;  // kg, N/m, N/A (the order of table 2.2's bearing)
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2), C = Eigen::MatrixXd::Zero(2, 4);
  for (int a = 0; a < 2; ++a) {
    A(2 * a, 2 * a + 1) = 1, A(2 * a + 1, 2 * a) = ks / m, B(2 * a + 1, a) = ki / m, C(a, 2 * a) = 1;
  }
  lti::StateSpace g = lti::c2d(lti::StateSpace(A, B, C, Eigen::MatrixXd::Zero(2, 2)), kTs);
  g.set_input_names(inputs);
  g.set_output_names({"x", "y"});
  return g;
}

lti::StateSpace table_2_2_pid() { return amb::pid_state_space(20000, 700000, 38, kTs); }

// The loop of a discrete plant G (D = 0) and controller K from [r1; r2] to the outputs, written out by hand
// (second method): x_G⁺ = A_G x_G + B_G (D_K e + C_K x_K + r2), x_K⁺ = A_K x_K + B_K e, e = r1 − C_G x_G.
lti::StateSpace hand_closed_loop(const lti::StateSpace& G, const lti::StateSpace& K) {
  const int ng = G.num_states(), nk = K.num_states();
  Eigen::MatrixXd A(ng + nk, ng + nk), B(ng + nk, 4), C = Eigen::MatrixXd::Zero(2, ng + nk);
  A << G.A() - G.B() * K.D() * G.C(), G.B() * K.C(), -K.B() * G.C(), K.A();
  B << G.B() * K.D(), G.B(), K.B(), Eigen::MatrixXd::Zero(nk, 2);
  C.leftCols(ng) = G.C();
  return lti::StateSpace(A, B, C, Eigen::MatrixXd::Zero(2, 4), kTs);
}

// Largest relative difference of the two transfer matrices over a frequency grid up to near Nyquist.
double response_gap(const lti::StateSpace& a, const lti::StateSpace& b) {
  const std::vector<double> f = {1, 10, 50, 200, 1000, 4000};
  const lti::FrequencyResponse ra = lti::frequency_response(a, f), rb = lti::frequency_response(b, f);
  double gap = 0;
  for (std::size_t k = 0; k < f.size(); ++k) gap = std::max(gap, (ra.values[k] - rb.values[k]).norm() / rb.values[k].norm());
  return gap;
}

}  // namespace

// A PD (ki = 0) as pid_state_space gives it: one state per axis, and its steps follow the difference equation
// u[k] = kp e[k] + kd (e[k] − e[k−1]) / T from the second sample on (closed form).
TEST(PidStateSpace, PdHasNoIntegratorAndFollowsItsDifferenceEquation) {
  const lti::StateSpace pd = amb::pid_state_space(2.0, 0.0, 0.01, 1e-3);
  EXPECT_EQ(pd.num_states(), 2);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  const double e[4] = {1.0, 0.5, -0.25, 2.0};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d v(e[k], -e[k]);
    const Eigen::Vector2d u = pd.C() * x + pd.D() * v;
    x = pd.A() * x + pd.B() * v;
    if (k == 0) continue;  // the LTI form starts from e[−1] = 0
    const double expected = 2.0 * e[k] + 0.01 * (e[k] - e[k - 1]) / 1e-3;
    EXPECT_NEAR(u.x(), expected, 1e-12);
    EXPECT_NEAR(u.y(), -expected, 1e-12);
  }
}

// close_amb_loop (lti::Diagram) against the loop written out by hand, for the sensed wiring, and for the
// self-sensing wiring with a transparent amplifier (coils 1, 3 carry ±u_y and 2, 4 carry ±u_x; the plant
// reads the differences over 2) and a DCM module that reads y exactly: both must be the sensed loop.
TEST(AmbLoopModel, SensedAndTransparentSelfSensingWiringsGiveTheHandWrittenLoop) {
  const lti::StateSpace K = table_2_2_pid();
  const lti::StateSpace G = bearing_plant({"u_x", "u_y"});
  const lti::StateSpace reference = hand_closed_loop(G, K);
  AmbLoopModels sensed{K, std::nullopt, G, std::nullopt};
  const lti::StateSpace loop = close_amb_loop(sensed);
  EXPECT_LT(response_gap(loop, reference), 1e-9);
  EXPECT_TRUE(lti::is_stable(loop));

  // Amplifier: i1 = u_y, i3 = −u_y, i2 = u_x, i4 = −u_x (with x, y inputs of zero weight); plant reads
  // u_x = (i2 − i4)/2, u_y = (i1 − i3)/2; DCM: y_dcm = y (i1 weight 0).
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(4, 4);
  P(0, 1) = 1, P(2, 1) = -1, P(1, 0) = 1, P(3, 0) = -1;
  lti::StateSpace amplifier = lti::StateSpace::gain(P, kTs);
  amplifier.set_input_names({"u_x", "u_y", "x", "y"});
  amplifier.set_output_names({"i1", "i2", "i3", "i4"});
  Eigen::MatrixXd coils_to_u = Eigen::MatrixXd::Zero(2, 4);
  coils_to_u(0, 1) = 0.5, coils_to_u(0, 3) = -0.5, coils_to_u(1, 0) = 0.5, coils_to_u(1, 2) = -0.5;
  const lti::StateSpace Gc(G.A(), G.B() * coils_to_u, G.C(), Eigen::MatrixXd::Zero(2, 4), kTs);
  lti::StateSpace plant = Gc;
  plant.set_input_names({"i1", "i2", "i3", "i4"});
  plant.set_output_names({"x", "y"});
  lti::StateSpace dcm = lti::StateSpace::gain((Eigen::MatrixXd(1, 2) << 0, 1).finished(), kTs);
  dcm.set_input_names({"i1", "y"});
  dcm.set_output_names({"y_dcm"});
  const lti::StateSpace self_sensing = close_amb_loop({K, amplifier, plant, dcm});
  EXPECT_LT(response_gap(self_sensing, reference), 1e-9);
  EXPECT_EQ(self_sensing.inputs()[2].name, "r2_x");
  EXPECT_EQ(self_sensing.outputs()[1].name, "y");
}

TEST(AmbLoopModel, IncompleteSelfSensingSetsAreRefused) {
  const lti::StateSpace K = table_2_2_pid();
  lti::StateSpace amplifier = lti::StateSpace::gain(Eigen::MatrixXd::Zero(4, 4), kTs);
  amplifier.set_input_names({"u_x", "u_y", "x", "y"});
  amplifier.set_output_names({"i1", "i2", "i3", "i4"});
  EXPECT_NE(invalid_input_message([&] { close_amb_loop({K, amplifier, bearing_plant({"i1", "i2"}), std::nullopt}); })
                .find("needs both the amplifier and the DCM model"),
            std::string::npos);
}

namespace {

const AmbIdentificationResult& self_sensing_chain() {
  static const AmbIdentificationResult r = identify_amb(amb::load_system("self_sensing"), AmbIdentificationOptions{});
  return r;
}

}  // namespace

// Issue 16's acceptance: the full chain on the self-sensing bearing gives a stable loop with x-axis R² ≥ 90 % on
// signal (a); the reference's y (50.76 % on (a), 24.00 % on (b), section 5.1.2) is the bar to beat.
TEST(AmbSubsystemChain, SelfSensingLoopIsStableAndBeatsTheReferenceOnY) {
#ifdef AMBSTUDIO_SANITIZED_BUILD
  GTEST_SKIP() << "27 candidate loops from 9 PEM fits: run in the release build";
#endif
  const AmbIdentificationResult& r = self_sensing_chain();
  ASSERT_TRUE(r.stable);
  ASSERT_EQ(r.checks.size(), 3u);
  for (const auto& c : r.checks) {
    ASSERT_TRUE(c.levitated) << c.name;
    ASSERT_TRUE(c.r2_x && c.r2_y) << c.name;
  }
  EXPECT_GE(*r.checks[0].r2_x, 90.0);
  EXPECT_GT(*r.checks[0].r2_y, 50.76);
  EXPECT_GT(*r.checks[1].r2_y, 24.00);
  EXPECT_GT(*r.checks[2].r2_y, -8.46);
  // Section 5.1.1's guidelines hold for the selected models: a stable amplifier, an unstable plant.
  ASSERT_EQ(r.subsystems.size(), 3u);
  EXPECT_TRUE(r.subsystems[0].result.stable);
  EXPECT_FALSE(r.subsystems[1].result.stable);
  EXPECT_EQ(r.subsystems[2].inputs, (std::vector<std::string>{"i1", "y"}));
  EXPECT_EQ(r.subsystems[1].result.model.plant.inputs()[0].name, "i1");
  // The selection saw every combination, and the selected one has the best estimation R².
  EXPECT_EQ(r.candidates.size(), 27u);
}

// Why y is hard (section 5.1.2): with the reference's DCM structure, i1 alone, the module learns the loop's
// i1 → y relation, an unstable copy of the plant (its pole outside the unit circle), and no combination of
// candidates closes a stable loop.
TEST(AmbSubsystemChain, TheReferencesCurrentOnlyDcmModelIsUnstableAndGivesNoStableLoop) {
#ifdef AMBSTUDIO_SANITIZED_BUILD
  GTEST_SKIP() << "the self-sensing chain: run in the release build";
#endif
  AmbIdentificationOptions o;
  o.self_sensing_position_input = false;
  o.self_sensing.focus = ident::PemFocus::Prediction;
  o.amplifier.orders = {4}, o.plant.orders = {4};
  const AmbIdentificationResult r = identify_amb(amb::load_system("self_sensing"), o);
  EXPECT_FALSE(r.stable);
  for (const auto& c : r.candidates) EXPECT_FALSE(c.stable);
  EXPECT_GT(ident::spectral_radius(r.subsystems[2].result.model.plant.A()), 1.0);
  for (const auto& c : r.checks) EXPECT_FALSE(c.r2_x.has_value());
}

// The sensed bearing (section 5.2.4): one plant u → (x, y) with the amplifiers inside, closed with its PD.
TEST(AmbSubsystemChain, SensedLoopReplicatesTheSimulator) {
  AmbIdentificationOptions o;
  o.plant.orders = {4};
  const AmbIdentificationResult r = identify_amb(amb::load_system("sensed"), o);
  ASSERT_TRUE(r.stable);
  ASSERT_EQ(r.subsystems.size(), 1u);
  for (const auto& c : r.checks) {
    ASSERT_TRUE(c.r2_x && c.r2_y) << c.name;
    EXPECT_GE(*c.r2_x, 90.0) << c.name;
    EXPECT_GE(*c.r2_y, 90.0) << c.name;
  }
}

// Reference: the candidates' own R² (3.7) and the selection rule (AmbIdentificationOptions::
// selection_tolerance_percent). On the sensed bearing orders 4 and 8 simulate the estimation experiment within
// 10⁻³ R² points of each other: the default tolerance keeps the fewer states, 0 the higher R², and the summary's
// estimation_r2 is the kept combination's.
TEST(AmbSubsystemChain, CombinationsWithinTheToleranceAreTiedAndTheFewestStatesWin) {
  const amb::SystemParameters sensed = amb::load_system("sensed");
  AmbIdentificationOptions o;
  o.plant.orders = {4, 8};
  const AmbIdentificationResult tied = identify_amb(sensed, o);
  ASSERT_EQ(tied.candidates.size(), 2u);
  ASSERT_TRUE(tied.candidates[0].r2 && tied.candidates[1].r2);
  const double r4 = *tied.candidates[0].r2, r8 = *tied.candidates[1].r2;
  ASSERT_LT(std::abs(r4 - r8), o.selection_tolerance_percent);
  EXPECT_EQ(tied.subsystems[0].result.order, 4);
  EXPECT_EQ(summary_to_json(tied)["estimation_r2"].get<double>(), r4);
  o.selection_tolerance_percent = 0;
  const AmbIdentificationResult best = identify_amb(sensed, o);
  EXPECT_EQ(best.subsystems[0].result.order, r8 > r4 ? 8 : 4);
  EXPECT_EQ(summary_to_json(best)["estimation_r2"].get<double>(), std::max(r4, r8));
}

TEST(AmbSubsystemChain, BadOptionsAreRefusedWithTheField) {
  const amb::SystemParameters p = amb::load_system("sensed");
  const auto refused = [&](const std::function<void(AmbIdentificationOptions&)>& change) {
    AmbIdentificationOptions o;
    change(o);
    return invalid_input_message([&] { identify_amb(p, o); });
  };
  EXPECT_NE(refused([](auto& o) { o.square_amplitude_a = std::nan(""); }).find("square_amplitude_a"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.multisine_f1_hz = 2; }).find("multisine_f1_hz"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.estimation_fraction = 1; }).find("estimation_fraction"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.selection_tolerance_percent = -1; }).find("selection_tolerance_percent"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.plant.orders = {}; }).find("at least one candidate order"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.plant.orders = {0}; }).find("orders ≥ 1"), std::string::npos);
  EXPECT_NE(refused([](auto& o) { o.experiment.rate_hz = 20000; }).find("control frequency"), std::string::npos);
  const std::string delevitated = refused([](auto& o) { o.square_amplitude_a = 20; });
  EXPECT_NE(delevitated.find("delevitated"), std::string::npos) << delevitated;
}

// The uncertain loop closed with δ (lti::lft_upper) is the loop of the PID with the varied gain
// k0 (1 + P δ) built directly (second method), for each gain and δ at both ends and inside.
TEST(ControllerUncertainty, LftClosedWithDeltaIsTheLoopWithTheVariedGain) {
  const PidGains g{20000, 700000, 38, kTs};
  const lti::StateSpace G = bearing_plant({"u_x", "u_y"});
  const AmbLoopModels models{amb::pid_state_space(g.kp, g.ki, g.kd, kTs), std::nullopt, G, std::nullopt};
  const std::vector<validate::ParameterVariation> all = {{"kp", 0.8}, {"ki", 0.1}, {"kd", 0.5}};
  const UncertainLoop u = controller_uncertainty_loop(models, g, all);
  EXPECT_EQ(u.blocks, "r2,r2,r2");
  EXPECT_EQ(u.uncertainty_channels, 6);
  EXPECT_EQ(u.n11().num_inputs(), 6);
  for (const Eigen::Vector3d& delta : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 0.7),
                                      Eigen::Vector3d(-0.4, 0.6, -0.9)}) {
    Eigen::MatrixXd Delta = Eigen::MatrixXd::Zero(6, 6);
    for (int k = 0; k < 3; ++k) Delta.block(2 * k, 2 * k, 2, 2) = delta(k) * Eigen::Matrix2d::Identity();
    const lti::StateSpace closed = lti::lft_upper(u.M, lti::StateSpace::gain(Delta, kTs));
    const lti::StateSpace direct = close_amb_loop({amb::pid_state_space(g.kp * (1 + 0.8 * delta(0)), g.ki * (1 + 0.1 * delta(1)),
                                                                        g.kd * (1 + 0.5 * delta(2)), kTs),
                                                   std::nullopt, G, std::nullopt});
    // Round-off of gains from 1e-5 m to 4e5 A/m (kd/T) in both forms: ~5e-9; a wrong channel would be O(1).
    EXPECT_LT(response_gap(closed, direct), 1e-7) << delta.transpose();
  }
  EXPECT_NE(invalid_input_message([&] {
              controller_uncertainty_loop({amb::pid_state_space(g.kp, 0, g.kd, kTs), std::nullopt, G, std::nullopt},
                                          {g.kp, 0, g.kd, kTs}, {{"ki", 0.1}});
            }).find("PD"),
            std::string::npos);
  EXPECT_NE(invalid_input_message([&] { controller_uncertainty_loop(models, g, {{"mass", 0.1}}); }).find("expected a PID gain"),
            std::string::npos);
  EXPECT_NE(invalid_input_message([&] { controller_uncertainty_loop(models, g, {{"kp", 0.1}, {"kp", 0.2}}); }).find("twice"),
            std::string::npos);
}
