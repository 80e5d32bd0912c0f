#include "lti/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/errors.hpp"

namespace ambstudio::lti {
namespace {

void sort_complex(std::vector<std::complex<double>>& v) {
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
}

std::vector<std::complex<double>> square_zeros(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                               const Eigen::MatrixXd& C, const Eigen::MatrixXd& D) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd P(n + m, n + m), E = Eigen::MatrixXd::Zero(n + m, n + m);
  P << A, B, C, D;
  E.topLeftCorner(n, n).setIdentity();
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> qz(P, E, false);
  if (qz.info() != Eigen::Success) throw NumericalFailure("transmission_zeros: QZ iteration did not converge");
  const double scale = std::max(1.0, P.norm());
  const double tol = 1e3 * std::numeric_limits<double>::epsilon() * scale;
  std::vector<std::complex<double>> z;
  for (Eigen::Index i = 0; i < n + m; ++i) {
    const double beta = qz.betas()(i);
    if (std::abs(beta) > tol) z.push_back(qz.alphas()(i) / beta);
  }
  return z;
}

}  // namespace

StateSpace balanced_realization(const StateSpace& sys) {
  Eigen::MatrixXd A = sys.A();
  const Eigen::Index n = A.rows();
  Eigen::VectorXd t = Eigen::VectorXd::Ones(n);  // T = diag(t)
  for (bool done = false; !done;) {
    done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i)), r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i));
      if (c == 0 || r == 0) continue;
      const double s = c + r;
      double f = 1;
      while (c < r / 2) f *= 2, c *= 4;
      while (c > r * 2) f /= 2, c /= 4;
      if ((c + r) / f < 0.95 * s) {
        done = false;
        A.row(i) /= f;
        A.col(i) *= f;
        t(i) *= f;
      }
    }
  }
  StateSpace b(A, t.cwiseInverse().asDiagonal() * sys.B(), sys.C() * t.asDiagonal(), sys.D(), sys.Ts());
  b.set_inputs(sys.inputs());
  b.set_outputs(sys.outputs());
  b.set_states(sys.states());
  b.meta = sys.meta;
  return b;
}

std::vector<std::complex<double>> poles(const StateSpace& sys) {
  if (sys.num_states() == 0) return {};
  Eigen::EigenSolver<Eigen::MatrixXd> es(balanced_realization(sys).A(), false);
  if (es.info() != Eigen::Success) throw NumericalFailure("poles: eigenvalue iteration did not converge");
  std::vector<std::complex<double>> p(es.eigenvalues().begin(), es.eigenvalues().end());
  sort_complex(p);
  return p;
}

std::vector<std::complex<double>> transmission_zeros(const StateSpace& sys) {
  const int p = sys.num_outputs(), m = sys.num_inputs();
  if (sys.num_states() == 0) return {};
  std::vector<std::complex<double>> z;
  if (p == m) {
    z = square_zeros(sys.A(), sys.B(), sys.C(), sys.D());
  } else {
    // Squaring down keeps every true zero and adds spurious ones that depend on the projection;
    // two independent projections agree only on the true zeros.
    std::mt19937_64 rng(20261212);
    std::normal_distribution<double> g;
    const int k = std::min(p, m);
    auto projected = [&]() {
      Eigen::MatrixXd W = Eigen::MatrixXd::NullaryExpr(k, std::max(p, m), [&]() { return g(rng); });
      return p > m ? square_zeros(sys.A(), sys.B(), W * sys.C(), W * sys.D())
                   : square_zeros(sys.A(), sys.B() * W.transpose(), sys.C(), sys.D() * W.transpose());
    };
    const auto z1 = projected(), z2 = projected();
    for (auto a : z1)
      for (auto b : z2)
        if (std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(a))) {
          z.push_back(0.5 * (a + b));
          break;
        }
  }
  sort_complex(z);
  return z;
}

Eigen::MatrixXd dc_gain(const StateSpace& sys) {
  if (sys.num_states() == 0) return sys.D();
  const Eigen::Index n = sys.num_states();
  const std::vector<std::complex<double>> p = poles(sys);
  double size = 1;
  for (const auto& z : p) size = std::max(size, std::abs(z));
  for (const auto& z : p)  // the singularity judged on the poles, not on pivots of a badly scaled I − A
    if (sys.is_discrete() ? std::abs(z - 1.0) < 1e-10 : std::abs(z) < 1e-10 * size)
      throw NumericalFailure(std::string("dc_gain: the system has a pole at ") + (sys.is_discrete() ? "z = 1" : "s = 0") +
                             " (integrator); its steady-state gain is infinite");
  const StateSpace b = balanced_realization(sys);
  const Eigen::MatrixXd M = sys.is_discrete() ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n) - b.A())
                                              : Eigen::MatrixXd(-b.A());
  return sys.D() + b.C() * M.partialPivLu().solve(b.B());
}

double spectral_abscissa(const StateSpace& sys) {
  const auto p = poles(sys);
  double r = sys.is_discrete() ? 0.0 : -std::numeric_limits<double>::infinity();
  for (auto z : p) r = std::max(r, sys.is_discrete() ? std::abs(z) : z.real());
  return r;
}

bool is_stable(const StateSpace& sys, double tolerance) {
  const double r = spectral_abscissa(sys);
  return sys.is_discrete() ? r < 1.0 - tolerance : r < -tolerance;
}

}  // namespace ambstudio::lti
