// engine/validate: Monte Carlo probabilities against unstable fractions known in closed form — the appendix C
// loop's Jury boundary K < 0.632/0.264, a PD-controlled magnetic bearing's Routh–Hurwitz conditions, the
// static sag criterion of the nonlinear simulator — with the Clopper–Pearson intervals covering them; shards
// that merge into the bits of the whole study; invalid input named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "amb/force_surface.hpp"
#include "amb/system_parameters.hpp"
#include "core/errors.hpp"
#include "jobs/cancellation.hpp"
#include "invalid_input.hpp"
#include "stats/binomial_interval.hpp"
#include "validate/monte_carlo.hpp"
#include "validate/monte_carlo_json.hpp"

using namespace ambstudio;
using namespace ambstudio::validate;
using ambstudio::testing::invalid_input_message;

namespace {

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// Appendix C of the reference: G(z) = (0.368 z + 0.264)/(z² − 1.368 z + 0.368), T = 1 s, in the observable
// canonical form of resources/examples/appendix_c_plant.json, under u = K(r − y) with K = K0(1 + w δ). M has
// inputs (w_Δ, r) and outputs (z, y); F_u(M, δ) is the loop with gain K. Its characteristic polynomial
// z² + (0.368K − 1.368) z + (0.368 + 0.264K) has complex roots of modulus² 0.368 + 0.264K at the boundary,
// so (Jury) the loop is stable for 0 < K < (1 − 0.368)/0.264 = 2.3939….
constexpr double kAppendixCLimit = (1 - 0.368) / 0.264;

lti::StateSpace appendix_c_loop(double k0, double w) {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 1.368, 1, -0.368, 0;
  B << 0.368, 0.264;
  C << 1, 0;
  Eigen::MatrixXd Am = A - k0 * B * C, Bm(2, 2), Cm(2, 2), Dm(2, 2);
  Bm << B, k0 * B;
  Cm << -k0 * w * C, C;
  Dm << 0, k0 * w, 0, 0;
  return lti::StateSpace(Am, Bm, Cm, Dm, 1.0);
}

// A point mass in a magnetic bearing, m ẍ = k_s x + k_i i, under PD control i = −(kp x + kd ẋ) with
// kp = kp0 (1 + wp δ1), kd = kd0 (1 + wd δ2). Characteristic polynomial m s² + k_i kd s + (k_i kp − k_s):
// stable iff kd > 0 and kp > k_s/k_i (Routh–Hurwitz, second order). `axes` identical decoupled axes share
// the δs (blocks r<axes>).
struct PdBearing {
  double m = 3, ki = 50, ks = 2.5e5, kp0 = 6000, kd0 = 10, wp = 0.5, wd = 1.5;
  double kp(double d1) const { return kp0 * (1 + wp * d1); }
  double kd(double d2) const { return kd0 * (1 + wd * d2); }
  bool stable(double d1, double d2) const { return kd(d2) > 0 && kp(d1) > ks / ki; }
  lti::StateSpace model(int axes) const {
    const int n = 2 * axes;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, 2 * axes),
                    C = Eigen::MatrixXd::Zero(2 * axes, n);
    for (int a = 0; a < axes; ++a) {
      const int x = 2 * a, v = 2 * a + 1;
      A(x, v) = 1;
      A(v, x) = (ks - ki * kp0) / m;
      A(v, v) = -ki * kd0 / m;
      B(v, a) = B(v, axes + a) = -ki / m;  // w_p of this axis (inputs 0 … axes−1), then w_d
      C(a, x) = wp * kp0;                  // z_p
      C(axes + a, v) = wd * kd0;           // z_d
    }
    return lti::StateSpace(A, B, C, Eigen::MatrixXd::Zero(2 * axes, 2 * axes));
  }
};

LtiStudy lti_study(lti::StateSpace m, const std::string& blocks, double scale = 1) {
  LtiStudy s;
  s.model_file = "test model";
  s.model = std::move(m);
  s.blocks = mu::BlockStructure::parse(blocks);
  s.scale = scale;
  return s;
}

