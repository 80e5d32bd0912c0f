// Identification (engine/ident). Each test names its independent reference: a known system that generated
// the data (poles, frequency response, parameters), hand-computed fit numbers, or Octave's n4sid on the
// DaISy data (scripts/oracles/ident_vs_octave.m; the figures are in engine/ident/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <filesystem>
#include <fstream>
#include <random>
#include <optional>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "core/errors.hpp"
#include "ident/arx.hpp"
#include "ident/diagnostics.hpp"
#include "ident/identification_data.hpp"
#include "daisy_data.hpp"
#include "ident/identify.hpp"
#include "ident/pem.hpp"
#include "ident/subspace.hpp"
#include "ident/validation.hpp"
#include "invalid_input.hpp"
#include "lti/analysis.hpp"
#include "lti/frequency_response.hpp"
#include "lti/simulate.hpp"

using namespace ambstudio;
using namespace ambstudio::ident;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

MatrixXd gaussian(Eigen::Index r, Eigen::Index c, std::mt19937_64& rng, double sd = 1.0) {
  std::normal_distribution<double> g(0.0, sd);
  return MatrixXd::NullaryExpr(r, c, [&] { return g(rng); });
}

// A random stable discrete system whose poles are the given complex pairs (radius, angle) under a random
// similarity: the reference for the recovered poles.
lti::StateSpace random_system(const std::vector<std::pair<double, double>>& pairs, int m, int p, unsigned seed) {
  std::mt19937_64 rng(seed);
  const int n = 2 * static_cast<int>(pairs.size());
  MatrixXd A = MatrixXd::Zero(n, n);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double r = pairs[k].first, w = pairs[k].second;
    A.block(2 * k, 2 * k, 2, 2) << r * std::cos(w), -r * std::sin(w), r * std::sin(w), r * std::cos(w);
  }
  const MatrixXd T = gaussian(n, n, rng) + 3 * MatrixXd::Identity(n, n);
  return lti::StateSpace(T * A * T.inverse(), gaussian(n, m, rng), gaussian(p, n, rng), MatrixXd::Zero(p, m), 1.0);
}

// Largest distance from a true pole to the nearest estimated pole (each estimate used once).
double pole_error(const lti::StateSpace& truth, const lti::StateSpace& est) {
  auto a = lti::poles(truth), b = lti::poles(est);
  double worst = 0;
  for (const auto& p : a) {
    auto it = std::min_element(b.begin(), b.end(), [&](auto x, auto y) { return std::abs(x - p) < std::abs(y - p); });
    worst = std::max(worst, std::abs(*it - p));
    b.erase(it);
  }
  return worst;
}

// max over a frequency grid of ‖G − Ĝ‖_F / ‖G‖_F.
double response_error(const lti::StateSpace& truth, const lti::StateSpace& est) {
  const auto f = lti::logspace_hz(1e-3, 0.49, 200);
  const auto g = lti::frequency_response(truth, f), h = lti::frequency_response(est, f);
  double worst = 0;
  for (size_t k = 0; k < f.size(); ++k) worst = std::max(worst, (g.values[k] - h.values[k]).norm() / g.values[k].norm());
  return worst;
}

struct Record {
  MatrixXd u, y;
};

// White-noise input, white output noise of standard deviation `noise` (relative to a unit-variance input).
Record simulate_open_loop(const lti::StateSpace& sys, Eigen::Index N, double noise, unsigned seed) {
  std::mt19937_64 rng(seed);
  Record r{gaussian(N, sys.num_inputs(), rng), MatrixXd()};
  r.y = lti::lsim(sys, r.u).y + gaussian(N, sys.num_outputs(), rng, noise);
  return r;
}

using ambstudio::testing::read_daisy;

const std::vector<std::pair<double, double>> kFourStatePoles = {{0.95, 0.3}, {0.8, 1.2}};

}  // namespace

// Reference: the generating system (poles 0.95∠±0.3, 0.8∠±1.2, 2 inputs, 2 outputs, white output noise of
// s.d. 2, about a third of the outputs' s.d.).
// Tolerances hold with margin at these seeds; the response error must shrink each time the data grow tenfold.
// The estimators weight the outputs by their spread (ident/signal_scaling.hpp); with the same absolute noise
// on outputs of s.d. 1.6 and 8.1 that is not the best weighting (the unit weighting of the raw data gave
// 2.3·10⁻⁴ and 3.0·10⁻³ at N = 200,000; engine/ident/README.md "Signal scaling"), hence the bounds there.
TEST(Subspace, RecoversARandomStableMimoSystemBetterWithMoreData) {
  const lti::StateSpace truth = random_system(kFourStatePoles, 2, 2, 11);
  for (SubspaceMethod method : {SubspaceMethod::N4sid, SubspaceMethod::Moesp}) {
    double previous_pole = 1, previous_response = 1;
    for (Eigen::Index N : {2000, 20000, 200000}) {
      const Record r = simulate_open_loop(truth, N, 2.0, 5);
      SubspaceOptions o;
      o.method = method;
      o.order = 4;
      const SubspaceResult s = subspace_identify(r.u, r.y, 1.0, o);
      const double pe = pole_error(truth, s.model.plant), fe = response_error(truth, s.model.plant);
      SCOPED_TRACE(std::string(to_string(method)) + " N = " + std::to_string(N));
      EXPECT_LT(pe, N == 2000 ? 5e-3 : N == 20000 ? 3e-3 : 1e-3);
      EXPECT_LT(fe, N == 2000 ? 0.08 : N == 20000 ? 0.03 : 0.015);
      if (N != 20000) {
        EXPECT_LT(pe, previous_pole);  // the pole error is noisy; over 100× the data it must fall
      }
      EXPECT_LT(fe, previous_response);
      if (N != 20000) previous_pole = pe;
      previous_response = fe;
      std::printf("%s N=%ld: pole error %.2e, response error %.2e\n", to_string(method), long(N), pe, fe);
    }
  }
}

