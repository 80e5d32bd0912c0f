#pragma once
// The two criteria of reference section 3.2.3 by which ζ is judged, checked on a finished graph and
// reported, never smoothed away: within a row the boundaries are ordered (f_ab ≤ f_bc ≤ f_d), and each
// boundary is a non-increasing function of the amplitude.
#include <optional>
#include <string>
#include <vector>

namespace ambstudio::fagraph {

/// The boundaries of one amplitude, as consistency checking sees them.
struct BoundaryRow {
  double amplitude = 0;
  std::optional<double> f_ab_hz, f_bc_hz, f_d_hz;
  /// Highest frequency the row observed (the sweep's end, or f_d): a boundary not reached lies above it.
  double end_frequency_hz = 0;
};

enum class Boundary { AB, BC, D };
const char* boundary_name(Boundary b);  ///< "f_ab", "f_bc", "f_d"

struct ConsistencyIssue {
  enum class Kind {
    Order,       ///< in `row`, `boundary` lies above the later boundary `other`
    Monotonic,   ///< `boundary` in `row` lies above its value at the smaller amplitude of `other_row`
  } kind;
  Boundary boundary;
  Boundary other;     ///< Order: the boundary it exceeds; Monotonic: the same boundary
  int row = 0;        ///< index into the rows (ascending amplitude)
  int other_row = 0;  ///< Monotonic: the earlier row; Order: the same row
  /// By how much, in Hz. When `boundary` was not reached it is only known to lie above the row's end
  /// frequency, and excess_hz is that lower bound (at_least = true).
  double excess_hz = 0;
  bool at_least = false;
  std::string message;
};

struct ConsistencyOptions {
  /// Rises up to this much are not reported as monotonicity failures: the boundaries are quantised to the
  /// sweep's steps, so one step (the graph's default) is the resolution.
  double tolerance_hz = 0;
};

struct Consistency {
  bool consistent = true;
  double tolerance_hz = 0;
  std::vector<ConsistencyIssue> issues;
};

/// Checks rows sorted by ascending amplitude. Ordering compares the boundaries a row reached (f_ab with
/// f_bc, f_bc with f_d; the analysis ends at f_d, so f_ab ≤ f_d always): a region that never showed before
/// the next one (C skipped before delevitation) is not a failure. Monotonicity compares each row with the
/// lowest value of the boundary at every smaller amplitude, a boundary not reached counting as above the
/// row's end frequency.
Consistency check_consistency(const std::vector<BoundaryRow>& rows, const ConsistencyOptions& options = {});

}  // namespace ambstudio::fagraph