// A nonlinear study of the sensed bearing: trials of `duration_s` with the gains varied as `vary`.
NonlinearStudy sensed_study(double duration_s, const std::string& vary) {
  NonlinearStudy s;
  s.trial.system = "sensed";
  s.trial.duration_s = duration_s;
  s.vary = parse_variations(vary);
  return s;
}

MonteCarloOptions options(std::int64_t trials, std::uint64_t seed, Shard shard = {}) {
  MonteCarloOptions o;
  o.trials = trials;
  o.seed = seed;
  o.shard = shard;
  return o;
}

// Every running update (MonteCarloOptions::running) is the estimate over the first n of `trials` in index
// order — its counts checked against the trials' outcomes counted here, its interval against
// stats::clopper_pearson of those counts — n grows, at most 101 + log₂N + 1 updates come (the percents and
// the powers of two), and the last has every trial.
void expect_prefix_estimates(const std::vector<ProbabilityEstimate>& updates, const std::vector<Trial>& trials) {
  ASSERT_FALSE(updates.empty());
  EXPECT_LE(double(updates.size()), 102 + std::log2(double(trials.size())));
  std::uint64_t previous = 0;
  for (const ProbabilityEstimate& u : updates) {
    ASSERT_GT(u.trials, previous);
    ASSERT_LE(u.trials, trials.size());
    previous = u.trials;
    const auto unstable = std::count_if(trials.begin(), trials.begin() + std::ptrdiff_t(u.trials),
                                        [](const Trial& t) { return counts_as_unstable(t.outcome); });
    EXPECT_EQ(u.unstable, std::uint64_t(unstable)) << "n = " << u.trials;
    EXPECT_EQ(u.p, double(unstable) / double(u.trials));
    const stats::BinomialInterval ci = stats::clopper_pearson((long long)unstable, (long long)u.trials);
    EXPECT_EQ(u.ci95.lower, ci.lower) << "n = " << u.trials;
    EXPECT_EQ(u.ci95.upper, ci.upper) << "n = " << u.trials;
  }
  EXPECT_EQ(updates.back().trials, trials.size());
}

MonteCarloResult reread(const MonteCarloResult& r) {
  return result_from_json(nlohmann::json::parse(result_text(r)), "file");
}

}  // namespace

TEST(MonteCarloLti, AppendixCGainUncertaintyMatchesTheJuryBoundaryTrialByTrial) {
  // K0 = 2, w = 0.5: K = 2 + δ ∈ [1, 3]; unstable for K > 2.3939…, a fraction (3 − K_limit)/2 = 0.30303….
  const double exact = (3 - kAppendixCLimit) / 2;
  jobs::ThreadPool pool(2);
  const MonteCarloResult r = run_lti_monte_carlo(lti_study(appendix_c_loop(2, 0.5), "r1"), options(4000, 11), pool);
  ASSERT_EQ(r.trials.size(), 4000u);
  for (const Trial& t : r.trials) {
    const double k = 2 + t.draw[0];
    if (std::abs(k - kAppendixCLimit) < 1e-9) continue;
    EXPECT_EQ(t.outcome, k > kAppendixCLimit ? TrialOutcome::Unstable : TrialOutcome::Stable) << "K = " << k;
    EXPECT_EQ(*t.spectral_abscissa > 1, k > kAppendixCLimit);  // max |z| of the closed loop
  }
  EXPECT_LE(r.estimate.ci95.lower, exact);
  EXPECT_GE(r.estimate.ci95.upper, exact);
  EXPECT_NEAR(r.estimate.p, exact, 0.03);
}

