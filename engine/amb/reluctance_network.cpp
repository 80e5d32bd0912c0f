#include "amb/reluctance_network.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace ambstudio::amb {
namespace {
constexpr int kMaxSaturationIterations = 400;
constexpr double kSaturationTolerance = 1e-10;  // unrelaxed relative change of every branch permeability

// Solves A X = B in place for a small symmetric positive definite A (the grounded nodal matrix) by
// Cholesky, in plain loops: Eigen's LDLT hands a 15×15 system with several right-hand sides to its
// blocked general-size kernels, which cost several times more at this size (measured with callgrind).
template <int N, int M>
void cholesky_solve_in_place(Eigen::Matrix<double, N, N>& a, Eigen::Matrix<double, N, M>& b) {
  for (int j = 0; j < N; ++j) {  // a ← L (lower triangle), a = L Lᵀ
    double d = a(j, j);
    for (int k = 0; k < j; ++k) d -= a(j, k) * a(j, k);
    a(j, j) = std::sqrt(d);
    for (int i = j + 1; i < N; ++i) {
      double v = a(i, j);
      for (int k = 0; k < j; ++k) v -= a(i, k) * a(j, k);
      a(i, j) = v / a(j, j);
    }
  }
  for (int c = 0; c < M; ++c) {
    for (int i = 0; i < N; ++i) {  // L z = b
      double v = b(i, c);
      for (int k = 0; k < i; ++k) v -= a(i, k) * b(k, c);
      b(i, c) = v / a(i, i);
    }
    for (int i = N - 1; i >= 0; --i) {  // Lᵀ x = z
      double v = b(i, c);
      for (int k = i + 1; k < N; ++k) v -= a(k, i) * b(k, c);
      b(i, c) = v / a(i, i);
    }
  }
}
}  // namespace

ReluctanceNetwork::ReluctanceNetwork(const SystemParameters& p)
    : geometry_(make_geometry(p)),
      cross_coupling_(p.cross_coupling),
      iron_(p.iron_reluctance),
      saturation_(p.saturation && p.iron_reluctance),
      mu_r_(p.relative_permeability),
      b_sat_(p.saturation_flux_density),
      sharpness_(p.saturation_sharpness),
      integer_sharpness_(sharpness_ == std::round(sharpness_) && sharpness_ <= 16 ? int(sharpness_) : 0) {
  // Each pole carries half of its magnet's turns; a magnet links the mean of its two (signed) pole fluxes.
  for (int k = 0; k < kPoles; ++k) {
    pull_x_(k) = geometry_.pole_cos[k] / (2 * kMu0 * geometry_.pole_area);
    pull_y_(k) = geometry_.pole_sin[k] / (2 * kMu0 * geometry_.pole_area);
    mmf_to_poles_(k, geometry_.pole_magnet[k]) = 0.5 * geometry_.pole_polarity[k];
    linkage_(geometry_.pole_magnet[k], k) = 0.5 * geometry_.pole_polarity[k];
  }
}

// (|B|/B_sat)^n, by multiplication for an integer n (the default 6): std::pow was ≈ 10 % of a saturated run.
double ReluctanceNetwork::saturation_ratio_power(double b) const {
  const double r = std::abs(b) / b_sat_;
  if (integer_sharpness_ <= 0) return std::pow(r, sharpness_);
  double p = 1;
  for (int k = 0; k < integer_sharpness_; ++k) p *= r;
  return p;
}

double ReluctanceNetwork::permeability_at(double b) const {
  if (!saturation_) return mu_r_;
  return 1.0 + (mu_r_ - 1.0) / (1.0 + saturation_ratio_power(b));
}