// Reference: exact (noise-free) data determine the system; the order comes from the singular-value gap.
TEST(Subspace, ProposesTheTrueOrderFromExactDataAndReproducesIt) {
  const lti::StateSpace truth = random_system({{0.9, 0.5}, {0.7, 2.0}, {0.5, 1.0}}, 2, 3, 3);
  const Record r = simulate_open_loop(truth, 1500, 0.0, 2);
  for (SubspaceWeighting w : {SubspaceWeighting::Unit, SubspaceWeighting::Moesp, SubspaceWeighting::Cva}) {
    SubspaceOptions o;
    o.weighting = w;
    const SubspaceResult s = subspace_identify(r.u, r.y, 1.0, o);
    EXPECT_TRUE(s.order_proposed);
    EXPECT_EQ(s.order, 6) << to_string(w);
    EXPECT_LT(pole_error(truth, s.model.plant), 1e-6) << to_string(w);
    EXPECT_LT(response_error(truth, s.model.plant), 1e-6) << to_string(w);
    EXPECT_GT(s.singular_values(5) / s.singular_values(6), 1e6);
  }
}

// Reference: the Householder QR of the Hankel rows (cholesky_max_condition = 0), a second method. For white
// inputs the Hankel matrix is well conditioned, the factor comes from the Cholesky factorisation of its Gram
// matrix built from the lagged products (subspace.cpp: hankel_gram), and the model must be the QR's to
// rounding: the Gram's lag-shift recursion or a column misplaced in its layout would change the poles at the
// first digit. On the CD player arm (DaISy 96-007, κ(H) = 4.7·10⁴, beyond the default limit) the Cholesky
// route, forced, must still agree to u·κ², its error bound.
TEST(Subspace, CholeskyOfTheCorrelationsGivesTheQrModel) {
  const lti::StateSpace truth = random_system(kFourStatePoles, 2, 2, 11);
  const Record r = simulate_open_loop(truth, 20000, 2.0, 5);
  for (SubspaceMethod method : {SubspaceMethod::N4sid, SubspaceMethod::Moesp}) {
    SubspaceOptions fast, qr;
    fast.method = qr.method = method;
    fast.order = qr.order = 4;
    qr.cholesky_max_condition = 0;
    const SubspaceResult a = subspace_identify(r.u, r.y, 1.0, fast), b = subspace_identify(r.u, r.y, 1.0, qr);
    SCOPED_TRACE(to_string(method));
    EXPECT_EQ(a.hankel_factorisation, HankelFactorisation::Cholesky);
    EXPECT_GT(a.hankel_condition, 1.0);
    EXPECT_LT(a.hankel_condition, 1e4);
    EXPECT_EQ(b.hankel_factorisation, HankelFactorisation::Qr);
    EXPECT_LT((a.singular_values - b.singular_values).norm() / b.singular_values.norm(), 1e-10);
    EXPECT_LT(pole_error(b.model.plant, a.model.plant), 1e-10);
    EXPECT_LT(response_error(b.model.plant, a.model.plant), 1e-10);
  }
  const MatrixXd cd = read_daisy("CD_player_arm.dat");
  if (cd.rows() == 0) GTEST_SKIP() << "DaISy data not found under " << AMBSTUDIO_SHARED_DATA;
  const MatrixXd cd_u = cd.leftCols(2), cd_y = cd.rightCols(2);
  SubspaceOptions forced, qr;
  forced.order = qr.order = 4;
  forced.block_rows = qr.block_rows = 8;
  forced.feedthrough = qr.feedthrough = true;
  forced.cholesky_max_condition = 1e8;
  qr.cholesky_max_condition = 0;
  const SubspaceResult a = subspace_identify(cd_u, cd_y, 1.0, forced), b = subspace_identify(cd_u, cd_y, 1.0, qr);
  EXPECT_EQ(a.hankel_factorisation, HankelFactorisation::Cholesky);
  const double bound = 1e-16 * a.hankel_condition * a.hankel_condition;
  std::printf("CD player arm: κ(H) %.3g; Cholesky against QR: poles %.1e, response %.1e (u·κ² = %.1e)\n",
              a.hankel_condition, pole_error(b.model.plant, a.model.plant), response_error(b.model.plant, a.model.plant),
              bound);
  EXPECT_LT(response_error(b.model.plant, a.model.plant), bound);
}