TEST(MonteCarloLti, EstimateConvergesAndItsIntervalNarrowsAsOneOverRootN) {
  const double exact = (3 - kAppendixCLimit) / 2;
  jobs::ThreadPool pool(2);
  const MonteCarloResult r = run_lti_monte_carlo(lti_study(appendix_c_loop(2, 0.5), "r1"), options(40000, 3), pool);
  const std::vector<ProbabilityEstimate> running = running_estimate(r.trials, 400);
  ASSERT_EQ(running.size(), 400u);
  EXPECT_EQ(running.back().trials, 40000u);
  EXPECT_EQ(running.back().unstable, r.estimate.unstable);
  // Width of a binomial interval ∝ √(p(1 − p)/n): 100× the trials, a tenth of the width.
  const auto width = [](const ProbabilityEstimate& e) { return e.ci95.upper - e.ci95.lower; };
  const ProbabilityEstimate& at400 = *std::find_if(running.begin(), running.end(), [](const auto& e) { return e.trials == 400; });
  EXPECT_NEAR(width(at400) / width(running.back()), 10.0, 1.0);
  EXPECT_NEAR(width(running.back()), 2 * 1.96 * std::sqrt(exact * (1 - exact) / 40000), 2e-4);
  EXPECT_NEAR(r.estimate.p, exact, 0.006);  // 3 standard errors (0.0023 each)
  EXPECT_LE(r.estimate.ci95.lower, exact);
  EXPECT_GE(r.estimate.ci95.upper, exact);
}

TEST(MonteCarloLti, TwoUncertainGainsOfAPdBearingMatchRouthHurwitz) {
  // kp ∈ [3000, 9000] with k_s/k_i = 5000: unstable share 1/3; kd ∈ [−5, 25]: 1/6; independent draws, so
  // P(unstable) = 1 − (2/3)(5/6) = 4/9.
  const PdBearing b;
  jobs::ThreadPool pool(2);
  const MonteCarloResult r = run_lti_monte_carlo(lti_study(b.model(1), "r1,r1"), options(3000, 5), pool);
  for (const Trial& t : r.trials) EXPECT_EQ(t.outcome == TrialOutcome::Stable, b.stable(t.draw[0], t.draw[1]));
  EXPECT_LE(r.estimate.ci95.lower, 4.0 / 9);
  EXPECT_GE(r.estimate.ci95.upper, 4.0 / 9);
  // Repeated blocks: one δ on both axes of two identical bearings (r2,r2) gives the same fraction.
  const MonteCarloResult two = run_lti_monte_carlo(lti_study(b.model(2), "r2,r2"), options(3000, 5), pool);
  for (std::size_t k = 0; k < two.trials.size(); ++k) EXPECT_EQ(two.trials[k].outcome, r.trials[k].outcome);
  // --scale 0.5: kp ∈ [4500, 7500], kd ∈ [2.5, 17.5]: unstable share 1/6 from kp alone.
  const MonteCarloResult half = run_lti_monte_carlo(lti_study(b.model(1), "r1,r1", 0.5), options(3000, 5), pool);
  EXPECT_LE(half.estimate.ci95.lower, 1.0 / 6);
  EXPECT_GE(half.estimate.ci95.upper, 1.0 / 6);
}

TEST(MonteCarloLti, AnIllPosedLoopCountsAsUnstable) {
  // A constant M = d (no states) with d = 1/δ₀, δ₀ the draw of trial 0: there 1 − d δ₀ vanishes (to rounding)
  // and F_u(M, δ₀) does not exist; every other trial's loop is a finite gain, stable.
  const double delta0 = draw_parameters({{"delta1", "1", 0, -1, 1}}, jobs::task_seed(1, 0))[0];
  jobs::ThreadPool pool(1);
  const MonteCarloResult r = run_lti_monte_carlo(
      lti_study(lti::StateSpace::gain(Eigen::MatrixXd::Constant(1, 1, 1 / delta0), 1.0), "r1"), options(5, 1), pool);
  EXPECT_EQ(r.trials[0].draw[0], delta0);
  EXPECT_EQ(r.trials[0].outcome, TrialOutcome::IllPosed);
  EXPECT_EQ(r.estimate.unstable, 1u);
  for (std::size_t k = 1; k < r.trials.size(); ++k) EXPECT_EQ(r.trials[k].outcome, TrialOutcome::Stable);
  for (const Trial& t : r.trials) EXPECT_FALSE(t.spectral_abscissa.has_value());  // no states
  EXPECT_EQ(summary_to_json(r)["outcomes"]["ill_posed"], 1);
}

