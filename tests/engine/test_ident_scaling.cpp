// Identification does not depend on the units of the data (engine/ident/signal_scaling.hpp). Each test names
// its reference: the same estimate on the data in other units (scale invariance: the model must be the
// first one with its inputs and outputs rescaled), or the known system that generated noise-free data (its
// closed-form poles and an exact fit).
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <fstream>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "ident/data_diagnosis.hpp"
#include "daisy_data.hpp"
#include "ident/identify.hpp"
#include "ident/pem.hpp"
#include "ident/signal_scaling.hpp"
#include "invalid_input.hpp"
#include "lti/analysis.hpp"
#include "lti/frequency_response.hpp"
#include "lti/simulate.hpp"

using namespace ambstudio;
using namespace ambstudio::ident;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

MatrixXd gaussian(Index r, Index c, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  return MatrixXd::NullaryExpr(r, c, [&] { return g(rng); });
}

using ambstudio::testing::read_daisy;

// Largest distance from a pole of `a` to the nearest unused pole of `b` (the poles lie in or near the unit
// disk, so this is also the error relative to the unit circle).
double pole_distance(const std::vector<std::complex<double>>& a, std::vector<std::complex<double>> b) {
  double worst = 0;
  for (const auto& p : a) {
    const auto it =
        std::min_element(b.begin(), b.end(), [&](auto x, auto y) { return std::abs(x - p) < std::abs(y - p); });
    worst = std::max(worst, std::abs(*it - p));
    b.erase(it);
  }
  return worst;
}

// H must be G for inputs u·du and outputs y·dy, i.e. Dy G Du⁻¹: the largest error of each entry over the
// frequency grid relative to that entry's largest magnitude (the entries differ by up to 10¹²), the worst entry.
double scaled_response_error(const lti::StateSpace& g, const lti::StateSpace& h, const VectorXd& du,
                             const VectorXd& dy) {
  const auto f = lti::logspace_hz(1e-3, 0.49, 100);
  const auto G = lti::frequency_response(g, f), H = lti::frequency_response(h, f);
  double worst = 0;
  for (Index i = 0; i < dy.size(); ++i)
    for (Index j = 0; j < du.size(); ++j) {
      double error = 0, size = 0;
      for (size_t k = 0; k < f.size(); ++k) {
        const std::complex<double> expected = dy(i) * G.values[k](i, j) / du(j);
        error = std::max(error, std::abs(H.values[k](i, j) - expected)), size = std::max(size, std::abs(expected));
      }
      worst = std::max(worst, error / size);
    }
  return worst;
}

IdentificationData rescaled(const IdentificationData& d, const VectorXd& du, const VectorXd& dy) {
  IdentificationData r = d;
  r.u = d.u * du.asDiagonal();
  r.y = d.y * dy.asDiagonal();
  return r;
}

struct MethodRun {
  Method method;
  PemFocus focus;
  const char* name;
};

const std::vector<MethodRun> kRuns = {{Method::N4sid, PemFocus::Prediction, "n4sid"},
                                      {Method::Moesp, PemFocus::Prediction, "moesp"},
                                      {Method::Pem, PemFocus::Prediction, "pem prediction"},
                                      {Method::Pem, PemFocus::Simulation, "pem simulation"},
                                      {Method::Arx, PemFocus::Prediction, "arx"}};