// Reference: rank and conditioning. Exact data make HᵀH singular and a low-pass input makes H ill
// conditioned (κ > 10⁴): both must take the QR, and say so.
TEST(Subspace, SingularOrIllConditionedHankelMatricesTakeTheQr) {
  const lti::StateSpace truth = random_system(kFourStatePoles, 2, 2, 11);
  SubspaceOptions o;
  o.order = 4;
  const Record exact = simulate_open_loop(truth, 3000, 0.0, 5);
  const SubspaceResult a = subspace_identify(exact.u, exact.y, 1.0, o);
  EXPECT_EQ(a.hankel_factorisation, HankelFactorisation::Qr);
  EXPECT_NE(a.description.find("Hankel factor by QR"), std::string::npos) << a.description;
  EXPECT_LT(pole_error(truth, a.model.plant), 1e-6);

  Record slow = simulate_open_loop(truth, 20000, 0.01, 5);
  for (Eigen::Index k = 1; k < slow.u.rows(); ++k) slow.u.row(k) = 0.99 * slow.u.row(k - 1) + 0.01 * slow.u.row(k);
  slow.y = lti::lsim(truth, slow.u).y;
  std::mt19937_64 rng(3);
  slow.y += gaussian(slow.y.rows(), 2, rng, 1e-3 * std::sqrt(slow.y.squaredNorm() / double(slow.y.size())));
  const SubspaceResult b = subspace_identify(slow.u, slow.y, 1.0, o);
  EXPECT_EQ(b.hankel_factorisation, HankelFactorisation::Qr);
  EXPECT_GT(b.hankel_condition, 1e4);
}

// Reference: the true system, whose A is a Jordan block (a double pole at 0.9 with one eigenvector). Its
// eigenvectors give no usable modal basis, so B and D come from the dense recursion of the simulation-error
// regression (subspace.cpp: output_error_input_matrices), which must reproduce the system as the modal one does.
TEST(Subspace, ReproducesASystemWithADefectiveDoublePoleFromExactData) {
  Eigen::MatrixXd A(3, 3);
  A << 0.9, 1.0, 0.0, 0.0, 0.9, 0.0, 0.0, 0.0, -0.5;
  Eigen::MatrixXd B(3, 2), C(2, 3);
  B << 0.0, 1.0, 1.0, 0.5, 1.0, -1.0;
  C << 1.0, 0.0, 1.0, 0.0, 1.0, -0.5;
  const lti::StateSpace truth(A, B, C, Eigen::MatrixXd::Zero(2, 2), 1.0);
  const Record r = simulate_open_loop(truth, 2000, 0.0, 5);
  SubspaceOptions o;
  o.order = 3;
  const SubspaceResult s = subspace_identify(r.u, r.y, 1.0, o);
  EXPECT_LT(pole_error(truth, s.model.plant), 1e-5);  // a double pole splits by about √ε
  EXPECT_LT(response_error(truth, s.model.plant), 1e-8);
}

// Reference: the same computation on the main thread. A run on another thread (a GUI job) must give the same
// bits: with exact data the oblique projection's system is rank-deficient, and a minimum-norm solve that read
// uninitialised memory there proposed order 1 for this order-2 system on worker threads (found through the GUI).
TEST(Subspace, ExactDataGiveTheSameModelOnEveryThread) {
  const lti::StateSpace truth((MatrixXd(2, 2) << 1.8, -0.85, 1.0, 0.0).finished(), (MatrixXd(2, 1) << 1.0, 0.0).finished(),
                              (MatrixXd(1, 2) << 0.5, 0.3).finished(), MatrixXd::Zero(1, 1), 1e-3);
  const Record r = simulate_open_loop(truth, 2800, 0.0, 7);
  const SubspaceResult here = subspace_identify(r.u, r.y, 1e-3, {});
  for (int k = 0; k < 3; ++k) {
    std::optional<SubspaceResult> there;
    std::thread([&] { there = subspace_identify(r.u, r.y, 1e-3, {}); }).join();
    ASSERT_TRUE(there.has_value());
    EXPECT_EQ(there->order, 2);
    EXPECT_TRUE(there->singular_values == here.singular_values);
    EXPECT_TRUE(there->model.plant.A() == here.model.plant.A());
  }
  EXPECT_EQ(here.order, 2);
  EXPECT_LT(pole_error(truth, here.model.plant), 1e-6);
}

