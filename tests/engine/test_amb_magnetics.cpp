// AMB system files and magnetic circuit against closed forms (Schweitzer & Maslen, Magnetic Bearings,
// ch. 3: differential driving, f = k[(i0+i)²/(g0−c·y)² − (i0−i)²/(g0+c·y)²]).
//
// Turns convention: `coil_turns` (table 2.1: 50) counts turns per pole; a magnet's two poles are in series,
// so a magnet has N = 100 turns. With N = 100 the bias flux density is μ0 N i0/(2 g0) ≈ 0.29 T — in the
// linear range of the iron, where designers put it — and the table's PD gains give a well-damped loop
// (≈ 85 Hz, ζ ≈ 0.66); N = 50 would halve the bias flux and leave a poorly damped ≈ 43 Hz loop. The
// reference's (2.4) counts turns per pole and has no cos α in the gap, which is why it differs by a
// constant factor. Here k = μ0 N² A cos α / 4 (one cos α from projecting the pole forces on the axis), and
// the gap under a pole at α from the axis closes by y·cos α, so
//   k_i = 4 k i0 / g0²,   k_s = 4 k i0² cos α / g0³.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "amb/reluctance_network.hpp"
#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "invalid_input.hpp"

using namespace ambstudio;
using namespace ambstudio::amb;

namespace {

SystemParameters ideal_sensed() {
  return load_system("sensed", {{"cross_coupling", "false"}, {"iron_reluctance", "false"}});
}

// Magnet MMFs of differential driving: coil 1 (top) i0 + iy, coil 3 (bottom) i0 − iy, x likewise.
Eigen::Vector4d mmf(const SystemParameters& p, double ix, double iy) {
  const double N = p.turns_per_magnet(), i0 = p.bias_current;
  return Eigen::Vector4d(N * (i0 + iy), N * (i0 + ix), N * (i0 - iy), N * (i0 - ix));
}

const auto& error_of = ambstudio::testing::invalid_input_message;

}  // namespace

TEST(SystemFile, BundledSystemsLoadWithTableValues) {
  const auto s = load_system("sensed");
  EXPECT_EQ(s.mass, 3.0);
  EXPECT_EQ(s.switching_frequency, 20e3);
  EXPECT_NEAR(s.nominal_air_gap(), 0.65e-3, 1e-12);
  const auto ss = load_system("self_sensing");  // table 2.2 on top of table 2.1
  EXPECT_EQ(ss.mass, 3.86);
  EXPECT_EQ(ss.ki, 700000.0);
  EXPECT_EQ(ss.duty_min, 0.02);
  EXPECT_EQ(ss.bias_current, 3.0);  // inherited
  EXPECT_EQ(load_system("sensed", {{"mass", "4.5"}, {"gravity", "off"}}).mass, 4.5);
}

