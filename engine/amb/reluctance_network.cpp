#include "amb/reluctance_network.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace ambstudio::amb {
namespace {
constexpr int kMaxSaturationIterations = 400;
constexpr double kSaturationTolerance = 1e-10;  // relative change of every branch permeability
}  // namespace

ReluctanceNetwork::ReluctanceNetwork(const SystemParameters& p)
    : geometry_(make_geometry(p)),
      cross_coupling_(p.cross_coupling),
      iron_(p.iron_reluctance),
      saturation_(p.saturation && p.iron_reluctance),
      mu_r_(p.relative_permeability),
      b_sat_(p.saturation_flux_density),
      sharpness_(p.saturation_sharpness) {
  // Each pole carries half of its magnet's turns; a magnet links the mean of its two (signed) pole fluxes.
  for (int k = 0; k < kPoles; ++k) {
    mmf_to_poles_(k, geometry_.pole_magnet[k]) = 0.5 * geometry_.pole_polarity[k];
    linkage_(geometry_.pole_magnet[k], k) = 0.5 * geometry_.pole_polarity[k];
  }
}

double ReluctanceNetwork::permeability_at(double b) const {
  if (!saturation_) return mu_r_;
  return 1.0 + (mu_r_ - 1.0) / (1.0 + std::pow(std::abs(b) / b_sat_, sharpness_));
}

std::array<double, kIronBranches> ReluctanceNetwork::iron_areas() const {
  std::array<double, kIronBranches> a{};
  for (int k = 0; k < kPoles; ++k)
    a[k] = geometry_.pole_area, a[kPoles + k] = geometry_.backiron_area, a[2 * kPoles + k] = geometry_.rotor_area;
  return a;
}

std::array<double, kPoles> ReluctanceNetwork::pole_conductance(double x, double y, const IronPermeability& mu) const {
  std::array<double, kPoles> g{};
  for (int k = 0; k < kPoles; ++k) {
    const double gap = geometry_.gap(k, x, y);
    if (!(gap > 0))
      throw NumericalFailure("reluctance network: the rotor touches pole " + std::to_string(k + 1) +
                             " (x = " + std::to_string(x) + " m, y = " + std::to_string(y) + " m)");
    const double iron = iron_ ? geometry_.pole_length / (kMu0 * mu(k) * geometry_.pole_area) : 0.0;
    g[k] = 1.0 / (iron + gap / (kMu0 * geometry_.pole_area));
  }
  return g;
}