// Reference: an open-loop unstable plant (poles 1.05 and 0.7∠±0.8) under the static output feedback
// u = r − F y, which places the closed loop's poles inside the unit circle; the data are closed-loop.
// Subspace methods are biased by the feedback (README); PEM in prediction focus must return the unstable
// plant with the pole at 1.05 within 0.01.
TEST(Pem, IdentifiesAnUnstablePlantFromClosedLoopData) {
  MatrixXd A(3, 3);
  A << 1.05, 0, 0, 0, 0.7 * std::cos(0.8), -0.7 * std::sin(0.8), 0, 0.7 * std::sin(0.8), 0.7 * std::cos(0.8);
  const MatrixXd B = (MatrixXd(3, 1) << 1, 0.5, 1).finished(), C = (MatrixXd(1, 3) << 1, 1, 0.3).finished();
  const double F = 0.6;  // closed loop A − B F C
  ASSERT_LT(spectral_radius(A - B * F * C), 0.99);
  std::mt19937_64 rng(9);
  const Eigen::Index N = 8000;
  const MatrixXd ref = gaussian(N, 1, rng), e = gaussian(N, 1, rng, 0.05);
  MatrixXd u(N, 1), y(N, 1);
  VectorXd x = VectorXd::Zero(3);
  for (Eigen::Index k = 0; k < N; ++k) {
    y(k, 0) = (C * x)(0) + e(k, 0);
    u(k, 0) = ref(k, 0) - F * y(k, 0);
    x = A * x + B * u(k, 0);
  }
  SubspaceOptions so;
  so.order = 3;
  const SubspaceResult s = subspace_identify(u, y, 1.0, so);
  const PemResult p = pem_refine(s.model, u, y, false);
  const lti::StateSpace truth(A, B, C, MatrixXd::Zero(1, 1), 1.0);
  std::printf("closed loop: subspace pole error %.2e, PEM %.2e; loss %.4g -> %.4g\n", pole_error(truth, s.model.plant),
              pole_error(truth, p.model.plant), p.loss_before, p.loss_after);
  EXPECT_FALSE(lti::is_stable(p.model.plant));
  EXPECT_LT(pole_error(truth, p.model.plant), 0.01);
  EXPECT_LT(response_error(truth, p.model.plant), 0.05);
  EXPECT_LE(p.loss_after, p.loss_before);
}

// Reference: the criterion at the start. Output-error data (white noise added to the output) where the
// subspace estimate is not the minimum; simulation focus must lower the output error and return a stable
// model; both foci must never raise their criterion.
TEST(Pem, NeverWorsensTheSubspaceCriterionAndImprovesANoisyFit) {
  const lti::StateSpace truth = random_system(kFourStatePoles, 2, 2, 21);
  const Record est = simulate_open_loop(truth, 1000, 6.0, 8), val = simulate_open_loop(truth, 3000, 0.0, 9);
  SubspaceOptions so;
  so.order = 4;
  const SubspaceResult s = subspace_identify(est.u, est.y, 1.0, so);
  for (PemFocus focus : {PemFocus::Prediction, PemFocus::Simulation}) {
    PemOptions po;
    po.focus = focus;
    const PemResult p = pem_refine(s.model, est.u, est.y, false, po);
    SCOPED_TRACE(to_string(focus));
    EXPECT_LE(p.loss_after, p.loss_before);
    EXPECT_TRUE(p.improved);
    EXPECT_FALSE(p.covariance.size() == 0) << p.covariance_note;
    if (focus == PemFocus::Simulation) {
      EXPECT_TRUE(lti::is_stable(p.model.plant));
      EXPECT_TRUE(p.model.K.isZero());
      const double before = compare(s.model, val.u, val.y).fit_percent.mean();
      const double after = compare(p.model, val.u, val.y).fit_percent.mean();
      std::printf("noisy case: validation fit %.2f %% (subspace) -> %.2f %% (PEM, simulation focus)\n", before, after);
      EXPECT_GT(after, before);
    }
  }
}

// Reference: the exact refinement of a model that is already the minimum (exact data) keeps it: V stays ≈ 0.
TEST(Pem, KeepsAnExactModel) {
  const lti::StateSpace truth = random_system(kFourStatePoles, 1, 1, 4);
  const Record r = simulate_open_loop(truth, 1000, 0.0, 3);
  SubspaceOptions so;
  so.order = 4;
  const SubspaceResult s = subspace_identify(r.u, r.y, 1.0, so);
  const PemResult p = pem_refine(s.model, r.u, r.y, false);
  EXPECT_LE(p.loss_after, p.loss_before);
  EXPECT_LT(p.loss_after, 1e-12);
}

// Reference: the true system, a Jordan block (double pole 0.9) and a pole at −0.5, on exact data. PEM's
// sensitivity recursion runs in the modal coordinates of A − KC where its eigenvectors are well conditioned
// and in the original ones where they are not (pem.cpp: SensitivityTransition); the start here has the
// defective A itself, so the search begins in the dense path and continues in the modal one, and from
// B and C 5 % off it must return the system.
TEST(Pem, RecoversASystemWithADefectiveDoublePoleFromAPerturbedStart) {
  Eigen::MatrixXd A(3, 3), B(3, 2), C(2, 3);
  A << 0.9, 1.0, 0.0, 0.0, 0.9, 0.0, 0.0, 0.0, -0.5;
  B << 0.0, 1.0, 1.0, 0.5, 1.0, -1.0;
  C << 1.0, 0.0, 1.0, 0.0, 1.0, -0.5;
  const lti::StateSpace truth(A, B, C, Eigen::MatrixXd::Zero(2, 2), 1.0);
  const Record r = simulate_open_loop(truth, 3000, 0.0, 5);
  const InnovationsModel start{lti::StateSpace(A, 1.05 * B, 0.95 * C, Eigen::MatrixXd::Zero(2, 2), 1.0),
                               Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Identity(2, 2)};
  PemOptions o;
  o.focus = PemFocus::Simulation;
  const PemResult p = pem_refine(start, r.u, r.y, false, o);
  EXPECT_TRUE(p.improved);
  EXPECT_LT(p.loss_after, 1e-14 * p.loss_before);
  EXPECT_LT(response_error(truth, p.model.plant), 1e-6);
}