TEST(MonteCarloLti, SameBitsWhateverTheThreadCount) {
  jobs::ThreadPool one(1), two(2);
  const LtiStudy s = lti_study(PdBearing{}.model(1), "r1,r1");
  EXPECT_EQ(result_text(run_lti_monte_carlo(s, options(500, 9), one)), result_text(run_lti_monte_carlo(s, options(500, 9), two)));
}

TEST(MonteCarloLti, CancelledAndProgress) {
  jobs::ThreadPool pool(2);
  const LtiStudy s = lti_study(PdBearing{}.model(1), "r1,r1");
  MonteCarloOptions o = options(1000, 1);
  std::vector<double> fractions;
  o.progress = [&](double f, const std::string&) { fractions.push_back(f); };
  run_lti_monte_carlo(s, o, pool);
  ASSERT_FALSE(fractions.empty());
  EXPECT_LE(fractions.size(), 101u);  // whole percents
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  o.cancel.cancel();
  EXPECT_THROW(run_lti_monte_carlo(s, o, pool), Cancelled);
}

// The running estimate of the appendix C study on two threads (trials finish out of index order): each
// update is the prefix estimate of the result, the last the result's own; a shard's counts are its own.
TEST(MonteCarloRunning, LtiUpdatesAreThePrefixEstimatesAndTheLastIsTheResults) {
  jobs::ThreadPool pool(2);
  const LtiStudy s = lti_study(appendix_c_loop(2, 0.5), "r1");
  MonteCarloOptions o = options(2000, 7);
  std::vector<ProbabilityEstimate> updates;
  o.running = [&](const ProbabilityEstimate& e) { updates.push_back(e); };
  const MonteCarloResult r = run_lti_monte_carlo(s, o, pool);
  expect_prefix_estimates(updates, r.trials);
  EXPECT_EQ(updates.back().unstable, r.estimate.unstable);
  EXPECT_EQ(updates.back().p, r.estimate.p);
  EXPECT_EQ(updates.back().ci95.lower, r.estimate.ci95.lower);
  EXPECT_EQ(updates.back().ci95.upper, r.estimate.ci95.upper);
  // Without a callback the result is the same bits.
  EXPECT_EQ(result_text(r), result_text(run_lti_monte_carlo(s, options(2000, 7), pool)));

  // On one thread the trials finish in index order: an update at every power of two and every percent of the
  // 2000 trials (a multiple of 20), none else.
  jobs::ThreadPool one(1);
  updates.clear();
  run_lti_monte_carlo(s, o, one);
  std::vector<std::uint64_t> expected, got;
  for (std::uint64_t n = 1; n <= 2000; ++n)
    if ((n & (n - 1)) == 0 || n % 20 == 0) expected.push_back(n);
  for (const ProbabilityEstimate& u : updates) got.push_back(u.trials);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(expected.size(), 111u);  // 1, 2, 4, … 1024 and 20, 40, … 2000

  updates.clear();
  o.shard = {2, 3};
  const MonteCarloResult part = run_lti_monte_carlo(s, o, pool);
  expect_prefix_estimates(updates, part.trials);
  EXPECT_EQ(updates.back().trials, 667u);  // trials 666 … 1332
  EXPECT_EQ(updates.back().unstable, part.estimate.unstable);
}

// Cancelled from its own callback: the last update is the estimate of the study of that many trials with the
// same seed (trial i depends on (seed, i) alone), so a plot of the updates ends where the run stopped.
TEST(MonteCarloRunning, ACancelledRunsLastUpdateIsTheShorterStudysEstimate) {
  jobs::ThreadPool pool(2);
  const LtiStudy s = lti_study(appendix_c_loop(2, 0.5), "r1");
  MonteCarloOptions o = options(20000, 3);
  std::vector<ProbabilityEstimate> updates;
  o.running = [&](const ProbabilityEstimate& e) {
    updates.push_back(e);
    if (e.trials >= 5000) o.cancel.cancel();
  };
  EXPECT_THROW(run_lti_monte_carlo(s, o, pool), Cancelled);
  ASSERT_FALSE(updates.empty());
  const std::uint64_t n = updates.back().trials;
  EXPECT_GE(n, 5000u);
  EXPECT_LT(n, 20000u);
  const MonteCarloResult shorter = run_lti_monte_carlo(s, options(std::int64_t(n), 3), pool);
  expect_prefix_estimates(updates, shorter.trials);
  EXPECT_EQ(updates.back().unstable, shorter.estimate.unstable);
}