// A 2×2 ARX system in closed form: y[t] + a1 y[t−1] + a2 y[t−2] = b1 u[t−1] + b2 u[t−2], y in metres,
// u in amperes (b ≈ 10⁻⁶ m/A). Its poles are the eigenvalues of the block companion matrix [−a1 −a2; I 0].
struct KnownArx {
  MatrixXd a1{2, 2}, a2{2, 2}, b1{2, 2}, b2{2, 2};
  KnownArx() {
    a1 << -1.5, 0.2, -0.1, -1.2;
    a2 << 0.7, -0.05, 0.08, 0.5;
    b1 << 2e-6, 0.5e-6, -0.3e-6, 1e-6;
    b2 << 1e-6, -0.4e-6, 0.6e-6, 0.8e-6;
  }
  std::vector<std::complex<double>> poles() const {
    MatrixXd companion = MatrixXd::Zero(4, 4);
    companion << -a1, -a2, MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 2);
    const Eigen::VectorXcd ev = Eigen::EigenSolver<MatrixXd>(companion).eigenvalues();
    return {ev.data(), ev.data() + ev.size()};
  }
  MatrixXd simulate(const MatrixXd& u) const {
    MatrixXd y = MatrixXd::Zero(u.rows(), 2);
    for (Index t = 2; t < u.rows(); ++t)
      y.row(t) = (-a1 * y.row(t - 1).transpose() - a2 * y.row(t - 2).transpose() + b1 * u.row(t - 1).transpose() +
                  b2 * u.row(t - 2).transpose())
                     .transpose();
    return y;
  }
};

}  // namespace

// Reference: the same identification on the data in their original units. The CD player arm (DaISy, 2 inputs,
// 2 outputs, real measured data) is identified as is and with input 1 × 10⁻⁶ and output 2 × 10⁶: every method
// must give the same poles, the same fit % per output, and the first model's response rescaled by the
// factors. The workaround this replaces had to scale by hand because these numbers moved.
TEST(SignalScaling, IdentificationIsInvariantToTheUnitsOfTheData) {
  const MatrixXd cd = read_daisy("CD_player_arm.dat");
  if (cd.rows() == 0) GTEST_SKIP() << "DaISy data not found under " << AMBSTUDIO_SHARED_DATA;
  const Index N = cd.rows(), half = N / 2;
  const IdentificationData original{cd.leftCols(2), cd.rightCols(2), 1.0, {"u1", "u2"}, {"y1", "y2"}};
  VectorXd du(2), dy(2);
  du << 1e-6, 1.0;
  dy << 1.0, 1e6;
  const IdentificationData other = rescaled(original, du, dy);
  for (const MethodRun& run : kRuns) {
    SCOPED_TRACE(run.name);
    IdentificationRequest r;
    r.method = run.method, r.focus = run.focus, r.order = run.method == Method::Arx ? 2 : 4, r.block_rows = 8;
    const IdentificationResult a = identify(original.slice(0, half), original.slice(half, N), r);
    const IdentificationResult b = identify(other.slice(0, half), other.slice(half, N), r);
    ASSERT_EQ(a.order, b.order);
    const double poles = pole_distance(lti::poles(a.model.plant), lti::poles(b.model.plant));
    const double fit = (a.validation.fit_percent - b.validation.fit_percent).cwiseAbs().maxCoeff();
    const double r2 = (a.validation.r2 - b.validation.r2).cwiseAbs().maxCoeff();
    const double response = scaled_response_error(a.model.plant, b.model.plant, du, dy);
    std::printf(
        "%s: fit %.4f / %.4f %% (other units %.4f / %.4f); pole distance %.1e, fit difference %.1e, response %.1e\n",
        run.name, a.validation.fit_percent(0), a.validation.fit_percent(1), b.validation.fit_percent(0),
        b.validation.fit_percent(1), poles, fit, response);
    EXPECT_LT(poles, 1e-6);
    EXPECT_LT(fit, 1e-6);  // percentage points
    EXPECT_LT(r2, 1e-8);
    EXPECT_LT(response, 1e-6);
    EXPECT_EQ(a.stable, b.stable);
    // The singular values (order choice) are those of the scaled signals, the same in any units.
    ASSERT_EQ(a.singular_values.size(), b.singular_values.size());
    if (a.singular_values.size() > 0) {
      EXPECT_LT(((a.singular_values - b.singular_values).array() / a.singular_values.array()).abs().maxCoeff(), 1e-6);
    }
    if (a.loss_before) {
      EXPECT_NEAR(*a.loss_after / *b.loss_after, 1.0, 1e-6);
    }
  }
}