// Reference: an exact MIMO ARX system (parameters chosen by hand, delays 1 and 2) simulated without noise;
// least squares must return its coefficients to rounding, and its state-space form the same outputs.
TEST(Arx, RecoversAnExactMimoArxSystem) {
  std::mt19937_64 rng(1);
  const Eigen::Index N = 500;
  const MatrixXd u = gaussian(N, 2, rng);
  MatrixXd y = MatrixXd::Zero(N, 2);
  for (Eigen::Index t = 2; t < N; ++t) {
    y(t, 0) = 1.2 * y(t - 1, 0) - 0.5 * y(t - 2, 0) + 0.1 * y(t - 1, 1) + 0.8 * u(t - 1, 0) + 0.3 * u(t - 2, 1);
    y(t, 1) = 0.4 * y(t - 1, 1) - 0.2 * y(t - 1, 0) + 0.5 * u(t - 1, 0) - 0.7 * u(t - 2, 1) + 0.2 * u(t - 1, 1);
  }
  ArxOrders o;
  o.na = (Eigen::MatrixXi(2, 2) << 2, 1, 1, 1).finished();
  o.nb = (Eigen::MatrixXi(2, 2) << 1, 1, 1, 2).finished();
  o.nk = (Eigen::MatrixXi(2, 2) << 1, 2, 1, 1).finished();
  const ArxModel m = arx(u, y, o);
  EXPECT_NEAR(m.a[0](0, 0), -1.2, 1e-12);
  EXPECT_NEAR(m.a[1](0, 0), 0.5, 1e-12);
  EXPECT_NEAR(m.a[0](0, 1), -0.1, 1e-12);
  EXPECT_NEAR(m.a[0](1, 0), 0.2, 1e-12);
  EXPECT_NEAR(m.a[0](1, 1), -0.4, 1e-12);
  EXPECT_NEAR(m.b[1](0, 0), 0.8, 1e-12);
  EXPECT_NEAR(m.b[2](0, 1), 0.3, 1e-12);
  EXPECT_NEAR(m.b[1](1, 0), 0.5, 1e-12);
  EXPECT_NEAR(m.b[1](1, 1), 0.2, 1e-12);
  EXPECT_NEAR(m.b[2](1, 1), -0.7, 1e-12);
  const InnovationsModel ss = m.to_innovations_model();
  const CompareResult c = compare(ss, u, y);
  EXPECT_GT(c.fit_percent.minCoeff(), 100 - 1e-8);
}

// Reference: hand-computed numbers. y = [1 2 3 4], ŷ = [1 2 3 5]: ‖y − ŷ‖ = 1, ‖y − ȳ‖ = √5, so
// fit = 100 (1 − 1/√5) = 55.28 %, R² = 1 − 1/5 = 0.8. The model is the static gain ŷ = u.
TEST(Validation, FitAndRSquaredMatchHandComputedValues) {
  const InnovationsModel gain{lti::StateSpace::gain(MatrixXd::Ones(1, 1), 1.0), MatrixXd(0, 1), MatrixXd::Ones(1, 1)};
  const MatrixXd y = (MatrixXd(4, 1) << 1, 2, 3, 4).finished(), u = (MatrixXd(4, 1) << 1, 2, 3, 5).finished();
  const CompareResult c = compare(gain, u, y);
  EXPECT_NEAR(c.fit_percent(0), 100 * (1 - 1 / std::sqrt(5.0)), 1e-12);
  EXPECT_NEAR(c.r2(0), 0.8, 1e-12);
  EXPECT_NEAR(c.r2_all, 0.8, 1e-12);
}

// Reference: the x0 that generated the data; its estimate must recover it, and the fit with it must be
// 100 % while the zero-state fit is lower.
TEST(Validation, EstimatesTheInitialStateAndReportsTheZeroStateFitBeside) {
  const lti::StateSpace sys = random_system(kFourStatePoles, 2, 2, 5);
  std::mt19937_64 rng(3);
  const MatrixXd u = gaussian(400, 2, rng);
  const VectorXd x0 = (VectorXd(4) << 3, -2, 1, 4).finished();
  lti::SimulationOptions so;
  so.x0 = x0;
  const MatrixXd y = lti::lsim(sys, u, so).y;
  EXPECT_LT((estimate_initial_state(sys, u, y) - x0).norm(), 1e-9);
  const CompareResult c = compare({sys, MatrixXd::Zero(4, 2), MatrixXd::Identity(2, 2)}, u, y);
  EXPECT_GT(c.fit_percent.minCoeff(), 100 - 1e-6);
  EXPECT_LT(c.fit_percent_zero_state.maxCoeff(), 99.9);
}

