#pragma once
// The weight fitter of reference section 4.4.3, as the thesis states it: the ETFE is replaced by the
// piecewise-linear curve through its peaks (peak_envelope.hpp), and real poles and zeros are added from low to
// high frequency as a person draws first-order Bode asymptotes, until the fitted magnitude stays within
// thresholds (in dB) of that curve. Footnote 12: real poles and zeros only.
#include "uncertainty/weight_fit.hpp"

namespace ambstudio::uncertainty {

struct ThesisWeightFitOptions {
  int peaks = 12;  ///< intervals of the preprocessing (the reference identifies twelve peaks); ≥ 1
  /// Step 3(c)i: a zero is proposed where the curve is more than this above the fit [dB], > 0.
  double zero_threshold_db = 3.0;
  /// Step 3(c)ii: a pole is proposed where the curve is more than this below the fit [dB], > 0. Footnote 13:
  /// unequal thresholds give conservative (larger pole threshold) or optimistic fits.
  double pole_threshold_db = 3.0;
  /// Footnote 16: after n consecutive rejected proposals the search index advances by n + 1 instead of 1.
  bool accelerate = true;
  /// A bound on the proposals (the thesis gives none): reaching it ends the search unfinished
  /// (WeightFit::within_tolerance false, said in the description). ≥ 1.
  int max_proposals = 100000;
};

/// Steps of section 4.4.3 (cited in the source). The result's tol_db is the larger threshold; iterations counts
/// the proposals. InvalidInput for options out of range; the data are checked (check_magnitude_data).
WeightFit fit_weight_thesis(const MagnitudeData& data, const ThesisWeightFitOptions& options = {});

}  // namespace ambstudio::uncertainty