// Nodal analysis: back-iron nodes b0…b7 (unknowns 0…7) and rotor nodes r0…r7 (8…15); r0 is the
// reference potential, so 15 unknowns. Pole branch k: Φk = gk (ψ_bk − ψ_rk + Fk), Fk = pole MMF.
ReluctanceNetwork::Response ReluctanceNetwork::full_network(double x, double y, const IronPermeability& mu) const {
  const auto g = pole_conductance(x, y, mu);
  std::array<double, kPoles> cb{}, cr{};
  for (int k = 0; k < kPoles; ++k) {
    cb[k] = kMu0 * mu(kPoles + k) * geometry_.backiron_area / geometry_.backiron_length;
    cr[k] = kMu0 * mu(2 * kPoles + k) * geometry_.rotor_area / geometry_.rotor_length;
  }
  Eigen::Matrix<double, 16, 16> G = Eigen::Matrix<double, 16, 16>::Zero();
  auto link = [&](int a, int b, double c) {
    G(a, a) += c, G(b, b) += c, G(a, b) -= c, G(b, a) -= c;
  };
  for (int k = 0; k < kPoles; ++k) {
    link(k, 8 + k, g[k]);
    link(k, (k + 1) % kPoles, cb[k]);
    link(8 + k, 8 + (k + 1) % kPoles, cr[k]);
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
  // Branch fluxes per unit pole MMF, then per unit magnet MMF.
  Eigen::Matrix<double, kIronBranches, kPoles> T;
  for (int k = 0; k < kPoles; ++k) {
    const int n = (k + 1) % kPoles;
    T.row(k) = g[k] * (psi.row(k) - psi.row(8 + k));
    T(k, k) += g[k];
    T.row(kPoles + k) = cb[k] * (psi.row(k) - psi.row(n));
    T.row(2 * kPoles + k) = cr[k] * (psi.row(8 + k) - psi.row(8 + n));
  }
  const Eigen::Matrix<double, kIronBranches, kMagnets> per_magnet = T * mmf_to_poles_;
  return {per_magnet.topRows<kPoles>(), per_magnet};
}

// No iron: all pole roots share one potential and so do all rotor points; Σ Φk = 0 fixes the difference:
// Φk = gk (Fk − Σ gj Fj / Σ gj).
ReluctanceNetwork::Response ReluctanceNetwork::gaps_only(double x, double y) const {
  const auto g = pole_conductance(x, y, linear_permeability());
  double gsum = 0;
  for (double v : g) gsum += v;
  Eigen::Matrix<double, kPoles, kPoles> T;
  for (int k = 0; k < kPoles; ++k)
    for (int j = 0; j < kPoles; ++j) T(k, j) = g[k] * ((k == j ? 1.0 : 0.0) - g[j] / gsum);
  return {T * mmf_to_poles_, Eigen::Matrix<double, kIronBranches, kMagnets>::Zero()};
}

// Each magnet alone: its two poles and the back-iron and rotor segments between them (segment index =
// the magnet's first pole), in series.
ReluctanceNetwork::Response ReluctanceNetwork::decoupled(double x, double y, const IronPermeability& mu) const {
  const auto g = pole_conductance(x, y, mu);
  Response r{PoleResponse::Zero(), Eigen::Matrix<double, kIronBranches, kMagnets>::Zero()};
  for (int m = 0; m < kMagnets; ++m) {
    const auto [a, b] = geometry_.magnet_poles[m];
    double loop = 1.0 / g[a] + 1.0 / g[b];
    if (iron_)
      loop += geometry_.backiron_length / (kMu0 * mu(kPoles + a) * geometry_.backiron_area) +
              geometry_.rotor_length / (kMu0 * mu(2 * kPoles + a) * geometry_.rotor_area);
    r.pole(a, m) = geometry_.pole_polarity[a] / loop;
    r.pole(b, m) = geometry_.pole_polarity[b] / loop;
    r.iron(a, m) = r.pole(a, m), r.iron(b, m) = r.pole(b, m);
    r.iron(kPoles + a, m) = r.iron(2 * kPoles + a, m) = 1.0 / loop;
  }
  return r;
}

ReluctanceNetwork::Response ReluctanceNetwork::response(double x, double y, const IronPermeability& mu) const {
  return !cross_coupling_ ? decoupled(x, y, mu) : iron_ ? full_network(x, y, mu) : gaps_only(x, y);
}

IronPermeability ReluctanceNetwork::updated_permeability(const Eigen::Matrix<double, kIronBranches, 1>& flux,
                                                         const IronPermeability& previous, Relaxation& r) const {
  const auto area = iron_areas();
  IronPermeability target;
  for (int j = 0; j < kIronBranches; ++j) target(j) = permeability_at(flux(j) / area[j]);
  // Fixed-point steps in log μ: full steps while they contract (fast from a warm start), halved whenever
  // the update grows (deep saturation, where μ(B) is steep and full steps would oscillate).
  const double change = ((target.array() / previous.array()).log().abs()).maxCoeff();
  if (change > r.last_change) r.weight = std::max(r.weight / 2, 1.0 / 64);
  r.last_change = change;
  return (previous.array().log() * (1 - r.weight) + target.array().log() * r.weight).exp().matrix();
}

MagneticState ReluctanceNetwork::solve(double x, double y, const Eigen::Vector4d& magnet_mmf) const {
  IronPermeability mu = linear_permeability();
  Relaxation relax;
  for (int it = 0; it < kMaxSaturationIterations; ++it) {
    const Response r = response(x, y, mu);
    if (!saturation_) return state_from_pole_flux(r.pole * magnet_mmf);
    const IronPermeability next = updated_permeability(r.iron * magnet_mmf, mu, relax);
    const bool converged = ((next - mu).cwiseAbs().array() <= kSaturationTolerance * mu.array()).all();
    mu = next;
    if (converged) return state_from_pole_flux(response(x, y, mu).pole * magnet_mmf);
  }
  throw NumericalFailure("reluctance network: the saturating iron did not converge (flux far beyond saturation)");
}

MagneticState ReluctanceNetwork::solve_for_flux(double x, double y, const Eigen::Vector4d& phi, IronPermeability& mu,
                                                Eigen::Vector4d& mmf) const {
  Relaxation relax;
  for (int it = 0; it < kMaxSaturationIterations; ++it) {
    const Response r = response(x, y, mu);
    mmf = (linkage_ * r.pole).partialPivLu().solve(phi);
    if (!saturation_) return state_from_pole_flux(r.pole * mmf);
    const IronPermeability next = updated_permeability(r.iron * mmf, mu, relax);
    const bool converged = ((next - mu).cwiseAbs().array() <= kSaturationTolerance * mu.array()).all();
    mu = next;
    if (converged) {
      const Response f = response(x, y, mu);
      mmf = (linkage_ * f.pole).partialPivLu().solve(phi);
      return state_from_pole_flux(f.pole * mmf);
    }
  }
  throw NumericalFailure("reluctance network: the saturating iron did not converge (flux far beyond saturation)");
}

MagneticState ReluctanceNetwork::state_from_pole_flux(const PoleVector& flux) const {
  MagneticState s;
  s.pole_flux = flux;
  s.flux_density = flux / geometry_.pole_area;
  const PoleVector pull = s.flux_density.cwiseAbs2() * (geometry_.pole_area / (2 * kMu0));  // B²A/(2μ0)
  s.force = {PoleVector::Map(geometry_.pole_cos.data()).dot(pull), PoleVector::Map(geometry_.pole_sin.data()).dot(pull)};
  return s;
}

Eigen::Vector4d ReluctanceNetwork::magnet_flux(const MagneticState& s) const {
  return linkage_ * s.pole_flux;
}

Eigen::Matrix4d ReluctanceNetwork::permeance(double x, double y) const { return linkage_ * pole_response(x, y); }

}  // namespace ambstudio::amb
