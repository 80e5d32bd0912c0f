#pragma once
// Confidence intervals for a binomial proportion (a Monte Carlo estimate of a probability: k events in n
// independent trials). The exact interval of Clopper & Pearson (1934), from quantiles of the beta
// distribution (Boost.Math's inverse of the regularized incomplete beta function).

namespace ambstudio::stats {

struct BinomialInterval {
  double lower = 0;
  double upper = 1;
};

/// The central Clopper–Pearson interval at `confidence` (1 − α) for `events` out of `trials`: the p with
/// P(X ≥ k | p) = α/2 and P(X ≤ k | p) = α/2 for X ~ Binomial(n, p), i.e.
///   lower = B⁻¹(α/2; k, n − k + 1) (0 for k = 0),   upper = B⁻¹(1 − α/2; k + 1, n − k) (1 for k = n),
/// with B⁻¹(q; a, b) the q-quantile of Beta(a, b). It covers p with probability ≥ confidence for every p.
/// Throws InvalidInput unless trials ≥ 1, 0 ≤ events ≤ trials and 0 < confidence < 1.
BinomialInterval clopper_pearson(long long events, long long trials, double confidence = 0.95);

}  // namespace ambstudio::stats