// Smooth random inputs (first-order low-pass of white noise, pole 0.999, unit spread), as a record sampled far
// above its bandwidth (the GUI's Quick start: 20 kHz, a sweep up to 200 Hz), column j scaled by spread(j).
MatrixXd smooth_inputs(Index N, const VectorXd& spread, std::uint64_t seed) {
  MatrixXd u = gaussian(N, spread.size(), seed);
  const double rho = 0.999;
  for (Index t = 1; t < N; ++t) u.row(t) = rho * u.row(t - 1) + std::sqrt(1 - rho * rho) * u.row(t);
  return u * spread.asDiagonal();
}

// Reference: the known ARX system above in closed form — its poles, its transfer matrix A(z)⁻¹B(z), and
// noise-free outputs, which an exact model fits 100 %. Outputs in metres (≈ 10⁻⁶) beside inputs in amperes.
// (1) both inputs ≈ 1 A; (2) one axis hardly excited, 10⁻⁹ A beside 0.5 A, as the Quick start's u_x and u_y.
// Before the estimators scaled their signals, (1) identified already (fit 100 %), but in (2) N4SID, MOESP and
// PEM refused the inputs as "not persistently exciting" (engine/ident/README.md, "Signal scaling"). Each
// input's channel is checked on its own: the 10⁻⁹ A input adds only 10⁻¹⁵ m to the outputs, so the fit %
// alone would not notice a lost channel.
TEST(SignalScaling, MetresBesideAmperesFromAKnownSystemFitAbove95Percent) {
  const KnownArx sys;
  const Index N = 4000;
  const double Ts = 1e-4;
  const auto f = lti::logspace_hz(1e-3 / Ts, 0.49 / Ts, 60);
  for (const auto& [label, spread] : {std::pair{"1 A, 1 A", VectorXd::Ones(2).eval()},
                                      std::pair{"1e-9 A, 0.5 A", (VectorXd(2) << 1e-9, 0.5).finished()}}) {
    const MatrixXd u = smooth_inputs(N, spread, 21);
    const MatrixXd y = sys.simulate(u);
    ASSERT_LT(y.cwiseAbs().maxCoeff(), 1e-4);  // metres, as a magnetic bearing's air gap
    const IdentificationData all{u, y, Ts, {"i_x", "i_y"}, {"x", "y"}};
    for (const MethodRun& run : kRuns) {
      SCOPED_TRACE(std::string(label) + ": " + run.name);
      IdentificationRequest r;
      r.method = run.method, r.focus = run.focus, r.order = run.method == Method::Arx ? 2 : 4;
      const IdentificationResult res = identify(all.slice(0, N / 2), all.slice(N / 2, N), r);
      const double poles = pole_distance(sys.poles(), lti::poles(res.model.plant));
      // Per input channel: max over frequency of |Ĝ_ij − G_ij| / max |G_ij|,
      // G = (I + a1 z⁻¹ + a2 z⁻²)⁻¹ (b1 z⁻¹ + b2 z⁻²).
      const auto H = lti::frequency_response(res.model.plant, f);
      Eigen::Array22d error = Eigen::Array22d::Zero(), size = Eigen::Array22d::Zero();
      for (size_t k = 0; k < f.size(); ++k) {
        const std::complex<double> zi = std::exp(std::complex<double>(0, -2 * M_PI * f[k] * Ts));  // z⁻¹
        const Eigen::MatrixXcd G = (Eigen::MatrixXcd::Identity(2, 2) + zi * sys.a1 + zi * zi * sys.a2).inverse() *
                                   (zi * sys.b1 + zi * zi * sys.b2).cast<std::complex<double>>();
        error = error.max((H.values[k] - G).array().abs()), size = size.max(G.array().abs());
      }
      const Eigen::Array22d relative = error / size;
      std::printf(
          "%s, %s: validation fit %.6f / %.6f %%, pole error %.1e, response error of input 1 %.1e, input 2 %.1e\n",
          label, run.name, res.validation.fit_percent(0), res.validation.fit_percent(1), poles,
          relative.col(0).maxCoeff(), relative.col(1).maxCoeff());
      EXPECT_GT(res.validation.fit_percent.minCoeff(), 95.0);
      EXPECT_LT(poles, 1e-6);
      // The 10⁻⁹ A input's share of the outputs is ≈ 10⁻⁹ of them, so the data hold its response only to about
      // ε/10⁻⁹ ≈ 2·10⁻⁷ (measured 4·10⁻⁸ … 1.5·10⁻⁶): 10⁻⁵ for that channel, 10⁻⁶ for the others.
      for (Index j = 0; j < 2; ++j)
        EXPECT_LT(relative.col(j).maxCoeff(), spread(j) < 1e-6 ? 1e-5 : 1e-6) << "input " << j + 1;
      EXPECT_TRUE(res.stable);
    }
  }
}

