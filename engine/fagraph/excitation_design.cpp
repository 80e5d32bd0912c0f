#include "fagraph/excitation_design.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::fagraph {
namespace {

const BoundaryRow& row_for(const std::vector<BoundaryRow>& rows, double amplitude) {
  require(!rows.empty(), "rows", "the graph has no rows");
  require(std::isfinite(amplitude) && amplitude > 0, "amplitude", "must be a finite number > 0");
  const auto at = std::find_if(rows.begin(), rows.end(), [&](const BoundaryRow& r) { return r.amplitude >= amplitude; });
  require(at != rows.end(), "amplitude",
          format_number(amplitude) + " lies above the graph's largest amplitude " + format_number(rows.back().amplitude));
  return *at;
}

// The highest frequency the row shows to be region A.
double region_a_top(const BoundaryRow& r) {
  if (r.f_ab_hz) return *r.f_ab_hz;
  if (r.f_bc_hz) return *r.f_bc_hz;
  return r.f_d_hz.value_or(r.end_frequency_hz);
}

DesignedExcitation designed(const std::vector<BoundaryRow>& rows, signals::Excitation e) {
  DesignedExcitation d{std::move(e), {}};
  d.evaluation = evaluate_excitation(rows, d.excitation);
  return d;
}

}  // namespace

ExcitationDesign design_excitation(const std::vector<BoundaryRow>& rows, const ExcitationDesignOptions& o) {
  ExcitationDesign d;
  d.row = row_for(rows, o.amplitude);
  d.band_low_hz = o.f_min_hz;
  d.band_high_hz = region_a_top(d.row);
  require(std::isfinite(o.f_min_hz) && o.f_min_hz > 0 && o.f_min_hz < d.band_high_hz, "f_min",
          "must lie in (0, " + format_number(d.band_high_hz) + " Hz), the top of region A at this amplitude");
  signals::MultisineOptions m;
  m.amplitude = o.amplitude;
  m.f0_hz = o.f_min_hz;
  // The last line strictly below f_ab: lines sit on multiples of 1/duration.
  m.f1_hz = std::ceil(d.band_high_hz * o.duration_s - 1) / o.duration_s;
  m.timing = {o.duration_s, o.rate_hz};
  m.seed = o.seed;
  d.multisine = designed(rows, signals::multisine(m));
  signals::RectangularOptions r;
  r.amplitude = o.amplitude;
  r.frequency_hz = o.f_min_hz;
  r.timing = {o.duration_s, o.rate_hz};
  d.rectangular = designed(rows, signals::rectangular(r));
  return d;
}

}  // namespace ambstudio::fagraph