// The nonlinear form learns its outcomes a batch of 64 simulations at a time: 70 trials report at 64 and 70.
TEST(MonteCarloRunning, NonlinearReportsAfterEachBatchOfSimulations) {
  const NonlinearStudy s = sensed_study(0.05, "K_P=±90%");
  jobs::ThreadPool pool(2);
  MonteCarloOptions o = options(70, 4);
  std::vector<ProbabilityEstimate> updates;
  o.running = [&](const ProbabilityEstimate& e) { updates.push_back(e); };
  const MonteCarloResult r = run_nonlinear_monte_carlo(s, o, pool);
  expect_prefix_estimates(updates, r.trials);
  ASSERT_EQ(updates.size(), 2u);
  EXPECT_EQ(updates[0].trials, 64u);
  EXPECT_EQ(updates.back().unstable, r.estimate.unstable);
  EXPECT_GT(r.estimate.unstable, 0u);  // kp down to 2000 A/m delevitates: the counts are not all zero
}

TEST(MonteCarloShards, MergeGivesTheWholeStudyByteForByte) {
  jobs::ThreadPool pool(2);
  const LtiStudy s = lti_study(appendix_c_loop(2, 0.5), "r1");
  const std::string whole = result_text(run_lti_monte_carlo(s, options(101, 42), pool));
  std::vector<MonteCarloResult> shards;
  std::vector<std::string> names;
  for (std::uint64_t k : {3, 1, 2}) {  // any order
    const MonteCarloResult part = run_lti_monte_carlo(s, options(101, 42, {k, 3}), pool);
    EXPECT_EQ(part.trials.front().index, (k - 1) * 101 / 3);
    shards.push_back(reread(part));  // through the file's text, as `montecarlo merge` reads it
    names.push_back("shard" + std::to_string(k) + ".json");
  }
  EXPECT_EQ(shards[0].shard.text(), "3/3");
  EXPECT_EQ(result_text(merge_shards(shards, names)), whole);
  EXPECT_EQ(result_text(reread(merge_shards(shards, names))), whole);
}

TEST(MonteCarloShards, MergeRefusesOtherStudiesMissingAndRepeatedShards) {
  jobs::ThreadPool pool(2);
  const LtiStudy s = lti_study(appendix_c_loop(2, 0.5), "r1");
  const MonteCarloResult a = run_lti_monte_carlo(s, options(30, 1, {1, 2}), pool),
                         b = run_lti_monte_carlo(s, options(30, 1, {2, 2}), pool),
                         other_seed = run_lti_monte_carlo(s, options(30, 2, {2, 2}), pool),
                         other_model = run_lti_monte_carlo(lti_study(appendix_c_loop(2, 0.6), "r1"), options(30, 1, {2, 2}), pool),
                         of_three = run_lti_monte_carlo(s, options(30, 1, {2, 3}), pool);
  EXPECT_TRUE(contains(invalid_input_message([&] { merge_shards({a, other_seed}, {"a.json", "b.json"}); }), "b.json: not a shard of the study in a.json ('seed' is 2 here and 1 there)"));
  EXPECT_TRUE(contains(invalid_input_message([&] { merge_shards({a, other_model}, {"a.json", "b.json"}); }), "'model_digest' is"));
  EXPECT_TRUE(contains(invalid_input_message([&] { merge_shards({a}, {"a.json"}); }), "shards missing: 2/2"));
  EXPECT_TRUE(contains(invalid_input_message([&] { merge_shards({a, b, a}, {"a.json", "b.json", "c.json"}); }), "c.json: shard 1/2 again (also a.json)"));
  EXPECT_TRUE(contains(invalid_input_message([&] { merge_shards({a, of_three}, {"a.json", "b.json"}); }), "b.json: is shard 2/3, but a.json is one of 2"));
  EXPECT_NO_THROW(merge_shards({b, a}, {"b.json", "a.json"}));
}