// Reference: as above, the known system (LTI by construction: an exact fitted model has R² = 1), on the
// Quick start's configuration: controller outputs of 10⁻⁹ A on one axis beside 0.5 A on the other, smooth,
// positions of 10⁻⁶ m. "Is this data LTI?" must fit its N4SID model and measure R² (it reported the inputs as
// not persistently exciting before the estimators scaled their signals).
TEST(SignalScaling, DiagnosisMeasuresLinearityOfDataInMetresAndAmperes) {
  const KnownArx sys;
  const MatrixXd u = smooth_inputs(4000, (VectorXd(2) << 1e-9, 0.5).finished(), 21);  // the inputs of the test above
  const IdentificationData d{u, sys.simulate(u), 5e-5, {"u_x", "u_y"}, {"x", "y"}};
  const DataDiagnosis diag = diagnose(d, std::nullopt);
  std::printf("diagnosis: %s; R² %.8f (x %.8f, y %.8f)\n", diag.linearity.description.c_str(), diag.linearity.r2_all,
              diag.linearity.r2.size() > 0 ? diag.linearity.r2(0) : 0.0,
              diag.linearity.r2.size() > 1 ? diag.linearity.r2(1) : 0.0);
  ASSERT_TRUE(diag.linearity.measured) << diag.linearity.reason;
  EXPECT_GT(diag.linearity.r2.minCoeff(), 0.999);
  EXPECT_TRUE(diag.linear);
}

// Reference: the same refinement in the original units (as above), for the covariance PEM reports: in units
// where input j is × du_j and output i × dy_i, the entries are B_ij / du_j, dy_i C_ij, K_ij / dy_j (A and x0
// unchanged), so the covariance must be the first one with rows and columns multiplied by those factors.
TEST(SignalScaling, PemCovarianceIsInTheUnitsOfTheData) {
  const MatrixXd cd = read_daisy("CD_player_arm.dat");
  if (cd.rows() == 0) GTEST_SKIP() << "DaISy data not found under " << AMBSTUDIO_SHARED_DATA;
  const Index N = cd.rows() / 2, n = 4, m = 2, p = 2;
  VectorXd du(2), dy(2);
  du << 1e-6, 1.0;
  dy << 1.0, 1e6;
  const MatrixXd u = cd.topLeftCorner(N, 2), y = cd.block(0, 2, N, 2);
  const MatrixXd u2 = u * du.asDiagonal(), y2 = y * dy.asDiagonal();
  SubspaceOptions so;
  so.order = n;
  const PemResult a = pem_refine(subspace_identify(u, y, 1.0, so).model, u, y, false);
  const PemResult b = pem_refine(subspace_identify(u2, y2, 1.0, so).model, u2, y2, false);
  ASSERT_GT(a.covariance.size(), 0) << a.covariance_note;
  ASSERT_EQ(a.covariance.rows(), n * n + n * m + p * n + n * p + n);  // vec A, B, C, K, x0 (prediction focus)
  VectorXd f = VectorXd::Ones(a.covariance.rows());
  for (Index j = 0; j < m; ++j) f.segment(n * n + j * n, n).setConstant(1 / du(j));  // B, column-major
  for (Index c = 0; c < n; ++c)
    for (Index i = 0; i < p; ++i) f(n * n + n * m + c * p + i) = dy(i);                              // C
  for (Index j = 0; j < p; ++j) f.segment(n * n + n * m + p * n + j * n, n).setConstant(1 / dy(j));  // K
  const VectorXd sd = a.covariance.diagonal().cwiseSqrt();
  double worst = 0;
  for (Index k = 0; k < f.size(); ++k)
    for (Index l = 0; l < f.size(); ++l)
      worst = std::max(worst, std::abs(b.covariance(k, l) - f(k) * f(l) * a.covariance(k, l)) /
                                  (std::abs(f(k) * f(l)) * sd(k) * sd(l)));
  std::printf("PEM covariance in other units: largest difference %.1e of the standard deviations' product\n", worst);
  EXPECT_LT(worst, 1e-6);
}

