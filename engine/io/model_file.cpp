#include "io/model_file.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/json_text.hpp"

namespace ambstudio::io {
namespace {

using nlohmann::json;

// A matrix field: an array of equal-length rows of finite numbers. `rows`/`cols` < 0 = not yet known.
Eigen::MatrixXd parse_matrix(const json& j, const std::string& where, const std::string& field, Eigen::Index rows,
                             Eigen::Index cols) {
  const std::string at = where + ": field '" + field + "'";
  require(j.contains(field), at, "is missing");
  const json& m = j.at(field);
  require(m.is_array(), at, "expected an array of rows");
  const Eigen::Index r = static_cast<Eigen::Index>(m.size());
  Eigen::Index c = cols;
  if (r > 0) {
    require(m[0].is_array(), at, "row 1 is not an array");
    c = static_cast<Eigen::Index>(m[0].size());
  }
  if (r == 0 && c < 0) c = 0;
  if (rows >= 0) require(r == rows, at, std::to_string(r) + " rows, expected " + std::to_string(rows));
  if (cols >= 0 && r > 0) require(c == cols, at, std::to_string(c) + " columns, expected " + std::to_string(cols));
  Eigen::MatrixXd M(r, c);
  for (Eigen::Index i = 0; i < r; ++i) {
    const std::string row = at + " row " + std::to_string(i + 1);
    require(m[i].is_array() && Eigen::Index(m[i].size()) == c, row,
            "has " + std::to_string(m[i].is_array() ? m[i].size() : 0) + " entries, expected " + std::to_string(c));
    for (Eigen::Index k = 0; k < c; ++k) {
      require(m[i][k].is_number(), row, "entry " + std::to_string(k + 1) + " is not a number");
      M(i, k) = m[i][k].get<double>();
      require(std::isfinite(M(i, k)), row, "entry " + std::to_string(k + 1) + " is not finite");
    }
  }
  return M;
}

std::vector<lti::Signal> parse_signals(const json& j, const std::string& where, const std::string& names_field,
                                       const std::string& units_field, const std::string& default_prefix, int expected) {
  std::vector<lti::Signal> s;
  if (!j.contains(names_field)) return lti::numbered_signals(default_prefix, expected);
  const json& n = j.at(names_field);
  const std::string at = where + ": field '" + names_field + "'";
  require(n.is_array() && int(n.size()) == expected, at, "expected an array of " + std::to_string(expected) + " names");
  for (const auto& e : n) {
    require(e.is_string(), at, "names must be strings");
    s.push_back({e.get<std::string>(), ""});
  }
  if (j.contains(units_field)) {
    const json& u = j.at(units_field);
    const std::string uat = where + ": field '" + units_field + "'";
    require(u.is_array() && int(u.size()) == expected, uat, "expected an array of " + std::to_string(expected) + " units");
    for (int i = 0; i < expected; ++i) {
      require(u[i].is_string(), uat, "units must be strings");
      s[i].unit = u[i].get<std::string>();
    }
  }
  return s;
}

json matrix_json(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index k = 0; k < M.cols(); ++k) r.push_back(M(i, k));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

lti::StateSpace parse_model(const std::string& text, const std::string& where) {
  const json j = parse_json_text(text, where);
  require(j.is_object(), where, "expected a JSON object");
  // Compared as JSON: j.value("kind", "") would throw nlohmann's type_error for a kind that is no string.
  require(j.contains("kind") && j["kind"] == "state_space", where + ": field 'kind'", "expected \"state_space\"");
  double Ts = 0.0;
  if (j.contains("Ts")) {
    require(j["Ts"].is_number(), where + ": field 'Ts'", "expected a number (0 = continuous, else seconds)");
    Ts = j["Ts"].get<double>();
    require(std::isfinite(Ts) && Ts >= 0, where + ": field 'Ts'", "must be 0 or a positive number of seconds");
  }
  // D fixes the numbers of outputs and inputs even when there are no states.
  const Eigen::MatrixXd D0 = parse_matrix(j, where, "D", -1, -1);
  const Eigen::MatrixXd A = parse_matrix(j, where, "A", -1, -1);
  const Eigen::Index n = A.rows();
  require(A.cols() == n || n == 0, where + ": field 'A'", "must be square");
  Eigen::Index m = D0.cols(), p = D0.rows();
  if (j.contains("inputs") && j["inputs"].is_array()) m = j["inputs"].size();
  if (j.contains("outputs") && j["outputs"].is_array()) p = j["outputs"].size();
  // Without states B and C hold no numbers; accept [] as well as rows of empty arrays.
  const Eigen::MatrixXd B = n == 0 ? Eigen::MatrixXd(0, m) : parse_matrix(j, where, "B", n, m);
  const Eigen::MatrixXd C = n == 0 ? Eigen::MatrixXd(p, 0) : parse_matrix(j, where, "C", p, n);
  const Eigen::MatrixXd D = D0.rows() == 0 ? Eigen::MatrixXd(Eigen::MatrixXd::Zero(p, m)) : parse_matrix(j, where, "D", p, m);
  lti::StateSpace s(n == 0 ? Eigen::MatrixXd(0, 0) : A, B, C, D, Ts);
  s.set_inputs(parse_signals(j, where, "inputs", "input_units", "u", int(m)));
  s.set_outputs(parse_signals(j, where, "outputs", "output_units", "y", int(p)));
  s.set_states(parse_signals(j, where, "states", "state_units", "x", int(n)));
  if (j.contains("meta")) {
    require(j["meta"].is_object(), where + ": field 'meta'", "expected an object");
    for (const auto& [k, v] : j["meta"].items()) s.meta[k] = v.is_string() ? v.get<std::string>() : v.dump();
  }
  return s;
}

lti::StateSpace read_model(const std::string& path) { return parse_model(read_text_file(path), path); }

std::string model_to_json(const lti::StateSpace& s) {
  json j;
  j["kind"] = "state_space";
  j["format"] = 1;
  j["Ts"] = s.Ts();
  j["A"] = matrix_json(s.A());
  j["B"] = matrix_json(s.B());
  j["C"] = matrix_json(s.C());
  j["D"] = matrix_json(s.D());
  auto names = [](const std::vector<lti::Signal>& v, bool units) {
    json a = json::array();
    for (const auto& x : v) a.push_back(units ? x.unit : x.name);
    return a;
  };
  j["inputs"] = names(s.inputs(), false);
  j["outputs"] = names(s.outputs(), false);
  j["states"] = names(s.states(), false);
  j["input_units"] = names(s.inputs(), true);
  j["output_units"] = names(s.outputs(), true);
  j["state_units"] = names(s.states(), true);
  j["meta"] = json::object();
  for (const auto& [k, v] : s.meta) j["meta"][k] = v;
  return j.dump(2) + "\n";
}

void write_model(const std::string& path, const lti::StateSpace& sys) { write_text_atomically(path, model_to_json(sys)); }

}  // namespace ambstudio::io