TEST(MonteCarloJson, ReadingRefusesEditedTrialsAndOtherFormats) {
  jobs::ThreadPool pool(1);
  const MonteCarloResult r = run_lti_monte_carlo(lti_study(appendix_c_loop(2, 0.5), "r1"), options(10, 1, {2, 2}), pool);
  const nlohmann::json j = nlohmann::json::parse(result_text(r));
  EXPECT_EQ(j["shard"]["first_trial"], 5);
  const auto refused = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json e = j;
    edit(e);
    return invalid_input_message([&] { result_from_json(e, "r.json"); });
  };
  EXPECT_TRUE(contains(refused([](auto& e) { e["trials"][3]["draw"][0] = 0.25; }), "r.json: trials[3].draw: is not the draw"));
  EXPECT_TRUE(contains(refused([](auto& e) { e["trials"][1]["seed"] = 7; }), "r.json: trials[1].seed: does not derive"));
  EXPECT_TRUE(contains(refused([](auto& e) { e["trials"][0]["outcome"] = "levitated"; }), "trials[0].outcome: expected \"stable\""));
  EXPECT_TRUE(contains(refused([](auto& e) { e["trials"].erase(2); }), "r.json: trials: expected an array of the 5 trials 5 … 9"));
  EXPECT_TRUE(contains(refused([](auto& e) { e["format"] = "ambstudio.montecarlo/2"; }), "r.json: format"));
  EXPECT_TRUE(contains(refused([](auto& e) { e["shard"]["first_trial"] = 4; }), "r.json: shard"));
  EXPECT_TRUE(contains(refused([](auto& e) { e["study"]["form"] = "magic"; }), "study.form"));
  EXPECT_TRUE(contains(refused([](auto& e) { e["study"].erase("seed"); }), "study: missing 'seed'"));
  // Reread, the result is the same; its summary is recomputed from the trials.
  nlohmann::json edited_summary = j;
  edited_summary["summary"]["p_unstable"] = 0.99;
  EXPECT_EQ(result_text(result_from_json(edited_summary, "r.json")), result_text(r));
}

TEST(MonteCarloNonlinear, StaticSagCriterionSeparatesDelevitatingFromLevitatingGains) {
  // The sensed bearing (table 2.1) under gravity: the rotor sags to y = m g/(k_i kp − k_s), which reaches the
  // retainer clearance c for kp below (k_s + m g/c)/k_i; k_i and k_s from the reluctance network's force
  // surface at the centre (engine/amb/force_surface.hpp). kp drawn in 20 000 A/m · (1 ± 90 %); trials well
  // below the limit must delevitate, those well above it levitate (the band between is where the
  // linearization's error lies: not checked).
  const amb::SystemParameters p = amb::load_system("sensed");
  const amb::ForceSurface f = amb::force_surface(p, {});
  const double limit = (f.position_stiffness + p.mass * p.gravitational_acceleration / p.retainer_clearance) / f.current_stiffness;
  const NonlinearStudy s = sensed_study(0.1, "K_P=±90%");
  jobs::ThreadPool pool(2);
  const MonteCarloResult r = run_nonlinear_monte_carlo(s, options(24, 4), pool);
  int below = 0, above = 0;
  for (const Trial& t : r.trials) {
    const double kp = t.draw[0];
    EXPECT_GE(kp, 2000 * (1 - 1e-12));
    EXPECT_LE(kp, 38000 * (1 + 1e-12));
    if (kp < 0.85 * limit) {
      ++below;
      EXPECT_EQ(t.outcome, TrialOutcome::Delevitated) << "kp = " << kp;
      EXPECT_TRUE(t.delevitation_time_s.has_value());
    } else if (kp > 1.25 * limit) {
      ++above;
      EXPECT_EQ(t.outcome, TrialOutcome::Levitated) << "kp = " << kp;
      EXPECT_LT(t.max_radial_m, p.retainer_clearance);
    }
  }
  EXPECT_GT(below, 0);  // the seed draws on both sides: the test sees both outcomes
  EXPECT_GT(above, 0);
  EXPECT_EQ(r.study.parameters[0].name, "kp");
  EXPECT_EQ(r.study.parameters[0].unit, "A/m");
}

