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
  // Each pole carries half of its magnet's turns; a magnet links the mean of its two (signed) pole fluxes.
  for (int k = 0; k < kPoles; ++k) {
    mmf_to_poles_(k, geometry_.pole_magnet[k]) = 0.5 * geometry_.pole_polarity[k];
    linkage_(geometry_.pole_magnet[k], k) = 0.5 * geometry_.pole_polarity[k];
  }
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
// reference potential, so 15 unknowns. Pole branch k: Φk = gk (ψ_bk − ψ_rk + Fk), Fk = pole MMF.
ReluctanceNetwork::PoleResponse ReluctanceNetwork::full_network(double x, double y) const {
  const auto g = pole_conductance(x, y);
  Eigen::Matrix<double, 16, 16> G = Eigen::Matrix<double, 16, 16>::Zero();
  auto link = [&](int a, int b, double c) {
    G(a, a) += c, G(b, b) += c, G(a, b) -= c, G(b, a) -= c;
  };
  for (int k = 0; k < kPoles; ++k) {
    link(k, 8 + k, g[k]);
    link(k, (k + 1) % kPoles, 1.0 / backiron_reluctance_);
    link(8 + k, 8 + (k + 1) % kPoles, 1.0 / rotor_reluctance_);
  }
  // Right-hand sides for unit pole MMFs: the source pushes flux out of b_k into the pole.
  Eigen::Matrix<double, 16, kPoles> rhs = Eigen::Matrix<double, 16, kPoles>::Zero();
  for (int k = 0; k < kPoles; ++k) rhs(k, k) = -g[k], rhs(8 + k, k) = g[k];
  // Ground r0: drop row and column 8.
  const int keep[15] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15};
  Eigen::Matrix<double, 15, 15> Gr;
  Eigen::Matrix<double, 15, kPoles> Br;
  for (int i = 0; i < 15; ++i) {
    Br.row(i) = rhs.row(keep[i]);
    for (int j = 0; j < 15; ++j) Gr(i, j) = G(keep[i], keep[j]);
  }
  const Eigen::Matrix<double, 15, kPoles> psi_r = Gr.ldlt().solve(Br);
  Eigen::Matrix<double, 16, kPoles> psi = Eigen::Matrix<double, 16, kPoles>::Zero();
  for (int i = 0; i < 15; ++i) psi.row(keep[i]) = psi_r.row(i);
  // Pole fluxes per unit pole MMF, then per unit magnet MMF.
  Eigen::Matrix<double, kPoles, kPoles> T;
  for (int k = 0; k < kPoles; ++k) T.row(k) = g[k] * (psi.row(k) - psi.row(8 + k));
  T.diagonal() += Eigen::Map<const Eigen::Matrix<double, kPoles, 1>>(g.data());
  return T * mmf_to_poles_;
}

// No iron: all pole roots share one potential and so do all rotor points; Σ Φk = 0 fixes the difference:
// Φk = gk (Fk − Σ gj Fj / Σ gj).
ReluctanceNetwork::PoleResponse ReluctanceNetwork::gaps_only(double x, double y) const {
  const auto g = pole_conductance(x, y);
  double gsum = 0;
  for (double v : g) gsum += v;
  Eigen::Matrix<double, kPoles, kPoles> T;
  for (int k = 0; k < kPoles; ++k)
    for (int j = 0; j < kPoles; ++j) T(k, j) = g[k] * ((k == j ? 1.0 : 0.0) - g[j] / gsum);
  return T * mmf_to_poles_;
}

// Each magnet alone: its two poles, the back-iron and rotor segments between them, in series.
ReluctanceNetwork::PoleResponse ReluctanceNetwork::decoupled(double x, double y) const {
  const auto g = pole_conductance(x, y);
  PoleResponse Q = PoleResponse::Zero();
  for (int m = 0; m < kMagnets; ++m) {
    const auto [a, b] = geometry_.magnet_poles[m];
    const double loop = 1.0 / g[a] + 1.0 / g[b] + backiron_reluctance_ + rotor_reluctance_;
    Q(a, m) = geometry_.pole_polarity[a] / loop;
    Q(b, m) = geometry_.pole_polarity[b] / loop;
  }
  return Q;
}

ReluctanceNetwork::PoleResponse ReluctanceNetwork::pole_response(double x, double y) const {
  return !cross_coupling_ ? decoupled(x, y) : iron_ ? full_network(x, y) : gaps_only(x, y);
}

MagneticState ReluctanceNetwork::state_from_pole_flux(const Eigen::Matrix<double, kPoles, 1>& flux) const {
  MagneticState s;
  for (int k = 0; k < kPoles; ++k) {
    s.pole_flux[k] = flux(k);
    s.flux_density[k] = flux(k) / geometry_.pole_area;
    const double f = s.flux_density[k] * s.flux_density[k] * geometry_.pole_area / (2 * kMu0);
    s.force += f * Eigen::Vector2d(geometry_.pole_cos[k], geometry_.pole_sin[k]);
  }
  return s;
}

MagneticState ReluctanceNetwork::solve(double x, double y, const Eigen::Vector4d& magnet_mmf) const {
  return state_from_pole_flux(pole_response(x, y) * magnet_mmf);
}

Eigen::Vector4d ReluctanceNetwork::magnet_flux(const MagneticState& s) const {
  return linkage_ * Eigen::Map<const Eigen::Matrix<double, kPoles, 1>>(s.pole_flux.data());
}

Eigen::Matrix4d ReluctanceNetwork::permeance(double x, double y) const { return linkage_ * pole_response(x, y); }

}  // namespace ambstudio::amb
