#pragma once
// The lowest-order over-bound of an ETFE (issue 13's "better fitter"): a stable, minimum-phase, proper weight W
// with as few poles as possible that covers every sample of the ETFE and rises at most tol_db above its upper
// envelope U (weight_fit.hpp). The reference's fitter of section 4.4.3 needed 48 zeros and 58 poles for its
// 3 dB (figure 4.8); this one tries n = 1, 2, … poles and stops at the first n that meets the tolerance.
//
// The method (engine/uncertainty/README.md has the details):
//   W(s) = K·Π zero sections / Π pole sections, each section of unit DC gain, first order (1 + s/a) or second
//   order (1 + 2ζ s/ω₀ + s²/ω₀²) with a, ω₀ > 0 and ζ > 0 (ζ ≥ 1: two real roots), so W is stable and minimum
//   phase by construction; n poles are ⌊n/2⌋ second-order sections and one first-order section if n is odd,
//   which covers every set of n stable poles (likewise the zeros).
//   For a shape F (W in dB without its gain), the smallest gain that covers every sample is g = max_k(m_k − F_k),
//   and the over-bound is then J = max_k(m_k − F_k) + max_k(F_k − U_k): the band [m, U + J] that F fits. J is
//   minimized over the corners and dampings by quasi-Newton (BFGS) on its soft-max smoothing
//   τ·ln Σ exp(·/τ), with τ lowered from 2 dB to 0.02 dB, on the samples that can bind (in each of 256
//   log-frequency bins the highest sample and the one with the lowest U); corners are kept within a decade below
//   and above the data and ζ within 10⁻³ … 10 by tanh maps, so that W does not run off beyond the data.
//   Starting points at n poles: the best fit of n − 1 poles with one more pole–zero pair that cancels exactly
//   (inserted where the fit binds: so n never does worse than n − 1) and with one more pole at the top of the
//   data; at n = 1, the corners spread evenly over the data.
#include "uncertainty/weight_fit.hpp"

namespace ambstudio::uncertainty {

struct LowestOrderWeightFitOptions {
  int peaks = 12;       ///< intervals of the upper envelope U (peak_envelope.hpp); ≥ 1
  double tol_db = 3.0;  ///< the largest over-bound above U accepted [dB], > 0
  int max_order = 8;    ///< the most poles tried, 1 … 20; if none meets tol_db, the best fit with this many
};

/// The fit of the lowest order (poles) meeting tol_db, and among the zero counts at that order the smallest
/// over-bound; if no order up to max_order meets it, the best at max_order with within_tolerance false.
/// max_under_db is 0 up to rounding. InvalidInput for options out of range; the data are checked.
WeightFit fit_weight_lowest_order(const MagnitudeData& data, const LowestOrderWeightFitOptions& options = {});

}  // namespace ambstudio::uncertainty
