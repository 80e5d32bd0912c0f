#include "amb/reluctance_network.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace ambstudio::amb {

ReluctanceNetwork::ReluctanceNetwork(const SystemParameters& p)
    : geometry_(make_geometry(p)), cross_coupling_(p.cross_coupling), iron_(p.iron_reluctance) {
  const double mu = kMu0 * p.relative_permeability;
  if (iron_) {
    pole_iron_reluctance_ = geometry_.pole_length / (mu * geometry_.pole_area);
    backiron_reluctance_ = geometry_.backiron_length / (mu * geometry_.backiron_area);
    rotor_reluctance_ = geometry_.rotor_length / (mu * geometry_.rotor_area);
  }
}

std::array<double, kPoles> ReluctanceNetwork::pole_mmf(const Eigen::Vector4d& magnet_mmf) const {
  // Each pole carries half of its magnet's turns.
  std::array<double, kPoles> F{};
  for (int k = 0; k < kPoles; ++k) F[k] = 0.5 * geometry_.pole_polarity[k] * magnet_mmf(geometry_.pole_magnet[k]);
  return F;
}

std::array<double, kPoles> ReluctanceNetwork::pole_conductance(double x, double y) const {
  std::array<double, kPoles> g{};
  for (int k = 0; k < kPoles; ++k) {
    const double gap = geometry_.gap(k, x, y);
    if (!(gap > 0))
      throw NumericalFailure("reluctance network: the rotor touches pole " + std::to_string(k + 1) +
                             " (x = " + std::to_string(x) + " m, y = " + std::to_string(y) + " m)");
    g[k] = 1.0 / (pole_iron_reluctance_ + gap / (kMu0 * geometry_.pole_area));
  }
  return g;
}

// Nodal analysis: back-iron nodes b0…b7 (unknowns 0…7) and rotor nodes r0…r7 (8…15); r0 is the
// reference potential, so 15 unknowns. Pole branch k: Φk = gk (ψ_bk − ψ_rk + Fk).
MagneticState ReluctanceNetwork::full_network(double x, double y, const Eigen::Vector4d& magnet_mmf) const {
  const auto g = pole_conductance(x, y);
  const auto F = pole_mmf(magnet_mmf);
  Eigen::Matrix<double, 16, 16> G = Eigen::Matrix<double, 16, 16>::Zero();
  Eigen::Matrix<double, 16, 1> rhs = Eigen::Matrix<double, 16, 1>::Zero();
  auto link = [&](int a, int b, double c) {
    G(a, a) += c, G(b, b) += c, G(a, b) -= c, G(b, a) -= c;
  };
  for (int k = 0; k < kPoles; ++k) {
    link(k, 8 + k, g[k]);
    link(k, (k + 1) % kPoles, 1.0 / backiron_reluctance_);
    link(8 + k, 8 + (k + 1) % kPoles, 1.0 / rotor_reluctance_);
    rhs(k) -= g[k] * F[k];  // the source pushes flux out of b_k into the pole
    rhs(8 + k) += g[k] * F[k];
  }
  // Ground r0: drop its row and column.
  Eigen::Matrix<double, 15, 15> Gr;
  Eigen::Matrix<double, 15, 1> br;
  const int keep[15] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15};
  for (int i = 0; i < 15; ++i) {
    br(i) = rhs(keep[i]);
    for (int j = 0; j < 15; ++j) Gr(i, j) = G(keep[i], keep[j]);
  }
  const Eigen::Matrix<double, 15, 1> psi_r = Gr.ldlt().solve(br);
  Eigen::Matrix<double, 16, 1> psi = Eigen::Matrix<double, 16, 1>::Zero();
  for (int i = 0; i < 15; ++i) psi(keep[i]) = psi_r(i);
  MagneticState s;
  for (int k = 0; k < kPoles; ++k) s.pole_flux[k] = g[k] * (psi(k) - psi(8 + k) + F[k]);
  return s;
}

// No iron: all pole roots share one potential and so do all rotor points; Σ Φk = 0 fixes the difference.
MagneticState ReluctanceNetwork::gaps_only(double x, double y, const Eigen::Vector4d& magnet_mmf) const {
  const auto g = pole_conductance(x, y);
  const auto F = pole_mmf(magnet_mmf);
  double gsum = 0, gF = 0;
  for (int k = 0; k < kPoles; ++k) gsum += g[k], gF += g[k] * F[k];
  const double dpsi = -gF / gsum;
  MagneticState s;
  for (int k = 0; k < kPoles; ++k) s.pole_flux[k] = g[k] * (dpsi + F[k]);
  return s;
}

// Each magnet alone: its two poles, the back-iron and rotor segments between them, in series.
MagneticState ReluctanceNetwork::decoupled(double x, double y, const Eigen::Vector4d& magnet_mmf) const {
  const auto g = pole_conductance(x, y);
  MagneticState s;
  for (int m = 0; m < kMagnets; ++m) {
    const auto [a, b] = geometry_.magnet_poles[m];
    const double loop = 1.0 / g[a] + 1.0 / g[b] + backiron_reluctance_ + rotor_reluctance_;
    const double phi = magnet_mmf(m) / loop;
    s.pole_flux[a] = geometry_.pole_polarity[a] * phi;
    s.pole_flux[b] = geometry_.pole_polarity[b] * phi;
  }
  return s;
}

void ReluctanceNetwork::add_forces(MagneticState& s) const {
  s.force.setZero();
  for (int k = 0; k < kPoles; ++k) {
    s.flux_density[k] = s.pole_flux[k] / geometry_.pole_area;
    const double f = s.flux_density[k] * s.flux_density[k] * geometry_.pole_area / (2 * kMu0);
    s.force += f * Eigen::Vector2d(std::cos(geometry_.pole_angle[k]), std::sin(geometry_.pole_angle[k]));
  }
}

MagneticState ReluctanceNetwork::solve(double x, double y, const Eigen::Vector4d& magnet_mmf) const {
  MagneticState s = !cross_coupling_ ? decoupled(x, y, magnet_mmf)
                    : iron_          ? full_network(x, y, magnet_mmf)
                                     : gaps_only(x, y, magnet_mmf);
  add_forces(s);
  return s;
}

Eigen::Vector4d ReluctanceNetwork::magnet_flux(const MagneticState& s) const {
  Eigen::Vector4d phi;
  for (int m = 0; m < kMagnets; ++m) {
    const auto [a, b] = geometry_.magnet_poles[m];
    phi(m) = 0.5 * (geometry_.pole_polarity[a] * s.pole_flux[a] + geometry_.pole_polarity[b] * s.pole_flux[b]);
  }
  return phi;
}

Eigen::Matrix4d ReluctanceNetwork::permeance(double x, double y) const {
  Eigen::Matrix4d P;
  for (int m = 0; m < kMagnets; ++m) P.col(m) = magnet_flux(solve(x, y, Eigen::Vector4d::Unit(m)));
  return P;
}

}  // namespace ambstudio::amb
