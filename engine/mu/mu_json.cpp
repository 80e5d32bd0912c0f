#include "mu/mu_json.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace ambstudio::mu {
namespace {

// JSON has no infinity: an unattained bound is null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::vector<double> numbers(const nlohmann::json& j, const std::string& key, const std::string& where) {
  require(j.contains(key) && j[key].is_array(), where, "expected an array '" + key + "'");
  std::vector<double> v;
  for (const auto& x : j[key]) {
    require(x.is_number() && std::isfinite(x.get<double>()), where + ": " + key, "expected finite numbers");
    v.push_back(x.get<double>());
  }
  return v;
}

}  // namespace

nlohmann::json complex_matrix_json(const Eigen::MatrixXcd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back({m(r, c).real(), m(r, c).imag()});
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json sweep_json(const MuSweep& s, const BlockStructure& blocks, const std::optional<ExactMargin>& exact) {
  nlohmann::json j;
  j["format"] = "ambstudio.mu/1";
  j["blocks"] = blocks.text();
  std::vector<double> f, up, lo;
  std::vector<bool> refined;
  for (const auto& p : s.points) f.push_back(p.frequency_hz), up.push_back(p.upper), lo.push_back(p.lower), refined.push_back(p.refined);
  j["frequency_hz"] = f;
  j["upper"] = up;
  j["lower"] = lo;
  j["refined"] = refined;
  j["mu_upper_peak"] = s.peak_upper;
  j["peak_frequency_hz"] = s.peak_upper_frequency_hz;
  j["mu_lower_peak"] = s.peak_lower;
  j["lower_peak_frequency_hz"] = s.peak_lower_frequency_hz;
  j["margin"] = finite_or_null(s.margin);
  j["destabilising_size"] = finite_or_null(s.destabilising_size);
  j["gap_at_peak"] = s.gap_at_peak;
  j["refined_points"] = s.refined_points;
  j["worst_perturbation"] = complex_matrix_json(s.worst_perturbation);
  j["verification"] = {{"frequency_hz", s.verification.frequency_hz},
                       {"nearest_pole", {s.verification.nearest_pole.real(), s.verification.nearest_pole.imag()}},
                       {"distance", finite_or_null(s.verification.distance)},
                       {"verified", s.verification.verified},
                       {"well_posed", s.verification.well_posed}};
  j["warnings"] = s.warnings;
  if (s.dither > 0) {  // section 5.2.1: bounds of the dithered μ, apart from the real μ's
    std::vector<double> dithered;
    for (const auto& p : s.points) dithered.push_back(p.dithered_lower);
    j["dither"] = s.dither;
    j["dithered_lower"] = dithered;
    j["mu_dithered_lower_peak"] = s.peak_dithered_lower;
    j["dithered_lower_peak_frequency_hz"] = s.peak_dithered_lower_frequency_hz;
  }
  if (exact && exact->found) {
    j["exact_margin"] = exact->value;
    j["exact_margin_delta"] = exact->delta;
    j["exact_crossing_frequency_hz"] = exact->crossing_frequency_hz;
  } else {
    j["exact_margin"] = nullptr;
  }
  return j;
}

nlohmann::json mu_study_json(const lti::StateSpace& M, const BlockStructure& blocks, const MuSweepOptions& options,
                             MuSweep* sweep) {
  MuSweep s = mu_sweep(M, blocks, options);
  std::optional<ExactMargin> exact;
  if (has_exact_margin(blocks)) exact = exact_real_margin(M, blocks);
  nlohmann::json j = sweep_json(s, blocks, exact);
  if (sweep) *sweep = std::move(s);
  return j;
}

MuCurves read_mu_curves(const nlohmann::json& j, const std::string& where) {
  require(j.is_object() && j.value("format", "") == "ambstudio.mu/1", where, "expected a μ result (format ambstudio.mu/1)");
  MuCurves c;
  c.frequency_hz = numbers(j, "frequency_hz", where);
  c.upper = numbers(j, "upper", where);
  c.lower = numbers(j, "lower", where);
  require(c.upper.size() == c.frequency_hz.size() && c.lower.size() == c.frequency_hz.size() && !c.upper.empty(), where,
          "expected 'frequency_hz', 'upper' and 'lower' of one nonzero length");
  if (j.contains("dithered_lower")) {
    c.dithered_lower = numbers(j, "dithered_lower", where);
    require(c.dithered_lower.size() == c.frequency_hz.size(), where, "expected 'dithered_lower' as long as 'frequency_hz'");
    c.dither = j.value("dither", 0.0);
  }
  c.peak_upper = j.value("mu_upper_peak", 0.0);
  c.peak_frequency_hz = j.value("peak_frequency_hz", 0.0);
  c.margin = j["margin"].is_number() ? j["margin"].get<double>() : 0.0;
  if (j.contains("exact_margin") && j["exact_margin"].is_number()) c.exact_margin = j["exact_margin"].get<double>();
  c.blocks = j.value("blocks", "");
  return c;
}

}  // namespace ambstudio::mu