double ReluctanceNetwork::differential_permeability_at(double b) const {
  if (!saturation_) return mu_r_;
  const double s = saturation_ratio_power(b), mu = permeability_at(b);
  // −B μ'(B) = (μr − 1) n s / (1 + s)², s = (|B|/B_sat)^n.
  return mu * mu / (mu + (mu_r_ - 1.0) * sharpness_ * s / ((1 + s) * (1 + s)));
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
// reference potential, so 15 unknowns. Pole branch k: Φk = gk (ψ_bk − ψ_rk + Fk), Fk = pole MMF. The
// branch fluxes for M source patterns: column c of `sources` is the MMF of each pole branch.
template <int M>
Eigen::Matrix<double, kIronBranches, M> ReluctanceNetwork::full_network_fluxes(
    double x, double y, const IronPermeability& mu, const Eigen::Matrix<double, kPoles, M>& sources) const {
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
  // A pole's source pushes flux out of b_k into the pole.
  Eigen::Matrix<double, 16, M> rhs = Eigen::Matrix<double, 16, M>::Zero();
  for (int k = 0; k < kPoles; ++k) rhs.row(k) = -g[k] * sources.row(k), rhs.row(8 + k) = g[k] * sources.row(k);
  // Ground r0: drop row and column 8.
  const int keep[15] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15};
  Eigen::Matrix<double, 15, 15> Gr;
  Eigen::Matrix<double, 15, M> psi_r;
  for (int i = 0; i < 15; ++i) {
    psi_r.row(i) = rhs.row(keep[i]);
    for (int j = 0; j < 15; ++j) Gr(i, j) = G(keep[i], keep[j]);
  }
  cholesky_solve_in_place(Gr, psi_r);
  Eigen::Matrix<double, 16, M> psi = Eigen::Matrix<double, 16, M>::Zero();
  for (int i = 0; i < 15; ++i) psi.row(keep[i]) = psi_r.row(i);
  Eigen::Matrix<double, kIronBranches, M> flux;
  for (int k = 0; k < kPoles; ++k) {
    const int n = (k + 1) % kPoles;
    flux.row(k) = g[k] * (psi.row(k) - psi.row(8 + k) + sources.row(k));
    flux.row(kPoles + k) = cb[k] * (psi.row(k) - psi.row(n));
    flux.row(2 * kPoles + k) = cr[k] * (psi.row(8 + k) - psi.row(8 + n));
  }
  return flux;
}

ReluctanceNetwork::Response ReluctanceNetwork::full_network(double x, double y, const IronPermeability& mu) const {
  const Eigen::Matrix<double, kIronBranches, kMagnets> per_magnet = full_network_fluxes(x, y, mu, mmf_to_poles_);
  return {per_magnet.topRows<kPoles>(), per_magnet};
}