TEST(MonteCarloNonlinear, ShardsMergeIntoTheWholeStudy) {
  NonlinearStudy s = sensed_study(0.03, "kd=±50%,kp=±85%");
  s.trial.excitation = "multisine:amplitude=20e-6,f0=5,f1=46";
  jobs::ThreadPool pool(2);
  const std::string whole = result_text(run_nonlinear_monte_carlo(s, options(5, 8), pool));
  const MonteCarloResult a = reread(run_nonlinear_monte_carlo(s, options(5, 8, {1, 2}), pool)),
                         b = reread(run_nonlinear_monte_carlo(s, options(5, 8, {2, 2}), pool));
  EXPECT_EQ(result_text(merge_shards({b, a}, {"b", "a"})), whole);
  // Another excitation is another study, even with the same options.
  s.trial.excitation = "multisine:amplitude=30e-6,f0=5,f1=46";
  const MonteCarloResult c = run_nonlinear_monte_carlo(s, options(5, 8, {2, 2}), pool);
  EXPECT_TRUE(contains(invalid_input_message([&] { merge_shards({a, c}, {"a", "c"}); }), "'inputs_digest' is"));
}

TEST(MonteCarloNonlinear, CancelledBetweenTrialsAndReportsProgress) {
  const NonlinearStudy s = sensed_study(0.02, "kd=±10%");
  jobs::ThreadPool pool(1);
  MonteCarloOptions o = options(4, 1);
  std::vector<double> fractions;
  o.progress = [&](double f, const std::string&) { fractions.push_back(f); };
  run_nonlinear_monte_carlo(s, o, pool);
  EXPECT_EQ(fractions, (std::vector<double>{0.25, 0.5, 0.75, 1.0}));
  // Cancelled at the first trial's end: the running simulations stop, the study throws.
  fractions.clear();
  o.progress = [&](double f, const std::string&) {
    fractions.push_back(f);
    o.cancel.cancel();
  };
  EXPECT_THROW(run_nonlinear_monte_carlo(s, o, pool), Cancelled);
  EXPECT_EQ(fractions.size(), 1u);
}

TEST(MonteCarloInput, VaryParsesKeysAndRangesAndNamesWhatIsWrong) {
  const std::vector<ParameterVariation> v = parse_variations("K_D=±80%, kp=+-19%,mass=±0.1%");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].key, "kd");
  EXPECT_DOUBLE_EQ(v[0].relative, 0.8);
  EXPECT_EQ(v[1].key, "kp");
  EXPECT_DOUBLE_EQ(v[1].relative, 0.19);
  EXPECT_EQ(v[2].key, "mass");
  const auto message = [](const std::string& text) { return invalid_input_message([&] { parse_variations(text); }); };
  EXPECT_TRUE(contains(message("kx=±5%"), "--vary item 1 'kx=±5%': unknown parameter 'kx' (expected K_P, K_I, K_D or a number key"));
  EXPECT_TRUE(contains(message("kx=±5%"), "kd"));
  EXPECT_TRUE(contains(message("saturation=±5%"), "unknown parameter 'saturation'"));  // a switch
  EXPECT_TRUE(contains(message("kd=50%"), "expected ±P% or +-P%"));
  EXPECT_TRUE(contains(message("kd=±50"), "expected ±P% or +-P%"));
  EXPECT_TRUE(contains(message("kd=±abc%"), "'abc' is not a number of percent"));
  EXPECT_TRUE(contains(message("kd=±0%"), "strictly between 0 and 100 %"));
  EXPECT_TRUE(contains(message("kd=±100%"), "strictly between 0 and 100 %"));
  EXPECT_TRUE(contains(message("kd=±-5%"), "strictly between 0 and 100 %"));
  EXPECT_TRUE(contains(message("kd"), "expected KEY=±P%"));
  EXPECT_TRUE(contains(message("kd=±5%,"), "--vary item 2 ''"));
  EXPECT_TRUE(contains(message("kd=±5%,K_D=±6%"), "--vary item 2 'K_D=±6%': parameter 'kd' is varied twice"));
}

