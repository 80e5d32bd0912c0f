#include "app/common/lti_report.hpp"

#include <cmath>
#include <complex>
#include <sstream>
#include <vector>

#include "core/errors.hpp"
#include "lti/analysis.hpp"
#include "lti/margins.hpp"
#include "lti/norms.hpp"

namespace ambstudio::reports {
namespace {

using nlohmann::json;

// JSON has no inf or NaN (nlohmann would print null anyway): say so explicitly, so that no reader ever
// meets a NaN.
json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json complex_pairs(const std::vector<std::complex<double>>& values) {
  json out = json::array();
  for (const auto& z : values) out.push_back({z.real(), z.imag()});
  return out;
}

json names_of(const std::vector<lti::Signal>& signals) {
  json out = json::array();
  for (const auto& s : signals) out.push_back(s.name);
  return out;
}

// Orthonormal basis of the Krylov space span{v, M v, M² v, …} (Arnoldi, orthogonalized twice). It ends when
// the next direction is at rounding level of ‖M‖: that direction lies in the space already.
Eigen::MatrixXd krylov_basis(const Eigen::MatrixXd& M, const Eigen::VectorXd& v) {
  Eigen::MatrixXd V(M.rows(), 0);
  if (v.norm() == 0) return V;
  const double negligible = 1e-10 * M.norm();
  Eigen::VectorXd w = v.normalized();
  while (true) {
    V.conservativeResize(Eigen::NoChange, V.cols() + 1);
    V.col(V.cols() - 1) = w;
    if (V.cols() == M.rows()) return V;
    w = M * w;
    for (int pass = 0; pass < 2; ++pass) w -= V * (V.transpose() * w);
    if (w.norm() <= negligible) return V;
    w.normalize();
  }
}

// The channel output i ← input j without its uncontrollable and unobservable states (controllable part,
// then its observable part), so that a pole at s = 0 (z = 1) the channel does not see leaves its DC gain
// finite.
lti::StateSpace minimal_channel(const lti::StateSpace& sys, int i, int j) {
  const Eigen::MatrixXd V = krylov_basis(sys.A(), sys.B().col(j));
  const Eigen::MatrixXd A = V.transpose() * sys.A() * V, b = V.transpose() * sys.B().col(j), c = sys.C().row(i) * V;
  const Eigen::MatrixXd W = krylov_basis(A.transpose(), c.transpose());
  return {W.transpose() * A * W, W.transpose() * b, c * W, sys.D().block(i, j, 1, 1), sys.Ts()};
}

// lti::dc_gain, or, when it reports a pole at s = 0 (z = 1), the gain of every channel on its own: null
// where the channel sees that pole (its steady-state gain is infinite).
json dc_gain_json(const lti::StateSpace& sys) {
  json out = json::array();
  try {
    const Eigen::MatrixXd K = lti::dc_gain(sys);
    for (Eigen::Index i = 0; i < K.rows(); ++i) {
      out.push_back(json::array());
      for (Eigen::Index j = 0; j < K.cols(); ++j) out.back().push_back(number_or_null(K(i, j)));
    }
  } catch (const NumericalFailure&) {
    for (int i = 0; i < sys.num_outputs(); ++i) {
      out.push_back(json::array());
      for (int j = 0; j < sys.num_inputs(); ++j) {
        try {
          out.back().push_back(number_or_null(lti::dc_gain(minimal_channel(sys, i, j))(0, 0)));
        } catch (const NumericalFailure&) {
          out.back().push_back(nullptr);
        }
      }
    }
  }
  return out;
}

// {value, frequency_hz}; frequency_hz is null when the peak is approached only as f → ∞ (continuous
// systems whose peak is σ_max(D)).
json peak_json(const lti::PeakGain& p) {
  const bool finite = std::isfinite(p.value);
  return {{"value", number_or_null(p.value)}, {"frequency_hz", finite ? number_or_null(p.peak_frequency_hz) : json()}};
}

// hinf: the H∞ norm (for a stable system lti::hinf_norm is the peak gain), null with reason "unstable"
// otherwise. linf: the peak gain over frequency of any system, null with a pole on the stability boundary
// (reason as lti::peak_gain says, e.g. "pole on the imaginary axis").
void add_norms(const lti::StateSpace& sys, bool stable, json& report) {
  const lti::PeakGain linf = lti::peak_gain(sys);
  report["linf"] = peak_json(linf);
  if (!std::isfinite(linf.value)) report["linf"]["reason"] = linf.method;
  report["hinf"] =
      stable ? peak_json(linf) : json{{"value", nullptr}, {"frequency_hz", nullptr}, {"reason", "unstable"}};
  report["h2"] = number_or_null(lti::h2_norm(sys));
}

// MATLAB's margin and allmargin of the negative-feedback loop around L. +inf margins (no crossover of
// that kind) are null, as are the frequencies then (NaN in lti::StabilityMargins).
json margins_json(const lti::StateSpace& L) {
  const lti::AllMargins all = lti::all_margins(L);
  const lti::StabilityMargins m = lti::margins(L);
  json gms = json::array(), pms = json::array();
  for (const auto& g : all.gain_margins)
    gms.push_back({{"value", number_or_null(g.gain_margin)}, {"frequency_hz", number_or_null(g.frequency_hz)}});
  for (const auto& p : all.phase_margins)
    pms.push_back(
        {{"value_deg", number_or_null(p.phase_margin_deg)}, {"frequency_hz", number_or_null(p.frequency_hz)}});
  return {{"gain_margin", number_or_null(m.gain_margin)},
          {"phase_crossover_hz", number_or_null(m.phase_crossover_hz)},
          {"phase_margin_deg", number_or_null(m.phase_margin_deg)},
          {"gain_crossover_hz", number_or_null(m.gain_crossover_hz)},
          {"all_gain_margins", gms},
          {"all_phase_margins", pms},
          {"closed_loop_stable", m.closed_loop_stable}};
}

// Margins of SISO models only; a loop the margins cannot handle (e.g. |L(∞)| = 1) is reported, not fatal.
void add_margins(const lti::StateSpace& sys, json& report) {
  report["margins"] = nullptr;
  if (sys.num_inputs() != 1 || sys.num_outputs() != 1) return;
  try {
    report["margins"] = margins_json(sys);
  } catch (const NumericalFailure& e) {
    report["margins_error"] = e.what();
  }
}

std::string message_text(const json& v, const std::string& if_null) {
  if (v.is_null()) return if_null;
  std::ostringstream s;
  s.precision(6);
  s << v.get<double>();
  return s.str();
}

std::string complex_list_text(const json& pairs) {
  if (pairs.empty()) return "none";
  std::string out;
  for (const auto& z : pairs) {
    const double im = z[1].get<double>();
    out += (out.empty() ? "" : ", ") + message_text(z[0], "");
    if (im != 0) out += (im < 0 ? " - " : " + ") + message_text(std::abs(im), "") + "j";
  }
  return out;
}

std::string matrix_text(const json& rows) {
  std::string out = "[";
  for (const auto& row : rows) {
    out += out.size() > 1 ? "; " : "";
    for (std::size_t j = 0; j < row.size(); ++j) out += (j ? ", " : "") + message_text(row[j], "inf");
  }
  return out + "]";
}

std::string peak_text(const json& p) {
  if (p["value"].is_null()) return "infinite (" + p["reason"].get<std::string>() + ")";
  if (p["frequency_hz"].is_null()) return message_text(p["value"], "") + " as f -> inf";
  return message_text(p["value"], "") + " at " + message_text(p["frequency_hz"], "") + " Hz";
}

std::string margins_text(const json& r) {
  if (r.contains("margins_error")) return "margins: not computed (" + r["margins_error"].get<std::string>() + ")\n";
  const json& m = r["margins"];
  if (m.is_null()) return "margins: none (not a SISO model)\n";
  std::string out = "margins: gain margin " + message_text(m["gain_margin"], "inf") + " at " +
                    message_text(m["phase_crossover_hz"], "-") + " Hz (phase crossover), phase margin " +
                    message_text(m["phase_margin_deg"], "inf") + " deg at " + message_text(m["gain_crossover_hz"], "-") +
                    " Hz (gain crossover), closed loop " +
                    (m["closed_loop_stable"].get<bool>() ? "stable" : "unstable") + "\n";
  out += "  all gain margins:";
  for (const auto& g : m["all_gain_margins"])
    out += " " + message_text(g["value"], "inf") + " at " + message_text(g["frequency_hz"], "-") + " Hz;";
  out += "\n  all phase margins:";
  for (const auto& p : m["all_phase_margins"])
    out += " " + message_text(p["value_deg"], "inf") + " deg at " + message_text(p["frequency_hz"], "-") + " Hz;";
  return out + "\n";
}

}  // namespace

json lti_report(const lti::StateSpace& model) {
  json r;
  r["discrete"] = model.is_discrete();
  r["Ts"] = model.Ts();
  r["states"] = names_of(model.states());
  r["inputs"] = names_of(model.inputs());
  r["outputs"] = names_of(model.outputs());
  const bool stable = lti::is_stable(model);
  r["stable"] = stable;
  r["poles"] = complex_pairs(lti::poles(model));
  r["zeros"] = complex_pairs(lti::transmission_zeros(model));
  r["dc_gain"] = dc_gain_json(model);
  add_norms(model, stable, r);
  add_margins(model, r);
  return r;
}

std::string lti_report_text(const json& r) {
  std::ostringstream t;
  t << (r["discrete"].get<bool>() ? "discrete (Ts = " + message_text(r["Ts"], "") + " s)" : std::string("continuous"))
    << " model, " << r["states"].size() << " states, inputs " << r["inputs"].dump() << ", outputs "
    << r["outputs"].dump() << "\n"
    << "stable: " << (r["stable"].get<bool>() ? "yes" : "no") << "\n"
    << "poles" << (r["discrete"].get<bool>() ? " (z-plane)" : "") << ": " << complex_list_text(r["poles"]) << "\n"
    << "zeros: " << complex_list_text(r["zeros"]) << "\n"
    << "DC gain: " << matrix_text(r["dc_gain"]) << "\n"
    << "H-infinity norm: " << peak_text(r["hinf"]) << "\n"
    << "L-infinity norm: " << peak_text(r["linf"]) << "\n"
    << "H2 norm: " << message_text(r["h2"], "inf") << "\n"
    << margins_text(r);
  return t.str();
}

}  // namespace ambstudio::reports