// The gap reluctance of pole k changes by δR_k = δgap_k/(μ0 A) with the rotor (∂gap_k/∂x = −cos, ∂/∂y =
// −sin); in the network (branch law Φk = g_k (ψ_bk − ψ_rk + Fk − δR_k Φk)) that is an extra pole source
// c_k Φk δx, c_k = cos/(μ0 A) (sin for y). With Q_p the pole fluxes per unit pole source and Q_m = Q_p ·
// (sources per unit magnet MMF):
//   fixed MMFs:          ∂Q_m = Q_p diag(c) Q_m,  P = L Q_m,  ∂P⁻¹ = −P⁻¹ L ∂Q_m P⁻¹;
//   fixed magnet fluxes: δF = −P⁻¹ L Q_p s,  δΦ = Q_m δF + Q_p s,  s = c ∘ Φ.
ReluctanceNetwork::Linearization ReluctanceNetwork::linearize(double x, double y, const IronPermeability& mu,
                                                              const PoleVector& pole_flux) const {
  const Eigen::Matrix<double, kPoles, kPoles> q_pole =
      full_network_fluxes<kPoles>(x, y, mu, Eigen::Matrix<double, kPoles, kPoles>::Identity()).topRows<kPoles>();
  const PoleResponse q_magnet = q_pole * mmf_to_poles_;
  const Eigen::Matrix4d pinv = (linkage_ * q_magnet).inverse();
  Linearization l;
  l.m << pinv, q_magnet * pinv;
  for (int axis = 0; axis < 2; ++axis) {
    const PoleVector c = PoleVector::Map(axis == 0 ? geometry_.pole_cos.data() : geometry_.pole_sin.data()) /
                         (kMu0 * geometry_.pole_area);
    const PoleResponse dq = q_pole * c.asDiagonal() * q_magnet;
    const Eigen::Matrix4d dpinv = -pinv * (linkage_ * dq) * pinv;
    (axis == 0 ? l.mx : l.my) << dpinv, dq * pinv + q_magnet * dpinv;
    const PoleVector source = c.cwiseProduct(pole_flux);
    const Eigen::Vector4d dmmf = -pinv * (linkage_ * (q_pole * source));
    l.tangent.col(axis) << dmmf, q_magnet * dmmf + q_pole * source;
  }
  return l;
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

ReluctanceNetwork::IronFluxDensity ReluctanceNetwork::flux_density(const Eigen::Matrix<double, kIronBranches, 1>& flux) const {
  const auto area = iron_areas();
  return flux.cwiseQuotient(IronFluxDensity::Map(area.data()));
}

IronPermeability ReluctanceNetwork::updated_permeability(const IronFluxDensity& b, const IronPermeability& previous,
                                                         Relaxation& r) const {
  IronPermeability target;
  for (int j = 0; j < kIronBranches; ++j) target(j) = permeability_at(b(j));
  // Relaxed fixed-point steps in log μ, μ ← μ + w·d with d = log μ(B) − log μ. Near saturation μ(B) is
  // steep and the plain map's slope λ approaches −1 (the iterates flip between two states). The ratio of
  // successive steps, ρ = d_k·d_{k−1}/|d_{k−1}|² = 1 + (λ − 1)·w, estimates λ; w = 1/(1 − λ) = w/(1 − ρ)
  // removes it (an Aitken-type secant weight). In the linear range λ ≈ 0 and w returns to 1.
  const IronPermeability update = (target.array() / previous.array()).log().matrix();
  const double last = r.last_update.squaredNorm();
  if (last > 0) {
    const double rho = update.dot(r.last_update) / last;
    r.weight = std::clamp(rho < 1 ? r.weight / (1 - rho) : r.weight / 2, 1.0 / 64, 1.0);
  }
  r.last_update = update;
  return (previous.array().log() + r.weight * update.array()).exp().matrix();
}

MagneticState ReluctanceNetwork::solve(double x, double y, const Eigen::Vector4d& magnet_mmf) const {
  IronPermeability mu = linear_permeability();
  Relaxation relax;
  for (int it = 0; it < kMaxSaturationIterations; ++it) {
    const Response r = response(x, y, mu);
    if (!saturation_) return state_from_pole_flux(r.pole * magnet_mmf);
    const IronPermeability next = updated_permeability(flux_density(r.iron * magnet_mmf), mu, relax);
    // Converged: the permeabilities this solution used are those of its own flux densities to within the
    // tolerance (the unrelaxed step), so it is returned as it is.
    const bool converged = relax.last_update.cwiseAbs().maxCoeff() <= kSaturationTolerance;
    mu = next;
    if (converged) return state_from_pole_flux(r.pole * magnet_mmf);
  }
  throw NumericalFailure("reluctance network: the saturating iron did not converge (flux far beyond saturation)");
}

MagneticState ReluctanceNetwork::solve_for_flux(double x, double y, const Eigen::Vector4d& phi, IronPermeability& mu,
                                                Eigen::Vector4d& mmf, IronFluxDensity* iron_flux_density) const {
  Relaxation relax;
  for (int it = 0; it < kMaxSaturationIterations; ++it) {
    const Response r = response(x, y, mu);
    mmf = (linkage_ * r.pole).partialPivLu().solve(phi);
    const IronFluxDensity b = flux_density(r.iron * mmf);
    bool converged = !saturation_;
    if (saturation_) {
      const IronPermeability next = updated_permeability(b, mu, relax);
      converged = relax.last_update.cwiseAbs().maxCoeff() <= kSaturationTolerance;  // as in solve()
      mu = next;
    }
    if (converged) {
      if (iron_flux_density) *iron_flux_density = b;
      return state_from_pole_flux(r.pole * mmf);
    }
  }
  throw NumericalFailure("reluctance network: the saturating iron did not converge (flux far beyond saturation)");
}

MagneticState ReluctanceNetwork::state_from_pole_flux(const PoleVector& flux) const {
  MagneticState s;
  s.pole_flux = flux;
  s.flux_density = flux / geometry_.pole_area;
  s.force = force(flux);
  return s;
}

Eigen::Vector4d ReluctanceNetwork::magnet_flux(const MagneticState& s) const {
  return linkage_ * s.pole_flux;
}

ReluctanceNetwork::FluxMap ReluctanceNetwork::flux_map(double x, double y, const IronPermeability& mu) const {
  const PoleResponse q = response(x, y, mu).pole;
  const Eigen::Matrix4d pinv = (linkage_ * q).inverse();
  FluxMap m;
  m << pinv, q * pinv;
  return m;
}

IronPermeability ReluctanceNetwork::differential_permeability(const IronFluxDensity& b) const {
  IronPermeability d;
  for (int j = 0; j < kIronBranches; ++j) d(j) = differential_permeability_at(b(j));
  return d;
}

Eigen::Matrix4d ReluctanceNetwork::permeance(double x, double y) const { return linkage_ * pole_response(x, y); }

}  // namespace ambstudio::amb