// Reference: for an innovations model (the Kalman gain of process noise B w, unit measurement noise) and its data, the one-step errors are the innovations: white and
// independent of the input at the 99 % level; a wrong model (K = 0 on coloured noise) fails whiteness.
TEST(Validation, ResidualTestsSeparateAWhiteFromAColouredResidual) {
  const lti::StateSpace sys = random_system({{0.9, 0.4}}, 1, 1, 6);
  const MatrixXd K = kalman_gain(sys.A(), sys.C(), sys.B() * sys.B().transpose(), MatrixXd::Identity(1, 1), MatrixXd::Zero(2, 1));
  ASSERT_LT(spectral_radius(sys.A() - K * sys.C()), 1.0);
  std::mt19937_64 rng(12);
  const Eigen::Index N = 5000;
  const MatrixXd u = gaussian(N, 1, rng), e = gaussian(N, 1, rng, 0.5);
  MatrixXd y(N, 1);
  VectorXd x = VectorXd::Zero(2);
  for (Eigen::Index k = 0; k < N; ++k) {
    y(k, 0) = (sys.C() * x)(0) + e(k, 0);
    x = sys.A() * x + sys.B() * u(k, 0) + K * e(k, 0);
  }
  const ResidualAnalysis good = analyse_residuals({sys, K, MatrixXd::Identity(1, 1)}, u, y, 20);
  EXPECT_NEAR(good.band, 2.5758 / std::sqrt(5000.0), 1e-12);
  EXPECT_TRUE(good.white[0]);
  EXPECT_TRUE(good.independent[0][0]);
  EXPECT_LT((good.residuals - e).bottomRows(N - 100).norm() / e.norm(), 1e-6);
  const ResidualAnalysis bad = analyse_residuals({sys, MatrixXd::Zero(2, 1), MatrixXd::Identity(1, 1)}, u, y, 20);
  EXPECT_FALSE(bad.white[0]);
}

// Reference: the k-step predictor of a noise-free model is exact for every k; for the unstable model the
// one-step prediction stays bounded while simulation diverges.
TEST(Validation, KStepPredictionOfAnUnstableModel) {
  MatrixXd A(2, 2);
  A << 1.02, 0.1, 0, 0.5;
  const lti::StateSpace g(A, (MatrixXd(2, 1) << 1, 1).finished(), (MatrixXd(1, 2) << 1, 0).finished(), MatrixXd::Zero(1, 1), 1.0);
  const MatrixXd K = (MatrixXd(2, 1) << 0.9, 0.0).finished();
  std::mt19937_64 rng(2);
  const MatrixXd u = gaussian(300, 1, rng);
  const MatrixXd y = lti::lsim(g, u).y;
  for (int k : {1, 5, 20}) EXPECT_LT((predict({g, K, MatrixXd::Ones(1, 1)}, u, y, k, VectorXd::Zero(2)) - y).norm(), 1e-8 * y.norm());
}

TEST(Data, SplitsAndRangeChecksNameTheRange) {
  const DataSplit s = split_by_fraction(1000, 0.7);
  EXPECT_EQ(s.estimation.end, 700);
  EXPECT_EQ(s.validation.begin, 700);
  EXPECT_NE(ambstudio::testing::invalid_input_message([] { check_split({{0, 600}, {500, 1000}}, 1000); }).find("overlap"), std::string::npos);
  EXPECT_NE(ambstudio::testing::invalid_input_message([] { check_split({{0, 500}, {500, 1200}}, 1000); }).find("validation range 500:1200"),
            std::string::npos);
  EXPECT_NE(ambstudio::testing::invalid_input_message([] { check_split({{300, 300}, {500, 900}}, 1000); }).find("empty"), std::string::npos);
  EXPECT_NE(ambstudio::testing::invalid_input_message([] { parse_sample_range("1:x", "--estimate"); }).find("--estimate"), std::string::npos);
  EXPECT_EQ(parse_sample_range("10:20", "r").size(), 10);
  EXPECT_THROW(split_by_fraction(1000, 1.0), InvalidInput);
}

TEST(Data, DetrendIsOffByDefaultAndRemovesMeanOrLine) {
  IdentificationData d{MatrixXd::Ones(10, 1), MatrixXd::Zero(10, 1), 1.0, {}, {}};
  d.u.col(0) = VectorXd::LinSpaced(10, 1, 10);
  IdentificationData m = d;
  detrend(m, Detrend::Mean);
  EXPECT_NEAR(m.u.mean(), 0, 1e-12);
  IdentificationData l = d;
  detrend(l, Detrend::Linear);
  EXPECT_LT(l.u.norm(), 1e-12);
  EXPECT_DOUBLE_EQ(samples_per_switching_period(30e3, 1e6, 14), 1e6 / 14 / 30e3);  // table 3.2: 2.38
}