TEST(SystemFile, BadKeysAndImpossibleValuesNameTheField) {
  EXPECT_NE(error_of([] { load_system("sensed", {{"masss", "3"}}); }).find("unknown key 'masss'"), std::string::npos);
  EXPECT_NE(error_of([] { load_system("sensed", {{"mass", "-3"}}); }).find("key 'mass': must lie in 0.001 … 10000 kg, got -3"), std::string::npos);
  EXPECT_NE(error_of([] { load_system("sensed", {{"mass", "3kg"}}); }).find("'3kg' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of([] { load_system("sensed", {{"duty_min", "0.8"}}); }).find("duty_min"), std::string::npos);
  EXPECT_NE(error_of([] { load_system("sensed", {{"stator_pole_radius", "0.03"}}); }).find("radii"), std::string::npos);
  EXPECT_NE(error_of([] { load_system("sensed", {{"retainer_clearance", "1e-3"}}); }).find("retainer_clearance"), std::string::npos);
  EXPECT_NE(error_of([] { load_system("sensed", {{"gravity", "maybe"}}); }).find("not a switch value"), std::string::npos);
  EXPECT_NE(error_of([] { load_system("no_such_system"); }).find("no such system file"), std::string::npos);
  EXPECT_NE(error_of([] { parse_override("mass"); }).find("expected key=value"), std::string::npos);
  const auto dir = std::filesystem::temp_directory_path();
  const auto partial = dir / ("amb_partial_" + std::to_string(::getpid()) + ".json");
  std::ofstream(partial) << R"({"format": 1, "mass": 3})";
  EXPECT_NE(error_of([&] { load_system(partial.string()); }).find("is missing"), std::string::npos);
  std::ofstream(partial) << R"({"format": 1, "base": "sensed", "mass": "heavy"})";
  EXPECT_NE(error_of([&] { load_system(partial.string()); }).find("key 'mass'"), std::string::npos);
  std::ofstream(partial) << R"({"format": 1, "base": "sensed", "mass": 2.5})";
  EXPECT_EQ(load_system(partial.string()).mass, 2.5);
  std::filesystem::remove(partial);
}

TEST(ReluctanceNetwork, LinearizedStiffnessMatchesDifferentialDrivingClosedForm) {
  const SystemParameters p = ideal_sensed();
  const ReluctanceNetwork net(p);
  const double N = p.turns_per_magnet(), A = net.geometry().pole_area, g0 = p.nominal_air_gap(), i0 = p.bias_current;
  const double c = std::cos(M_PI / 8), k = kMu0 * N * N * A * c / 4;
  const double h_i = 1e-4, h_y = 1e-8;
  const double ki = (net.solve(0, 0, mmf(p, 0, h_i)).force.y() - net.solve(0, 0, mmf(p, 0, -h_i)).force.y()) / (2 * h_i);
  const double ks = (net.solve(0, h_y, mmf(p, 0, 0)).force.y() - net.solve(0, -h_y, mmf(p, 0, 0)).force.y()) / (2 * h_y);
  EXPECT_NEAR(ki, 4 * k * i0 / (g0 * g0), 1e-6 * ki);
  EXPECT_NEAR(ks, 4 * k * i0 * i0 * c / (g0 * g0 * g0), 1e-5 * ks);
  EXPECT_NEAR(ki, 56.3, 0.1);   // the issue's orientation figure for 100 turns per magnet
  // The x axis is the same by symmetry, and the centred rotor feels no force.
  const double kix = (net.solve(0, 0, mmf(p, h_i, 0)).force.x() - net.solve(0, 0, mmf(p, -h_i, 0)).force.x()) / (2 * h_i);
  EXPECT_NEAR(kix, ki, 1e-9 * ki);
  EXPECT_LT(net.solve(0, 0, mmf(p, 0, 0)).force.norm(), 1e-9);
  // Large-signal: the force follows the closed form exactly, not only its linearization.
  const double y = 100e-6, iy = 0.7;
  const double exact = k * (std::pow(i0 + iy, 2) / std::pow(g0 - c * y, 2) - std::pow(i0 - iy, 2) / std::pow(g0 + c * y, 2));
  EXPECT_NEAR(net.solve(0, y, mmf(p, 0, iy)).force.y(), exact, 1e-9 * std::abs(exact));
}

TEST(ReluctanceNetwork, CoilInductanceMatchesMagneticCircuitClosedForm) {
  // (2.5) at rest: L = μ0 N² A / (2 g0 + l_c/μr) for one magnet; here 2 gaps in series, iron neglected.
  const SystemParameters p = ideal_sensed();
  const ReluctanceNetwork net(p);
  const double N = p.turns_per_magnet(), A = net.geometry().pole_area, g0 = p.nominal_air_gap();
  const Eigen::Matrix4d L = N * N * net.permeance(0, 0);
  EXPECT_NEAR(L(0, 0), kMu0 * N * N * A / (2 * g0), 1e-12);
  EXPECT_NEAR(L(0, 0), 6.6e-3, 0.05e-3);
  EXPECT_NEAR((L - Eigen::Matrix4d(L.diagonal().asDiagonal())).norm(), 0.0, 1e-15);  // no coupling
  // With iron, a series loop: L = N² / (2 R_gap + 2 R_pole + R_back + R_rotor).
  const SystemParameters pi = load_system("sensed", {{"cross_coupling", "false"}});
  const ReluctanceNetwork ni(pi);
  const auto& g = ni.geometry();
  const double mu = kMu0 * pi.relative_permeability;
  const double loop = 2 * g0 / (kMu0 * A) + 2 * g.pole_length / (mu * A) + g.backiron_length / (mu * g.backiron_area) +
                      g.rotor_length / (mu * g.rotor_area);
  EXPECT_NEAR(N * N * ni.permeance(0, 0)(0, 0), N * N / loop, 1e-12);
}

TEST(ReluctanceNetwork, FullNetworkConservesFluxAndCouplesMagnetsWeakly) {
  const SystemParameters p = load_system("sensed");
  const ReluctanceNetwork net(p);
  const MagneticState s = net.solve(40e-6, -70e-6, mmf(p, 0.3, -0.5));
  double total = 0;
  for (double f : s.pole_flux) total += f;
  EXPECT_NEAR(total, 0.0, 1e-12 * std::abs(s.pole_flux[1]));  // flux into the rotor returns to the stator
  const Eigen::Matrix4d P = net.permeance(0, 0);
  EXPECT_LT((P - P.transpose()).norm(), 1e-12 * P.norm());  // reciprocity of a linear network
  // Cross-coupling exists but is small at the centre with the N-S-S-N winding (section 2.1.1).
  const double coupling = std::abs(P(0, 1)) / P(0, 0);
  EXPECT_GT(coupling, 1e-6);
  EXPECT_LT(coupling, 0.1);
  // The full network reduces to the decoupled one as μr → ∞ and the gaps dominate … and agrees with the
  // gaps-only solution when iron is switched off.
  const SystemParameters no_iron = load_system("sensed", {{"iron_reluctance", "false"}});
  const ReluctanceNetwork a(no_iron), b(load_system("sensed", {{"relative_permeability", "1e9"}}));
  const auto fa = a.solve(20e-6, 30e-6, mmf(p, 0.2, 0.1)).force, fb = b.solve(20e-6, 30e-6, mmf(p, 0.2, 0.1)).force;
  EXPECT_LT((fa - fb).norm(), 1e-6 * fa.norm());
  EXPECT_THROW(net.solve(0, 0.71e-3, mmf(p, 0, 0)), NumericalFailure);  // pole 2 gap 0.65 − 0.71·sin 67.5° < 0 mm
}

// Saturation: μr(B) = 1 + (μr − 1)/(1 + (|B|/B_sat)^n) per iron branch.
TEST(Saturation, SeriesLoopMatchesAScalarSolutionOfTheSaturatedCircuit) {
  // Second method: one magnet alone is a series loop, F = Φ·(R_gaps + Σ l_j/(μ0 μr(Φ/A_j) A_j)); solve that
  // scalar equation by bisection and compare with the network's fixed point.
  const SystemParameters p = load_system("sensed", {{"cross_coupling", "false"}, {"saturation", "true"},
                                                    {"saturation_flux_density", "0.3"}});
  const ReluctanceNetwork net(p);
  const auto& g = net.geometry();
  const double F = p.turns_per_magnet() * 8.0;  // 8 A: well into saturation at B_sat = 0.3 T
  auto mmf_needed = [&](double phi) {
    auto iron = [&](double l, double A) { return l / (kMu0 * net.permeability_at(phi / A) * A); };
    return phi * (2 * g.nominal_gap / (kMu0 * g.pole_area) + 2 * iron(g.pole_length, g.pole_area) +
                  iron(g.backiron_length, g.backiron_area) + iron(g.rotor_length, g.rotor_area));
  };
  double lo = 0, hi = 1e-2;
  for (int i = 0; i < 200; ++i) (mmf_needed(0.5 * (lo + hi)) < F ? lo : hi) = 0.5 * (lo + hi);
  const MagneticState s = net.solve(0, 0, Eigen::Vector4d(F, 0, 0, 0));
  EXPECT_NEAR(std::abs(s.pole_flux[1]), 0.5 * (lo + hi), 1e-8 * lo);
  // Saturation lowers the flux below the linear circuit's.
  const ReluctanceNetwork linear(load_system("sensed", {{"cross_coupling", "false"}}));
  EXPECT_LT(std::abs(s.pole_flux[1]), 0.9 * std::abs(linear.solve(0, 0, Eigen::Vector4d(F, 0, 0, 0)).pole_flux[1]));
}

TEST(Saturation, NegligibleAtTheBiasFluxAndInverseSolveRoundTrips) {
  const SystemParameters p = load_system("sensed", {{"saturation", "true"}});  // B_sat 1.2 T, bias ≈ 0.29 T
  const ReluctanceNetwork sat(p), lin(load_system("sensed"));
  const Eigen::Vector4d mmf = p.turns_per_magnet() * Eigen::Vector4d(3.5, 3.0, 2.5, 3.0);
  const auto a = sat.solve(20e-6, -30e-6, mmf).force, b = lin.solve(20e-6, -30e-6, mmf).force;
  EXPECT_LT((a - b).norm(), 1e-4 * b.norm());
  // Deep saturation: MMF → fluxes → MMF.
  const ReluctanceNetwork deep(load_system("sensed", {{"saturation", "true"}, {"saturation_flux_density", "0.35"}}));
  const Eigen::Vector4d big = p.turns_per_magnet() * Eigen::Vector4d(7, 3, 1, 3);
  const MagneticState s = deep.solve(0, 50e-6, big);
  IronPermeability mu = deep.linear_permeability();
  Eigen::Vector4d back;
  deep.solve_for_flux(0, 50e-6, deep.magnet_flux(s), mu, back);
  EXPECT_LT((back - big).norm(), 1e-6 * big.norm());
  EXPECT_THROW(load_system("sensed", {{"saturation", "true"}, {"iron_reluctance", "false"}}), InvalidInput);
}

TEST(Saturation, DifferentialPermeabilityIsTheSlopeOfTheBHCurve) {
  // Second method: (1/μ0)·dB/dH by central differences of H(B) = B/(μ0 μ(B)).
  const ReluctanceNetwork net(load_system("sensed", {{"saturation", "true"}}));
  const auto field = [&](double b) { return b / (kMu0 * net.permeability_at(b)); };
  for (double b : {0.3, 1.0, 1.2, 1.6, 2.5, -1.4}) {
    const double db = 1e-6, slope = 2 * db / (field(b + db) - field(b - db)) / kMu0;
    EXPECT_NEAR(net.differential_permeability_at(b), slope, 1e-6 * slope) << "B = " << b;
  }
  EXPECT_EQ(ReluctanceNetwork(load_system("sensed")).differential_permeability_at(1.5), 4000.0);  // linear iron
}

TEST(Saturation, LinearizedNetworkIsTheJacobianOfTheIteratedNetwork) {
  // Second method: central differences of the iterated saturated network in the magnet fluxes, deep in
  // saturation (B_sat 0.35 T, one magnet at twice the bias).
  const SystemParameters p = load_system("sensed", {{"saturation", "true"}, {"saturation_flux_density", "0.35"}});
  const ReluctanceNetwork net(p);
  const double x = 20e-6, y = 50e-6;
  const Eigen::Vector4d big = p.turns_per_magnet() * Eigen::Vector4d(6, 3, 1.5, 3);
  const Eigen::Vector4d phi = net.magnet_flux(net.solve(x, y, big));
  IronPermeability mu = net.linear_permeability();
  Eigen::Vector4d mmf;
  ReluctanceNetwork::IronFluxDensity b;
  net.solve_for_flux(x, y, phi, mu, mmf, &b);
  const ReluctanceNetwork::FluxMap jacobian = net.flux_map(x, y, net.differential_permeability(b));
  for (int m = 0; m < kMagnets; ++m) {
    const double h = 1e-5 * phi.cwiseAbs().maxCoeff();
    Eigen::Vector4d up = phi, down = phi, mmf_up, mmf_down;
    up(m) += h, down(m) -= h;
    IronPermeability mu_up = mu, mu_down = mu;
    const PoleVector pole_up = net.solve_for_flux(x, y, up, mu_up, mmf_up).pole_flux;
    const PoleVector pole_down = net.solve_for_flux(x, y, down, mu_down, mmf_down).pole_flux;
    const Eigen::Vector4d dmmf = (mmf_up - mmf_down) / (2 * h);
    const PoleVector dpole = (pole_up - pole_down) / (2 * h);
    EXPECT_LT((jacobian.col(m).head<kMagnets>() - dmmf).norm(), 1e-5 * dmmf.norm()) << "magnet " << m + 1;
    EXPECT_LT((jacobian.col(m).tail<kPoles>() - dpole).norm(), 1e-5 * dpole.norm()) << "magnet " << m + 1;
  }
  // Saturated iron needs more MMF per flux than its secant network: μ_d < μ(B) there.
  EXPECT_GT(jacobian.col(0).head<kMagnets>()(0), net.flux_map(x, y, mu).col(0).head<kMagnets>()(0));
}

TEST(Saturation, PositionTangentIsTheDerivativeOfTheIteratedNetwork) {
  // Second method: central differences in x and y of the iterated saturated network at fixed magnet
  // fluxes, deep in saturation (B_sat 0.35 T).
  const SystemParameters p = load_system("sensed", {{"saturation", "true"}, {"saturation_flux_density", "0.35"}});
  const ReluctanceNetwork net(p);
  const double x = 20e-6, y = 50e-6, h = 1e-8;
  const Eigen::Vector4d phi = net.magnet_flux(net.solve(x, y, p.turns_per_magnet() * Eigen::Vector4d(6, 3, 1.5, 3)));
  const auto solution = [&](double px, double py) {
    IronPermeability mu = net.linear_permeability();
    Eigen::Vector4d mmf;
    ReluctanceNetwork::IronFluxDensity b;
    const PoleVector pole = net.solve_for_flux(px, py, phi, mu, mmf, &b).pole_flux;
    Eigen::Matrix<double, kMagnets + kPoles, 1> r;
    r << mmf, pole;
    return std::make_pair(r, b);
  };
  const auto [centre, b] = solution(x, y);
  const auto mu_d = net.differential_permeability(b);
  ASSERT_TRUE(net.has_linearization());
  const auto tangent = net.linearize(x, y, mu_d, centre.tail<kPoles>()).tangent;
  const auto dx = ((solution(x + h, y).first - solution(x - h, y).first) / (2 * h)).eval();
  const auto dy = ((solution(x, y + h).first - solution(x, y - h).first) / (2 * h)).eval();
  EXPECT_LT((tangent.col(0) - dx).head<kMagnets>().norm(), 1e-4 * dx.head<kMagnets>().norm());
  EXPECT_LT((tangent.col(0) - dx).tail<kPoles>().norm(), 1e-4 * dx.tail<kPoles>().norm());
  EXPECT_LT((tangent.col(1) - dy).head<kMagnets>().norm(), 1e-4 * dy.head<kMagnets>().norm());
  EXPECT_LT((tangent.col(1) - dy).tail<kPoles>().norm(), 1e-4 * dy.tail<kPoles>().norm());
}

TEST(ReluctanceNetwork, FluxMapDerivativesMatchDifferences) {
  // Second method: central differences of flux_map in x and y, for the linear iron and for the iron at
  // differential permeabilities of a saturated solution (B_sat 0.35 T).
  const SystemParameters p = load_system("sensed", {{"saturation", "true"}, {"saturation_flux_density", "0.35"}});
  const ReluctanceNetwork net(p);
  const double x = 20e-6, y = 50e-6, h = 1e-8;
  IronPermeability mu = net.linear_permeability();
  Eigen::Vector4d mmf;
  ReluctanceNetwork::IronFluxDensity b;
  const Eigen::Vector4d phi = net.magnet_flux(net.solve(x, y, p.turns_per_magnet() * Eigen::Vector4d(6, 3, 1.5, 3)));
  net.solve_for_flux(x, y, phi, mu, mmf, &b);
  for (const IronPermeability& m : {net.linear_permeability(), net.differential_permeability(b)}) {
    const auto l = net.linearize(x, y, m, PoleVector::Zero());
    const ReluctanceNetwork::FluxMap dx = (net.flux_map(x + h, y, m) - net.flux_map(x - h, y, m)) / (2 * h);
    const ReluctanceNetwork::FluxMap dy = (net.flux_map(x, y + h, m) - net.flux_map(x, y - h, m)) / (2 * h);
    EXPECT_LT((l.m - net.flux_map(x, y, m)).norm(), 1e-12 * l.m.norm());
    EXPECT_LT((l.mx - dx).norm(), 1e-5 * dx.norm());
    EXPECT_LT((l.my - dy).norm(), 1e-5 * dy.norm());
  }
}
