#pragma once
// Evaluating an excitation against a frequency-amplitude graph (reference section 5.1.1, figure 5.1): its
// amplitude spectrum laid over the graph, and the share of its power that falls in each region at its
// amplitude.
#include <optional>
#include <vector>

#include "fagraph/consistency.hpp"
#include "signals/excitation.hpp"

namespace ambstudio::fagraph {

/// One-sided amplitude spectrum of a record: the peak amplitude a sine at each bin would have (2|X_k|/N,
/// |X_0|/N at DC), from the whole record with a rectangular window (excitations are made of whole periods).
struct AmplitudeSpectrum {
  std::vector<double> frequency_hz;
  std::vector<double> amplitude;  ///< in the record's unit
};
/// Of the excitation's first channel. Throws InvalidInput for fewer than two samples.
AmplitudeSpectrum amplitude_spectrum(const signals::Excitation& excitation);

struct ExcitationEvaluation {
  double peak_amplitude = 0;  ///< max |x| of the first channel: the amplitude the graph is read at
  BoundaryRow row;            ///< the graph row it is judged by: the smallest amplitude ≥ the peak
  /// Shares of the power above DC (Σ|X_k|², k ≥ 1) below f_ab (A), in [f_ab, f_bc) (B), [f_bc, f_d) (C),
  /// ≥ f_d (D), and above the row's end frequency where the sweep saw nothing (unknown); they sum to 1.
  /// A boundary not reached extends the region below it to the end frequency.
  double share_a = 0, share_b = 0, share_c = 0, share_d = 0, share_unknown = 0;
};

/// Throws InvalidInput naming "excitation" when its peak lies above the graph's largest amplitude (the graph
/// says nothing there) or is zero, and "rows" for an empty graph.
ExcitationEvaluation evaluate_excitation(const std::vector<BoundaryRow>& rows, const signals::Excitation& excitation);

}  // namespace ambstudio::fagraph
