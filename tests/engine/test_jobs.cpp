// Thread pool: results independent of thread count, cancellation, error propagation, progress.
#include <gtest/gtest.h>

#include <random>

#include "core/errors.hpp"
#include "jobs/thread_pool.hpp"

using namespace ambstudio;
using namespace ambstudio::jobs;

namespace {
double seeded_work(std::size_t i) {
  std::mt19937_64 rng(task_seed(42, i));
  std::normal_distribution<double> g;
  double s = 0;
  for (int k = 0; k < 1000; ++k) s += g(rng);
  return s;
}
}  // namespace

TEST(ThreadPool, ResultsAreIdenticalForOneAndTwoThreads) {
  ThreadPool one(1), two(2);
  EXPECT_EQ(one.threads(), 1);
  EXPECT_EQ(two.threads(), 2);
  const auto a = one.map(64, seeded_work);
  const auto b = two.map(64, seeded_work);
  EXPECT_EQ(a, b);  // bitwise
  // Serial reference computed without the pool.
  for (std::size_t i = 0; i < 64; ++i) EXPECT_EQ(a[i], seeded_work(i));
}

TEST(ThreadPool, ProgressReachesOneAndCancellationStops) {
  ThreadPool pool(2);
  double last = 0;
  int calls = 0;
  BatchOptions o;
  o.progress = [&](double f, const std::string&) { last = std::max(last, f), ++calls; };
  pool.map(20, [](std::size_t i) { return int(i); }, o);
  EXPECT_EQ(calls, 20);
  EXPECT_DOUBLE_EQ(last, 1.0);
  BatchOptions c;
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.map(1000, [&](std::size_t i) {
                      if (i == 3) c.cancel.cancel();
                      ++ran;
                      return 0;
                    }, c),
               Cancelled);
  EXPECT_LT(ran.load(), 1000);
}

TEST(ThreadPool, FirstTaskErrorPropagatesAndSubmitRunsAsync) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.map(10, [](std::size_t i) -> int {
                      if (i == 5) throw InvalidInput("task 5 failed");
                      return 0;
                    }),
               InvalidInput);
  auto f = pool.submit([] { return 6 * 7; });
  EXPECT_EQ(f.get(), 42);
  EXPECT_NE(task_seed(1, 0), task_seed(1, 1));
  EXPECT_NE(task_seed(1, 0), task_seed(2, 0));
}
