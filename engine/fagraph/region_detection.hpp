#pragma once
// Region detection of the frequency-amplitude graph: steps 2–7 of the algorithm of reference section
// 3.2.3, as a pure function of one recorded sweep response. Regions (section 3.2.2): A pure LTI behaviour,
// B a drifting bias level, C oscillations much slower than the input, D delevitation. The choices the text
// leaves open are listed, with their reasons, in engine/fagraph/README.md ("Region detection").
#include <optional>
#include <vector>

namespace ambstudio::fagraph {

/// One sweep's response, sampled at increasing times. All vectors have the same length.
struct RegionTrace {
  std::vector<double> time_s;        ///< strictly increasing
  std::vector<double> y_m;           ///< measured y rotor position (the axis gravity acts on, section 3.2.2)
  std::vector<double> radial_m;      ///< |(x, y)|; may be empty when delevitation_time_s says it all
  std::vector<double> frequency_hz;  ///< the excitation's instantaneous frequency at each sample
  /// The instant of contact as the simulator's root finding found it (more exact than the samples);
  /// absent = the first sample whose radial position reaches the clearance, if any.
  std::optional<double> delevitation_time_s;
};

struct RegionDetectionOptions {
  /// ζ of step 6, in metres: the largest change, between successive periods, of the short-time averaged
  /// signal's gradient in metres per period (its second difference, see the README). Reference: 2·10⁻⁸.
  double zeta_m = 2e-8;
  /// Step 4: a period at least this many times the one before it starts region C ("e.g. it doubles").
  double period_growth = 2.0;
  /// Step 7 / region D: radial position that counts as delevitation (the retainer's 250 µm, section 3.2.3).
  double clearance_m = 250e-6;
  /// Samples before this instant are not analysed (the loop settling before the sweep starts).
  double analysis_start_s = 0.0;
};

/// Onsets found in one trace, each the time and the instantaneous frequency there; absent = not reached.
struct RegionOnsets {
  std::optional<double> t_ab_s, t_bc_s, t_d_s;
  std::optional<double> f_ab_hz, f_bc_hz, f_d_hz;
  double median_y_m = 0;            ///< step 2: the bias of a fictional LTI response
  int periods = 0;                  ///< step 3: intervals between successive falling crossings analysed
  /// Largest |gradient change| (step 6) and period ratio (step 4) before the respective onset (or over the
  /// whole trace when not reached): how close the trace came to each threshold.
  double largest_gradient_change_m = 0;
  double largest_period_ratio = 0;
  double end_frequency_hz = 0;      ///< instantaneous frequency at the last analysed sample
};

/// Throws InvalidInput naming the option (zeta, period_growth, clearance, analysis_start) if it is not a
/// finite number in its range (ζ > 0, growth > 1, clearance > 0).
void validate_detection_options(const RegionDetectionOptions& options);

/// Steps 2–7 on `trace`. Throws InvalidInput naming the field for unequal lengths, non-increasing or
/// non-finite samples, fewer than three samples, or non-positive options.
RegionOnsets detect_regions(const RegionTrace& trace, const RegionDetectionOptions& options = {});

}  // namespace ambstudio::fagraph
