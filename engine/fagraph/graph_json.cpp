#include "fagraph/graph_json.hpp"

#include "core/errors.hpp"

namespace ambstudio::fagraph {
namespace {

using nlohmann::json;

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

const char* axis_name(amb::InjectionAxis a) {
  return a == amb::InjectionAxis::X ? "x" : a == amb::InjectionAxis::Y ? "y" : "xy";
}

json row_to_json(const GraphRow& r) {
  const RegionOnsets& o = r.onsets;
  return {{"amplitude", r.amplitude},
          {"f_ab", optional_number(r.f_ab_hz)},
          {"f_bc", optional_number(r.f_bc_hz)},
          {"f_d", optional_number(r.f_d_hz)},
          {"sweep_f_max", r.sweep_f_max_hz},
          {"end_frequency", o.end_frequency_hz},
          {"t_ab", optional_number(o.t_ab_s)},
          {"t_bc", optional_number(o.t_bc_s)},
          {"t_d", optional_number(o.t_d_s)},
          {"median_y_m", o.median_y_m},
          {"periods", o.periods},
          {"largest_gradient_change_m", o.largest_gradient_change_m},
          {"largest_period_ratio", o.largest_period_ratio},
          {"max_radial_m", r.max_radial_m}};
}

json issue_to_json(const ConsistencyIssue& i) {
  return {{"kind", i.kind == ConsistencyIssue::Kind::Order ? "order" : "monotonic"},
          {"boundary", boundary_name(i.boundary)},
          {"other", boundary_name(i.other)},
          {"row", i.row},
          {"other_row", i.other_row},
          {"excess_hz", i.excess_hz},
          {"at_least", i.at_least},
          {"message", i.message}};
}

std::optional<double> optional_field(const json& row, const char* key, const std::string& at) {
  require(row.contains(key), at, std::string("missing '") + key + "'");
  const json& v = row.at(key);
  if (v.is_null()) return std::nullopt;
  require(v.is_number(), at + "." + key, "expected a number or null");
  return v.get<double>();
}

}  // namespace

json graph_to_json(const FrequencyAmplitudeGraph& g) {
  const GraphOptions& o = g.options;
  json rows = json::array();
  for (const GraphRow& r : g.rows) rows.push_back(row_to_json(r));
  json issues = json::array();
  for (const ConsistencyIssue& i : g.consistency.issues) issues.push_back(issue_to_json(i));
  return {{"format", kGraphFormat},
          {"system", g.system},
          {"point", static_cast<int>(o.point)},
          {"axis", axis_name(o.axis)},
          {"amplitude_unit", o.point == amb::InjectionPoint::Reference ? "m" : "A"},
          {"rows", rows},
          {"consistent", g.consistency.consistent},
          {"consistency", {{"tolerance_hz", g.consistency.tolerance_hz}, {"issues", issues}}},
          {"sweep",
           {{"f_min_hz", o.sweep.f_min_hz},
            {"f_max_hz", o.sweep.f_max_hz},
            {"step_hz", o.sweep.step_hz},
            {"relative_step", o.sweep.relative_step},
            {"settle_s", o.sweep.settle_s},
            {"lead_in_periods", o.sweep.lead_in_periods},
            {"sample_rate_hz", o.sweep.sample_rate_hz}}},
          {"detection",
           {{"zeta_m", o.detection.zeta_m},
            {"period_growth", o.detection.period_growth},
            {"clearance_m", o.detection.clearance_m},
            {"analysis_start_s", o.detection.analysis_start_s}}},
          {"wave_size", o.wave_size},
          {"record_rate_hz", o.record_rate_hz},
          {"seed", o.seed},
          {"wall_s", g.wall_s},
          {"simulated_s", g.simulated_s}};
}

GraphFileRows graph_rows_from_json(const json& j, const std::string& where) {
  require(j.is_object() && j.contains("format"), where, std::string("not a graph file (no \"format\"; expected ") +
                                                            kGraphFormat + ")");
  require(j.at("format") == kGraphFormat, where + ": field 'format'",
          "expected \"" + std::string(kGraphFormat) + "\", got " + j.at("format").dump());
  require(j.contains("rows") && j.at("rows").is_array() && !j.at("rows").empty(), where + ": field 'rows'",
          "expected a non-empty array");
  GraphFileRows out;
  if (j.contains("point")) {
    require(j.at("point") == 1 || j.at("point") == 2, where + ": field 'point'", "expected 1 or 2");
    out.point = j.at("point").get<int>();
  }
  for (std::size_t i = 0; i < j.at("rows").size(); ++i) {
    const json& r = j.at("rows").at(i);
    const std::string at = where + ": rows[" + std::to_string(i) + "]";
    require(r.is_object(), at, "expected an object");
    const auto amplitude = optional_field(r, "amplitude", at);
    require(amplitude && *amplitude > 0, at + ".amplitude", "expected a number > 0");
    BoundaryRow b{*amplitude, optional_field(r, "f_ab", at), optional_field(r, "f_bc", at), optional_field(r, "f_d", at), 0};
    if (r.contains("end_frequency")) b.end_frequency_hz = optional_field(r, "end_frequency", at).value_or(0);
    out.rows.push_back(b);
  }
  return out;
}

}  // namespace ambstudio::fagraph
