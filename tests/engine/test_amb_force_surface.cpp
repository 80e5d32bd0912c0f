// The static force surface of figure 3.3 (reference section 3.2.1) against the reference's bearing model:
// the linearised force (2.3) F = k_i i + k_s δ with the constants of (2.4), and its large-signal form
// (2.1) in differential driving (figure 2.3; Schweitzer & Maslen, Magnetic Bearings, ch. 3).
//
// (2.4) counts N per pole (table 2.1: 50) and gives the constants of one pole pair; the bearing's two
// opposed magnets give twice that: the plant of appendix A uses 2k_i/m and 2k_s/m. (2.4) closes the gap by
// δ; under a pole at θ = 22.5° from the axis it closes by δ cos θ, which adds one more cos θ to k_s
// (engine/amb/README.md, "Turns"). So, for the whole bearing,
//   K_i = 2 · 2 μ0 N² i0 A cos θ / g0²,   K_s = 2 · 2 μ0 N² i0² A cos²θ / g0³,
// and the large-signal force is F = k[(i0 + i)²/(g0 − y cos θ)² − (i0 − i)²/(g0 + y cos θ)²] with
// k = μ0 (2N)² A cos θ / 4, whose derivatives at the centre are K_i and K_s.
#include <gtest/gtest.h>

#include <cmath>

#include "amb/bearing_geometry.hpp"
#include "amb/force_surface.hpp"
#include "amb/reluctance_network.hpp"
#include "core/errors.hpp"
#include "invalid_input.hpp"

using namespace ambstudio;
using namespace ambstudio::amb;

namespace {

struct ReferenceBearing {
  double N, i0, A, g0, c;
  explicit ReferenceBearing(const SystemParameters& p)
      : N(p.coil_turns), i0(p.bias_current), A(p.pole_width * p.axial_length), g0(p.nominal_air_gap()), c(std::cos(M_PI / 8)) {}
  double current_stiffness() const { return 2 * 2 * kMu0 * N * N * i0 * A * c / (g0 * g0); }
  double position_stiffness() const { return 2 * 2 * kMu0 * N * N * i0 * i0 * A * c * c / (g0 * g0 * g0); }
  double force(double y, double i) const {
    const double k = kMu0 * (2 * N) * (2 * N) * A * c / 4;
    return k * (std::pow(i0 + i, 2) / std::pow(g0 - c * y, 2) - std::pow(i0 - i, 2) / std::pow(g0 + c * y, 2));
  }
};

// The bearing as (2.1) assumes it: no iron reluctance, each magnet its own circuit.
SystemParameters ideal_sensed() { return load_system("sensed", {{"cross_coupling", "false"}, {"iron_reluctance", "false"}}); }

}  // namespace

TEST(ForceSurface, IdealBearingFollowsTheLargeSignalForceOfTheReferenceAtEveryGridPoint) {
  const SystemParameters p = ideal_sensed();
  const ReferenceBearing ref(p);
  const ForceSurface s = force_surface(p, {.positions = 11, .currents = 9});
  ASSERT_EQ(s.force.rows(), 11);
  ASSERT_EQ(s.force.cols(), 9);
  EXPECT_DOUBLE_EQ(s.position(0), -p.retainer_clearance);  // defaults: the retainer and the bias current
  EXPECT_DOUBLE_EQ(s.position(10), p.retainer_clearance);
  EXPECT_DOUBLE_EQ(s.current(0), -p.bias_current);
  EXPECT_DOUBLE_EQ(s.current(8), p.bias_current);
  for (int r = 0; r < 11; ++r)
    for (int c = 0; c < 9; ++c) {
      const double exact = ref.force(s.position(r), s.current(c));
      EXPECT_NEAR(s.force(r, c), exact, 1e-9 * std::max(1.0, std::abs(exact))) << "y = " << s.position(r) << ", i = " << s.current(c);
    }
  EXPECT_NEAR(s.current_stiffness, ref.current_stiffness(), 1e-6 * ref.current_stiffness());
  EXPECT_NEAR(s.position_stiffness, ref.position_stiffness(), 1e-5 * ref.position_stiffness());
  EXPECT_NEAR(s.current_stiffness, 56.3, 0.1);    // N/A, 100 turns per magnet, 3 A bias
  EXPECT_NEAR(s.position_stiffness, 2.4e5, 0.05e5);  // N/m
}

TEST(ForceSurface, IronPathFollowsTheReferenceForceWithTheIronReluctance) {
  // (2.1) has l_c/μr beside 2 x_g: one magnet with its iron is a series loop, so the large-signal form
  // holds with the gap g0 + (μ0 A/2)·R_iron, R_iron = 2 l_pole/(μ A) + l_back/(μ A_back) + l_rotor/(μ A_rotor).
  const SystemParameters p = load_system("sensed", {{"cross_coupling", "false"}});
  const BearingGeometry g = make_geometry(p);
  const double mu = kMu0 * p.relative_permeability;
  const double r_iron = 2 * g.pole_length / (mu * g.pole_area) + g.backiron_length / (mu * g.backiron_area) +
                        g.rotor_length / (mu * g.rotor_area);
  ReferenceBearing ref(p);
  ref.g0 += kMu0 * g.pole_area / 2 * r_iron;
  const ForceSurface s = force_surface(p, {.positions = 7, .currents = 7});
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c) {
      const double exact = ref.force(s.position(r), s.current(c));
      EXPECT_NEAR(s.force(r, c), exact, 1e-9 * std::max(1.0, std::abs(exact))) << "y = " << s.position(r) << ", i = " << s.current(c);
    }
  EXPECT_NEAR(s.current_stiffness, ref.current_stiffness(), 1e-6 * ref.current_stiffness());
  EXPECT_NEAR(s.current_stiffness, 53.92, 0.01);  // 4 % below the iron-free 56.28 N/A
}