TEST(MonteCarloInput, ShardTrialsAndBlocksAreCheckedBeforeAnyTrial) {
  EXPECT_EQ(parse_shard("3/8").index, 3u);
  EXPECT_EQ(parse_shard("3/8").count, 8u);
  EXPECT_EQ(parse_shard("1/1").first_trial(10), 0u);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/3", "1/3/4", "", " 1/3"})
    EXPECT_TRUE(contains(invalid_input_message([&] { parse_shard(bad); }), "--shard '")) << bad;
  EXPECT_TRUE(contains(invalid_input_message([] { parse_shard("4/3"); }), "the shard K must lie in 1 … N (3)"));
  jobs::ThreadPool pool(1);
  const LtiStudy s = lti_study(appendix_c_loop(2, 0.5), "r1");
  EXPECT_TRUE(contains(invalid_input_message([&] { run_lti_monte_carlo(s, options(0, 1), pool); }), "--trials: must lie in 1 … 10000000"));
  EXPECT_TRUE(contains(invalid_input_message([&] { run_lti_monte_carlo(s, options(-5, 1), pool); }), "got -5"));
  EXPECT_TRUE(contains(invalid_input_message([&] { run_lti_monte_carlo(s, options(3, 1, {4, 5}), pool); }), "--shard '4/5': a study of 3 trials has at most 3 shards"));
  EXPECT_TRUE(contains(invalid_input_message([&] { run_lti_monte_carlo(lti_study(appendix_c_loop(2, 0.5), "c1"), options(3, 1), pool); }), "--blocks item 1 'c1': the Monte Carlo draws real parameters"));
  EXPECT_TRUE(contains(invalid_input_message([&] { run_lti_monte_carlo(lti_study(appendix_c_loop(2, 0.5), "r1,r2"), options(3, 1), pool); }), "test model: the blocks r1,r2 close the first 3 inputs (w = Δ z) and the first 3 outputs (z) of the model; it has 2 inputs and 2 outputs"));
  EXPECT_TRUE(contains(invalid_input_message([&] { run_lti_monte_carlo(lti_study(appendix_c_loop(2, 0.5), "r1", 0), options(3, 1), pool); }), "--scale"));
}

TEST(MonteCarloInput, NonlinearRangesTheSystemCannotTakeAreRefusedBeforeAnyTrial) {
  jobs::ThreadPool pool(1);
  NonlinearStudy s;
  s.trial.system = "sensed";
  s.vary = parse_variations("K_I=±50%");  // the sensed bearing's PD controller has ki = 0
  EXPECT_TRUE(contains(invalid_input_message([&] { run_nonlinear_monte_carlo(s, options(3, 1), pool); }), "--vary ki: its nominal value in system 'sensed' is 0 A/(m s)"));
  s.vary = parse_variations("duty_max=±60%");  // 0.75 · 0.4 = 0.3: the limits no longer include 50 %
  EXPECT_TRUE(contains(invalid_input_message([&] { run_nonlinear_monte_carlo(s, options(3, 1), pool); }),
                       "--vary duty_max = 0.3 (an end of its range): keys 'duty_min'/'duty_max': the limits must include 50 %"));
  s.vary.clear();
  EXPECT_TRUE(contains(invalid_input_message([&] { run_nonlinear_monte_carlo(s, options(3, 1), pool); }), "--vary: expected at least one"));
  s.vary = parse_variations("kd=±5%");
  s.trial.system = "no_such_system";
  EXPECT_TRUE(contains(invalid_input_message([&] { run_nonlinear_monte_carlo(s, options(3, 1), pool); }), "no_such_system"));
}
