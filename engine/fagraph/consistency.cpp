#include "fagraph/consistency.hpp"

#include <array>
#include "core/message_text.hpp"

namespace ambstudio::fagraph {
namespace {

constexpr std::array<Boundary, 3> kBoundaries{Boundary::AB, Boundary::BC, Boundary::D};

const std::optional<double>& value(const BoundaryRow& r, Boundary b) {
  return b == Boundary::AB ? r.f_ab_hz : b == Boundary::BC ? r.f_bc_hz : r.f_d_hz;
}

std::string hz(double v) { return format_number(v) + " Hz"; }

// An earlier boundary (b) must not lie above a later one (later) in the same row, where both were reached.
void check_order(const std::vector<BoundaryRow>& rows, int i, Boundary b, Boundary later, Consistency& c) {
  const BoundaryRow& r = rows[std::size_t(i)];
  const auto& lo = value(r, b);
  const auto& hi = value(r, later);
  if (!lo || !hi || *lo <= *hi) return;
  ConsistencyIssue issue{ConsistencyIssue::Kind::Order, b, later, i, i, *lo - *hi, false, ""};
  issue.message = "amplitude " + format_number(r.amplitude) + ": " + boundary_name(b) + " = " + hz(*lo) +
                  " lies above " + boundary_name(later) + " = " + hz(*hi);
  c.issues.push_back(issue);
}

// Each boundary against its lowest value at smaller amplitudes.
void check_monotonic(const std::vector<BoundaryRow>& rows, Boundary b, double tolerance, Consistency& c) {
  std::optional<double> lowest;
  int lowest_row = 0;
  for (int i = 0; i < int(rows.size()); ++i) {
    const BoundaryRow& r = rows[std::size_t(i)];
    const auto& v = value(r, b);
    const double seen = v ? *v : r.end_frequency_hz;  // not reached: above the end frequency
    if (lowest && seen > *lowest + tolerance) {
      ConsistencyIssue issue{ConsistencyIssue::Kind::Monotonic, b, b, i, lowest_row, seen - *lowest, !v, ""};
      issue.message = std::string(boundary_name(b)) + " at amplitude " + format_number(r.amplitude) +
                      (v ? " = " + hz(*v) : " not reached below " + hz(r.end_frequency_hz)) + " lies above " +
                      hz(*lowest) + " at the smaller amplitude " + format_number(rows[std::size_t(lowest_row)].amplitude);
      c.issues.push_back(issue);
    }
    if (v && (!lowest || *v < *lowest)) {
      lowest = v;
      lowest_row = i;
    }
  }
}

}  // namespace

const char* boundary_name(Boundary b) {
  return b == Boundary::AB ? "f_ab" : b == Boundary::BC ? "f_bc" : "f_d";
}

Consistency check_consistency(const std::vector<BoundaryRow>& rows, const ConsistencyOptions& options) {
  Consistency c;
  c.tolerance_hz = options.tolerance_hz;
  for (int i = 0; i < int(rows.size()); ++i) {
    check_order(rows, i, Boundary::AB, Boundary::BC, c);
    check_order(rows, i, Boundary::BC, Boundary::D, c);
  }
  for (Boundary b : kBoundaries) check_monotonic(rows, b, options.tolerance_hz, c);
  c.consistent = c.issues.empty();
  return c;
}

}  // namespace ambstudio::fagraph
