#pragma once
// Excitation design from a frequency-amplitude graph (reference section 5.1.1): signals whose content stays in
// region A at their amplitude — a random-phase multisine over [f_min, f_ab) and a rectangular wave — each
// with its band, crest factor and evaluation against the graph.
#include <cstdint>
#include <vector>

#include "fagraph/excitation_evaluation.hpp"

namespace ambstudio::fagraph {

struct ExcitationDesignOptions {
  double amplitude = 0;      ///< peak, SI units of the graph's injection point
  double f_min_hz = 5.0;     ///< lower band edge (the reference's choice, "typically 5 Hz", to keep records short)
  double duration_s = 1.0;   ///< record length: line spacing 1/duration for the multisine (whole periods)
  double rate_hz = 10000.0;
  std::uint64_t seed = 1;    ///< the multisine's phases
};

struct DesignedExcitation {
  signals::Excitation excitation;
  ExcitationEvaluation evaluation;  ///< against the graph, at the excitation's own peak
};

struct ExcitationDesign {
  BoundaryRow row;            ///< the graph row designed for: the smallest amplitude ≥ the requested one
  double band_low_hz = 0;     ///< = f_min
  /// = the row's f_ab, or where B was not reached the next boundary reached or the row's end frequency (the
  /// highest frequency known to be region A). The multisine's lines lie below it.
  double band_high_hz = 0;
  DesignedExcitation multisine;
  /// At band_low_hz, so that most of its power (the odd harmonics fall off as 1/k²) lies low in region A;
  /// its evaluation says how much does not.
  DesignedExcitation rectangular;
};

/// Throws InvalidInput naming "amplitude" (not finite and > 0, or above the graph's largest), "f_min" (not
/// below the band's top), "rows" (empty), or the generators' fields.
ExcitationDesign design_excitation(const std::vector<BoundaryRow>& rows, const ExcitationDesignOptions& options);

}  // namespace ambstudio::fagraph