TEST(ForceSurface, CrossCouplingAddsThePositionStiffnessOfTheOtherAxisPoles) {
  // In the full network with N-S-S-N-N-S-S-N poles the rotor stays at the stator's magnetic potential to
  // first order (the pole MMFs cancel), so every pole's flux follows its own gap: all eight poles add
  // stiffness along y, Σ sin²θ_k = 4 instead of the y magnets' 4 cos²(22.5°). Gaps only, this is exact:
  // k_s = K_s / cos²(22.5°), with k_i unchanged.
  const SystemParameters gaps = load_system("sensed", {{"iron_reluctance", "false"}});
  const ReferenceBearing ref(gaps);
  const ForceSurface s = force_surface(gaps, {.positions = 3, .currents = 3});
  EXPECT_NEAR(s.current_stiffness, ref.current_stiffness(), 1e-6 * ref.current_stiffness());
  EXPECT_NEAR(s.position_stiffness, ref.position_stiffness() / (ref.c * ref.c), 1e-5 * s.position_stiffness);
  // The bundled bearing (iron and cross-coupling, no saturation) near the centre: linear, with constants
  // between those of the two effects.
  const ForceSurface b = force_surface(load_system("sensed"), {.position_range = 5e-6, .current_range = 0.05, .positions = 5, .currents = 5});
  EXPECT_FALSE(b.saturation);
  EXPECT_NEAR(b.current_stiffness, 53.67, 0.01);
  EXPECT_NEAR(b.position_stiffness, 2.606e5, 0.001e5);
  double largest = 0;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c)
      largest = std::max(largest, std::abs(b.force(r, c) - (b.current_stiffness * b.current(c) + b.position_stiffness * b.position(r))));
  EXPECT_LT(largest, 0.01 * b.force.cwiseAbs().maxCoeff());
  EXPECT_GT(b.plane_r_squared, 1 - 1e-6);
  EXPECT_NEAR(b.plane_current_slope, b.current_stiffness, 1e-3 * b.current_stiffness);
}

TEST(ForceSurface, OverTheOperatingRangeTheSurfaceIsNearlyAPlaneAndAntisymmetric) {
  // Figure 3.3: "slightly stray[s] beyond the confines of a linear mapping"; a least-squares plane explains
  // 96.26 % of the reference's simulated force over position; here 97.8 % over position and current.
  const ForceSurface s = force_surface(load_system("sensed"));
  EXPECT_EQ(s.force.rows(), 41);
  EXPECT_NEAR(s.plane_r_squared, 0.978, 0.001);
  // Mirror symmetry of the 8-pole bearing about the x axis: F(−y, −i) = −F(y, i).
  const Eigen::Index n = s.force.rows() - 1, m = s.force.cols() - 1;
  for (Eigen::Index r = 0; r <= n; ++r)
    for (Eigen::Index c = 0; c <= m; ++c)
      EXPECT_NEAR(s.force(r, c), -s.force(n - r, m - c), 1e-9 * s.force.cwiseAbs().maxCoeff());
  EXPECT_GT(s.force(n, m), 0);  // up and toward the top magnet: up
}

TEST(ForceSurface, SaturationLowersTheForceAtHighCurrent) {
  const SystemParameters p = load_system("sensed");
  const ForceSurfaceOptions linear{.positions = 5, .currents = 5, .saturation = false};
  ForceSurfaceOptions saturating = linear;
  saturating.saturation = true;
  const ForceSurface a = force_surface(p, linear), b = force_surface(p, saturating);
  EXPECT_TRUE(b.saturation);
  // Largest current toward the top magnet, rotor up: the top poles carry ≈ 0.9 T, the bundled B_sat is 1.2 T.
  EXPECT_LT(b.force(4, 4), a.force(4, 4));
  EXPECT_NEAR(b.current_stiffness, a.current_stiffness, 1e-3 * a.current_stiffness);  // 0.29 T bias: linear there
  // With the iron saturating at 0.5 T the force at full current falls by a large part.
  const ForceSurface c = force_surface(load_system("sensed", {{"saturation_flux_density", "0.5"}}), saturating);
  EXPECT_LT(c.force(4, 4), 0.8 * a.force(4, 4));
  EXPECT_GT(c.force(4, 4), 0);
  EXPECT_LT(std::abs(c.force(0, 0)), 0.8 * std::abs(a.force(0, 0)));
}

TEST(ForceSurface, OptionsOutOfRangeNameTheOption) {
  const SystemParameters p = load_system("sensed");
  const auto& error_of = ambstudio::testing::invalid_input_message;
  EXPECT_NE(error_of([&] { force_surface(p, {.positions = 1}); }).find("positions"), std::string::npos);
  EXPECT_NE(error_of([&] { force_surface(p, {.currents = 5000}); }).find("currents"), std::string::npos);
  EXPECT_NE(error_of([&] { force_surface(p, {.position_range = 0.6e-3}); }).find("0.9 of the air gap"), std::string::npos);
  EXPECT_NE(error_of([&] { force_surface(p, {.current_range = NAN}); }).find("current range"), std::string::npos);
  // Saturation is a property of the iron: refused for a bearing without iron.
  EXPECT_NE(error_of([&] { force_surface(ideal_sensed(), {.saturation = true}); }).find("iron_reluctance"), std::string::npos);
}