// Reference: the definition of a standard deviation, and the existing clear errors for bad data: a constant
// column keeps scale 1, so a constant input is still reported as constant and a NaN as NaN (not as a
// division by zero or a rank problem).
TEST(SignalScaling, SpreadsAreStandardDeviationsAndBadColumnsKeepTheirErrors) {
  MatrixXd u(4, 2), y(4, 1);
  u << 1, 5, 2, 5, 3, 5, 4, 5;
  y << 0, 0, 2e-6, 2e-6;
  const SignalScaling s = SignalScaling::of(u, y);
  EXPECT_NEAR(s.u(0), std::sqrt(1.25), 1e-15);  // values 1…4 about their mean 2.5
  EXPECT_EQ(s.u(1), 1.0);                       // constant
  EXPECT_NEAR(s.y(0), 1e-6, 1e-21);

  // The model of the scaled signals and back: B σu⁻¹, σy C, σy D σu⁻¹, K σy⁻¹, σy Λ σy, and the round trip.
  const lti::StateSpace g(MatrixXd::Constant(1, 1, 0.5), MatrixXd::Constant(1, 2, 2.0), MatrixXd::Constant(1, 1, 3.0),
                          MatrixXd::Constant(1, 2, 4.0), 1.0);
  const InnovationsModel scaled{g, MatrixXd::Constant(1, 1, 5.0), MatrixXd::Constant(1, 1, 6.0)};
  const InnovationsModel m = s.to_signal_units(scaled);
  EXPECT_NEAR(m.plant.B()(0, 0), 2.0 / std::sqrt(1.25), 1e-15);
  EXPECT_EQ(m.plant.B()(0, 1), 2.0);
  EXPECT_NEAR(m.plant.C()(0, 0), 3e-6, 1e-21);
  EXPECT_NEAR(m.plant.D()(0, 0), 4e-6 / std::sqrt(1.25), 1e-21);
  EXPECT_NEAR(m.K(0, 0), 5e6, 1e-8);
  EXPECT_NEAR(m.noise_covariance(0, 0), 6e-12, 1e-27);
  const InnovationsModel back = s.to_scaled_units(m);
  EXPECT_NEAR(back.plant.D()(0, 0), 4.0, 1e-14);
  EXPECT_NEAR(back.K(0, 0), 5.0, 1e-14);

  const MatrixXd ok = gaussian(200, 1, 3), out = gaussian(200, 1, 4) * 1e-6;
  MatrixXd constant = ok;
  constant.col(0).setConstant(0.25);
  EXPECT_NE(
      ambstudio::testing::invalid_input_message([&] { subspace_identify(constant, out, 1.0); }).find("is constant"),
      std::string::npos);
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] {
              arx(constant, out, ArxOrders::uniform(1, 1, 2, 2, 1));
            }).find("is constant"),
            std::string::npos);
  MatrixXd nan = out;
  nan(7, 0) = std::nan("");
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { subspace_identify(ok, nan, 1.0); }).find("NaN"),
            std::string::npos);
}
