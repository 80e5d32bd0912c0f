#include "stats/binomial_interval.hpp"

#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::stats {

BinomialInterval clopper_pearson(long long events, long long trials, double confidence) {
  require(trials >= 1, "binomial interval", "needs at least one trial, got " + std::to_string(trials));
  require(events >= 0 && events <= trials, "binomial interval",
          "events must lie in 0 … " + std::to_string(trials) + ", got " + std::to_string(events));
  require(std::isfinite(confidence) && confidence > 0 && confidence < 1, "binomial interval",
          "confidence must lie strictly between 0 and 1, got " + format_number(confidence));
  const double alpha = 1 - confidence, k = double(events), n = double(trials);
  BinomialInterval b;
  if (events > 0) b.lower = boost::math::ibeta_inv(k, n - k + 1, alpha / 2);
  if (events < trials) b.upper = boost::math::ibeta_inv(k + 1, n - k, 1 - alpha / 2);
  return b;
}

}  // namespace ambstudio::stats