TEST(BadInput, EachIsInvalidInputWithTheReason) {
  std::mt19937_64 rng(1);
  MatrixXd u = gaussian(2000, 2, rng), y = gaussian(2000, 1, rng);
  SubspaceOptions o;
  o.order = 12;
  o.block_rows = 10;
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { subspace_identify(u, y, 1.0, o); }).find("less than the 10 block rows"),
            std::string::npos);
  SubspaceOptions negative;
  negative.cholesky_max_condition = -1;
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { subspace_identify(u, y, 1.0, negative); }).find("cholesky_max_condition"),
            std::string::npos);
  negative.cholesky_max_condition = std::nan("");
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { subspace_identify(u, y, 1.0, negative); }).find("got nan"),
            std::string::npos);
  MatrixXd nan_y = y;
  nan_y(5, 0) = std::nan("");
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { subspace_identify(u, nan_y, 1.0); }).find("NaN"), std::string::npos);
  MatrixXd constant = u;
  constant.col(1).setConstant(2.0);
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { subspace_identify(constant, y, 1.0); }).find("constant"), std::string::npos);
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { subspace_identify(u.topRows(50), y.topRows(50), 1.0); }).find("too few"),
            std::string::npos);
  // A single sinusoid excites two frequencies: not persistently exciting of order 10.
  MatrixXd sine(2000, 1);
  for (int k = 0; k < 2000; ++k) sine(k, 0) = std::sin(0.3 * k);
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { subspace_identify(sine, y, 1.0); }).find("persistently exciting"),
            std::string::npos);
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { arx(u.topRows(5), y.topRows(5), ArxOrders::uniform(1, 2, 3, 3, 1)); })
                .find("too few"),
            std::string::npos);
}

