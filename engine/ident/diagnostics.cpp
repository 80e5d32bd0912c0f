#include "ident/diagnostics.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/json_text.hpp"

namespace ambstudio::ident {
namespace {

using nlohmann::json;

json vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

json columns_json(const Eigen::MatrixXd& m) {
  json j = json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c) j.push_back(vector_json(m.col(c)));
  return j;
}

// Readers: each names the field that is missing or malformed (where: "file.json: validation.fit_percent").
const json& field(const json& j, const char* key, const std::string& where) {
  require(j.is_object() && j.contains(key), where, std::string("missing field '") + key + "'");
  return j.at(key);
}

std::string path_of(const std::string& where, const char* key) { return where + ": " + key; }

double number_of(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  require(v.is_number() && std::isfinite(v.get<double>()), path_of(where, key), "expected a finite number");
  return v.get<double>();
}

int integer_of(const json& j, const char* key, const std::string& where, int lo) {
  const json& v = field(j, key, where);
  require(v.is_number_integer() && v.get<long long>() >= lo && v.get<long long>() <= 1000000, path_of(where, key),
          "expected a whole number ≥ " + std::to_string(lo));
  return v.get<int>();
}

bool bool_of(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  require(v.is_boolean(), path_of(where, key), "expected true or false");
  return v.get<bool>();
}

std::string string_of(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  require(v.is_string(), path_of(where, key), "expected a string");
  return v.get<std::string>();
}

// size < 0: any length.
Eigen::VectorXd vector_of(const json& v, const std::string& where, Eigen::Index size) {
  require(v.is_array() && (size < 0 || Eigen::Index(v.size()) == size), where,
          size < 0 ? std::string("expected an array of numbers")
                   : "expected an array of " + std::to_string(size) + " numbers");
  Eigen::VectorXd out(Eigen::Index(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) {
    require(v[k].is_number() && std::isfinite(v[k].get<double>()), where, "expected finite numbers");
    out(Eigen::Index(k)) = v[k].get<double>();
  }
  return out;
}

Eigen::VectorXd vector_of(const json& j, const char* key, const std::string& where, Eigen::Index size) {
  return vector_of(field(j, key, where), path_of(where, key), size);
}

std::vector<std::string> strings_of(const json& j, const char* key, const std::string& where, std::size_t size) {
  const json& v = field(j, key, where);
  require(v.is_array() && v.size() == size, path_of(where, key), "expected " + std::to_string(size) + " strings");
  std::vector<std::string> out;
  for (const json& s : v) {
    require(s.is_string(), path_of(where, key), "expected strings");
    out.push_back(s.get<std::string>());
  }
  return out;
}

// `count` columns of `rows` numbers each.
Eigen::MatrixXd columns_of(const json& j, const char* key, const std::string& where, Eigen::Index rows, Eigen::Index count) {
  const json& v = field(j, key, where);
  require(v.is_array() && Eigen::Index(v.size()) == count, path_of(where, key),
          "expected " + std::to_string(count) + " arrays, one per output");
  Eigen::MatrixXd m(rows, count);
  for (Eigen::Index c = 0; c < count; ++c) m.col(c) = vector_of(v[std::size_t(c)], path_of(where, key), rows);
  return m;
}

std::vector<bool> bools_of(const json& v, const std::string& where, std::size_t size) {
  require(v.is_array() && v.size() == size, where, "expected " + std::to_string(size) + " verdicts (true or false)");
  std::vector<bool> out;
  for (const json& b : v) {
    require(b.is_boolean(), where, "expected true or false");
    out.push_back(b.get<bool>());
  }
  return out;
}

}  // namespace

IdentificationDiagnostics identification_diagnostics(const IdentificationResult& r, const IdentificationData& v, double start_time) {
  IdentificationDiagnostics d;
  d.method = r.method, d.description = r.description, d.order = r.order, d.stable = r.stable;
  d.singular_values = r.singular_values;
  d.proposed_order = r.proposed_order, d.order_proposed = r.order_proposed;
  d.inputs = v.input_names, d.outputs = v.output_names;
  // Unnamed signals as MATLAB names them, u1 …, y1 … (appended piecewise: GCC 12's false -Wrestrict).
  const auto numbered = [](std::vector<std::string>& names, Eigen::Index count, char letter) {
    for (Eigen::Index k = Eigen::Index(names.size()); k < count; ++k) names.emplace_back(1, letter).append(std::to_string(k + 1));
  };
  numbered(d.inputs, v.u.cols(), 'u');
  numbered(d.outputs, v.y.cols(), 'y');
  d.output_units.assign(d.outputs.size(), "");
  const CompareResult& c = r.validation;
  d.horizon = c.horizon;
  d.time = Eigen::VectorXd::LinSpaced(v.y.rows(), 0.0, double(v.y.rows() - 1)) * v.Ts;
  d.time.array() += start_time;
  d.measured = v.y, d.model = c.y_model;
  d.fit_percent = c.fit_percent, d.fit_percent_zero_state = c.fit_percent_zero_state;
  d.r2 = c.r2, d.r2_zero_state = c.r2_zero_state, d.r2_all = c.r2_all;
  // resid's 25 lags, fewer where the record is short (analyse_residuals needs lags below half the samples).
  const int lags = std::min<int>(25, int(v.y.rows() / 2) - 1);
  require(lags >= 1, "identification diagnostics", "the validation data are too short for residual correlations");
  const ResidualAnalysis a = analyse_residuals(r.model, v.u, v.y, lags);
  d.max_lag = a.max_lag, d.band = a.band;
  d.autocorrelation = a.autocorrelation, d.cross_correlation = a.cross_correlation;
  d.white = a.white, d.independent = a.independent;
  return d;
}

json diagnostics_to_json(const IdentificationDiagnostics& d) {
  json cross = json::array(), independent = json::array();
  for (std::size_t i = 0; i < d.cross_correlation.size(); ++i) {
    json row = json::array();
    for (const auto& c : d.cross_correlation[i]) row.push_back(vector_json(c));
    cross.push_back(row);
    independent.push_back(d.independent[i]);
  }
  json autocorrelation = json::array();
  for (const auto& a : d.autocorrelation) autocorrelation.push_back(vector_json(a));
  return {{"format", kDiagnosticsFormat},
          {"method", d.method},
          {"order", d.order},
          {"stable", d.stable},
          {"description", d.description},
          {"inputs", d.inputs},
          {"outputs", d.outputs},
          {"output_units", d.output_units},
          {"order_selection",
           {{"singular_values", vector_json(d.singular_values)},
            {"proposed_order", d.proposed_order},
            {"order_proposed", d.order_proposed}}},
          {"validation",
           {{"horizon", d.horizon},
            {"samples", d.time.size()},
            {"fit_percent", vector_json(d.fit_percent)},
            {"fit_percent_zero_state", vector_json(d.fit_percent_zero_state)},
            {"r2", vector_json(d.r2)},
            {"r2_zero_state", vector_json(d.r2_zero_state)},
            {"r2_all", d.r2_all},
            {"time", vector_json(d.time)},
            {"measured", columns_json(d.measured)},
            {"model", columns_json(d.model)}}},
          {"residuals",
           {{"max_lag", d.max_lag},
            {"band", d.band},
            {"autocorrelation", autocorrelation},
            {"cross_correlation", cross},
            {"white", d.white},
            {"independent", independent}}}};
}

IdentificationDiagnostics diagnostics_from_json(const json& j, const std::string& where) {
  require(j.is_object() && j.contains("format"), where,
          std::string("not an identification diagnostics file (no \"format\"; expected \"") + kDiagnosticsFormat + "\")");
  require(j.at("format") == kDiagnosticsFormat, where + ": field 'format'",
          std::string("expected \"") + kDiagnosticsFormat + "\", got " + j.at("format").dump());
  IdentificationDiagnostics d;
  d.method = string_of(j, "method", where);
  d.description = string_of(j, "description", where);
  d.order = integer_of(j, "order", where, 0);
  d.stable = bool_of(j, "stable", where);
  const json& in = field(j, "inputs", where);
  const json& out = field(j, "outputs", where);
  require(in.is_array() && !in.empty() && out.is_array() && !out.empty(), where,
          "expected non-empty arrays 'inputs' and 'outputs' (signal names)");
  d.inputs = strings_of(j, "inputs", where, in.size());
  d.outputs = strings_of(j, "outputs", where, out.size());
  d.output_units = strings_of(j, "output_units", where, out.size());
  const auto m = Eigen::Index(in.size()), p = Eigen::Index(out.size());

  const std::string os = where + ": order_selection";
  const json& o = field(j, "order_selection", where);
  d.singular_values = vector_of(o, "singular_values", os, -1);
  d.proposed_order = integer_of(o, "proposed_order", os, 0);
  d.order_proposed = bool_of(o, "order_proposed", os);

  const std::string vs = where + ": validation";
  const json& v = field(j, "validation", where);
  d.horizon = integer_of(v, "horizon", vs, 0);
  const Eigen::Index n = integer_of(v, "samples", vs, 1);
  d.fit_percent = vector_of(v, "fit_percent", vs, p);
  d.fit_percent_zero_state = vector_of(v, "fit_percent_zero_state", vs, p);
  d.r2 = vector_of(v, "r2", vs, p);
  d.r2_zero_state = vector_of(v, "r2_zero_state", vs, p);
  d.r2_all = number_of(v, "r2_all", vs);
  d.time = vector_of(v, "time", vs, n);
  d.measured = columns_of(v, "measured", vs, n, p);
  d.model = columns_of(v, "model", vs, n, p);

  const std::string rs = where + ": residuals";
  const json& r = field(j, "residuals", where);
  d.max_lag = integer_of(r, "max_lag", rs, 1);
  d.band = number_of(r, "band", rs);
  const json& ac = field(r, "autocorrelation", rs);
  const json& cc = field(r, "cross_correlation", rs);
  const json& ind = field(r, "independent", rs);
  require(ac.is_array() && Eigen::Index(ac.size()) == p && cc.is_array() && Eigen::Index(cc.size()) == p &&
              ind.is_array() && Eigen::Index(ind.size()) == p,
          rs, "expected 'autocorrelation', 'cross_correlation' and 'independent' with one entry per output");
  for (Eigen::Index i = 0; i < p; ++i) {
    const auto k = std::size_t(i);
    d.autocorrelation.push_back(vector_of(ac[k], rs + ": autocorrelation", d.max_lag + 1));
    require(cc[k].is_array() && Eigen::Index(cc[k].size()) == m, rs + ": cross_correlation",
            "expected one array per input for each output");
    d.cross_correlation.emplace_back();
    for (std::size_t jn = 0; jn < cc[k].size(); ++jn)
      d.cross_correlation.back().push_back(vector_of(cc[k][jn], rs + ": cross_correlation", 2 * d.max_lag + 1));
    d.independent.push_back(bools_of(ind[k], rs + ": independent", std::size_t(m)));
  }
  d.white = bools_of(field(r, "white", rs), rs + ": white", std::size_t(p));
  return d;
}

void write_diagnostics(const std::string& path, const IdentificationDiagnostics& d) {
  io::write_text_atomically(path, diagnostics_to_json(d).dump(1, ' ', false, json::error_handler_t::replace) + "\n");
}

IdentificationDiagnostics read_diagnostics(const std::string& path) {
  return diagnostics_from_json(io::parse_json_text(io::read_text_file(path), path), path);
}

}  // namespace ambstudio::ident