// Reference: Octave's n4sid (octave-control, SLICOT IB01AD/BD) on the same data and split,
// scripts/oracles/ident_vs_octave.m; its fits are in engine/ident/README.md beside ours. The bounds here are
// ours minus a margin, so that a regression fails.
TEST(DaisyData, CdPlayerArmAndRobotArmValidationFits) {
  const MatrixXd cd = read_daisy("CD_player_arm.dat"), arm = read_daisy("robot_arm.dat");
  if (cd.rows() == 0 || arm.rows() == 0) GTEST_SKIP() << "DaISy data not found under " << AMBSTUDIO_SHARED_DATA;
  struct Case {
    const char* name;
    MatrixXd data;
    int inputs, order;
    double min_fit;
  };
  for (const Case& c : {Case{"CD player arm", cd, 2, 4, 63.0}, Case{"robot arm", arm, 1, 4, 88.0}}) {
    const Eigen::Index N = c.data.rows(), half = N / 2, p = c.data.cols() - c.inputs;
    const IdentificationData all{c.data.leftCols(c.inputs), c.data.rightCols(p), 1.0, {}, {}};
    for (Method method : {Method::N4sid, Method::Moesp, Method::Pem}) {
      for (PemFocus focus : {PemFocus::Simulation, PemFocus::Prediction}) {
      if (method != Method::Pem && focus == PemFocus::Prediction) continue;
      IdentificationRequest r;
      r.method = method;
      r.order = c.order;
      r.focus = focus;
      r.block_rows = 8;  // Octave's default for order 4: min(2n, n + 10)
      r.feedthrough = true;  // as Octave's n4sid (SLICOT IB01BD estimates D)
      const IdentificationResult res = identify(all.slice(0, half), all.slice(half, N), r);
      std::printf("%s %s %s order %d: fit", c.name, to_string(method), method == Method::Pem ? to_string(focus) : "", c.order);
      for (Eigen::Index i = 0; i < p; ++i)
        std::printf(" %.2f%% (x0 = 0: %.2f%%)", res.validation.fit_percent(i), res.validation.fit_percent_zero_state(i));
      std::printf(" %s; %s\n", res.stable ? "stable" : "unstable", res.description.c_str());
      EXPECT_GT(res.validation.fit_percent.minCoeff(), c.min_fit) << c.name << " " << to_string(method);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------- diagnostics

namespace {

// A validated identification of a 4-state 2×2 system from noisy data, and its diagnostics.
struct Diagnosed {
  IdentificationData validation;
  IdentificationResult result;
  IdentificationDiagnostics diagnostics;
};

Diagnosed diagnosed_n4sid() {
  const lti::StateSpace truth = random_system(kFourStatePoles, 2, 2, 7);
  const Record r = simulate_open_loop(truth, 3000, 0.3, 8);
  const IdentificationData all{r.u, r.y, 0.001, {"u1", "u2"}, {"x", "y"}};
  const IdentificationData validation = all.slice(2000, 3000);
  const IdentificationResult result = identify(all.slice(0, 2000), validation, IdentificationRequest{});  // order proposed
  return {validation, result, identification_diagnostics(result, validation, 2000 * 0.001)};
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ambstudio_ident_" + std::to_string(::getpid()) + "_" + name)).string();
}

}  // namespace

// References: the true order (4), the compare and resid results computed directly from the model, and a
// residual autocorrelation at lag 1 computed here from the one-step prediction errors by its definition.
TEST(Diagnostics, HoldTheOrderChoiceFitsTracesAndResidualTestsOfTheRun) {
  const Diagnosed d = diagnosed_n4sid();
  const IdentificationDiagnostics& g = d.diagnostics;
  EXPECT_EQ(g.order, 4);
  EXPECT_EQ(g.proposed_order, 4);
  EXPECT_TRUE(g.order_proposed);
  ASSERT_EQ(g.singular_values.size(), d.result.singular_values.size());
  EXPECT_EQ(g.inputs, (std::vector<std::string>{"u1", "u2"}));
  EXPECT_EQ(g.outputs, (std::vector<std::string>{"x", "y"}));
  ASSERT_EQ(g.time.size(), 1000);
  EXPECT_DOUBLE_EQ(g.time(0), 2.0);
  EXPECT_NEAR(g.time(999), 2.999, 1e-12);
  const CompareResult direct = compare(d.result.model, d.validation.u, d.validation.y);
  EXPECT_EQ(g.horizon, 0);  // a stable model is validated by simulation
  EXPECT_LT((g.model - direct.y_model).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((g.fit_percent - direct.fit_percent).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((g.fit_percent_zero_state - direct.fit_percent_zero_state).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(g.measured, d.validation.y);
  const ResidualAnalysis a = analyse_residuals(d.result.model, d.validation.u, d.validation.y, 25);
  ASSERT_EQ(g.max_lag, 25);
  EXPECT_DOUBLE_EQ(g.band, 2.5758 / std::sqrt(1000.0));
  for (int i = 0; i < 2; ++i) {
    const VectorXd e = a.residuals.col(i).array() - a.residuals.col(i).mean();
    const double r1 = e.head(999).dot(e.tail(999)) / e.squaredNorm();
    EXPECT_NEAR(g.autocorrelation[i](1), r1, 1e-12);
    EXPECT_DOUBLE_EQ(g.autocorrelation[i](0), 1.0);
    ASSERT_EQ(g.cross_correlation[i].size(), 2u);
    EXPECT_EQ(g.cross_correlation[i][1].size(), 51);
    EXPECT_EQ(g.white[i], a.white[i]);
    EXPECT_EQ(g.independent[i], a.independent[i]);
  }
}

// Reference: the diagnostics in memory; the file must give every number back bit for bit.
TEST(Diagnostics, FileRoundTripsEveryNumberAndIsWrittenAtomically) {
  IdentificationDiagnostics g = diagnosed_n4sid().diagnostics;
  g.output_units = {"m", ""};
  const std::string path = temp_path("diag.json");
  write_diagnostics(path, g);
  const IdentificationDiagnostics b = read_diagnostics(path);
  EXPECT_EQ(b.method, g.method);
  EXPECT_EQ(b.description, g.description);
  EXPECT_EQ(b.order, g.order);
  EXPECT_EQ(b.stable, g.stable);
  EXPECT_EQ(b.proposed_order, g.proposed_order);
  EXPECT_EQ(b.order_proposed, g.order_proposed);
  EXPECT_EQ(b.output_units, g.output_units);
  EXPECT_EQ(b.singular_values, g.singular_values);
  EXPECT_EQ(b.time, g.time);
  EXPECT_EQ(b.measured, g.measured);
  EXPECT_EQ(b.model, g.model);
  EXPECT_EQ(b.fit_percent, g.fit_percent);
  EXPECT_EQ(b.fit_percent_zero_state, g.fit_percent_zero_state);
  EXPECT_EQ(b.r2, g.r2);
  EXPECT_EQ(b.r2_zero_state, g.r2_zero_state);
  EXPECT_EQ(b.r2_all, g.r2_all);
  EXPECT_EQ(b.band, g.band);
  for (std::size_t i = 0; i < g.autocorrelation.size(); ++i) {
    EXPECT_EQ(b.autocorrelation[i], g.autocorrelation[i]);
    for (std::size_t j = 0; j < g.cross_correlation[i].size(); ++j) EXPECT_EQ(b.cross_correlation[i][j], g.cross_correlation[i][j]);
  }
  EXPECT_EQ(b.white, g.white);
  EXPECT_EQ(b.independent, g.independent);
  std::filesystem::remove(path);

  // A destination in a missing directory: InvalidInput naming it, and nothing written.
  const std::string nowhere = temp_path("no_such_dir") + "/diag.json";
  EXPECT_NE(ambstudio::testing::invalid_input_message([&] { write_diagnostics(nowhere, g); }).find("does not exist"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(nowhere).parent_path()));
}

TEST(Diagnostics, ReadingRejectsAnotherFormatAndMalformedFieldsNamingThem) {
  const nlohmann::json good = diagnostics_to_json(diagnosed_n4sid().diagnostics);
  const auto message = [](const nlohmann::json& j) {
    return ambstudio::testing::invalid_input_message([&] { diagnostics_from_json(j, "d.json"); });
  };
  nlohmann::json other = good;
  other["format"] = "ambstudio.mu/1";
  EXPECT_NE(message(other).find("ambstudio.ident/1"), std::string::npos) << message(other);
  nlohmann::json unformatted = good;
  unformatted.erase("format");
  EXPECT_NE(message(unformatted).find("no \"format\""), std::string::npos) << message(unformatted);
  nlohmann::json short_trace = good;
  short_trace["validation"]["model"][1].erase(0);
  EXPECT_NE(message(short_trace).find("validation: model"), std::string::npos) << message(short_trace);
  nlohmann::json no_band = good;
  no_band["residuals"].erase("band");
  EXPECT_NE(message(no_band).find("'band'"), std::string::npos) << message(no_band);
  nlohmann::json verdict = good;
  verdict["residuals"]["white"][0] = 1;
  EXPECT_NE(message(verdict).find("white"), std::string::npos) << message(verdict);
  EXPECT_NO_THROW(diagnostics_from_json(good, "d.json"));
}
