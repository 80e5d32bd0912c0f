#include "app/common/discrepancy_page.hpp"

#include <QByteArray>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "discrepancy/discrepancy_analysis.hpp"

namespace ambstudio::reports {
namespace {

using nlohmann::json;

// ---- reading, every field checked (a report is a file a user may have edited) ----

const json& member(const json& j, const char* key, const std::string& where) {
  require(j.is_object() && j.contains(key), where, std::string("expected \"") + key + "\"");
  return j[key];
}

std::string text(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  require(v.is_string(), where + ": " + key, "expected a text");
  return v.get<std::string>();
}

double number(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  require(v.is_number(), where + ": " + key, "expected a number");
  return v.get<double>();
}

// A number that JSON writes as null when it was not finite (a criterion change of −∞): NaN then.
double number_or_nan(const json& j, const char* key, const std::string& where) {
  if (j.is_object() && j.contains(key) && j[key].is_null()) return std::nan("");
  return number(j, key, where);
}

bool flag(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  require(v.is_boolean(), where + ": " + key, "expected true or false");
  return v.get<bool>();
}

long count(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  require(v.is_number_integer() && v.get<long long>() >= 0, where + ": " + key, "expected a count (an integer ≥ 0)");
  return long(v.get<long long>());
}

std::vector<double> numbers(const json& v, const std::string& where) {
  require(v.is_array(), where, "expected an array of numbers");
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    require(v[k].is_number(), where, std::string("item ") + std::to_string(k + 1) + " is not a number");
    out.push_back(v[k].get<double>());
  }
  return out;
}

std::vector<std::string> texts(const json& v, const std::string& where) {
  require(v.is_array(), where, "expected an array of texts");
  std::vector<std::string> out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    require(v[k].is_string(), where, std::string("item ") + std::to_string(k + 1) + " is not a text");
    out.push_back(v[k].get<std::string>());
  }
  return out;
}

const json& array_member(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  require(v.is_array(), where + ": " + key, "expected an array");
  return v;
}

// {nrmse: {output: x}, r2: {…}, rms: {…}, combined_nrmse}
DiscrepancyErrors errors(const json& j, const std::vector<std::string>& outputs, const std::string& where) {
  DiscrepancyErrors e;
  e.combined = number(j, "combined_nrmse", where);
  for (const char* key : {"nrmse", "r2", "rms"}) {
    const json& per = member(j, key, where);
    std::vector<double>& target = key[0] == 'n' ? e.nrmse : key[1] == '2' ? e.r2 : e.rms;
    for (const std::string& o : outputs) {
      require(per.is_object() && per.contains(o), where + ": " + key, "has no value for output '" + o + "'");
      target.push_back(number(per, o.c_str(), where + ": " + key));
    }
  }
  return e;
}

widgets::ResidualSideData side(const json& s, const std::vector<std::string>& inputs, const std::string& where) {
  widgets::ResidualSideData d;
  d.samples = count(s, "samples", where);
  const json& w = member(s, "whiteness", where);
  d.white = flag(w, "white", where + ": whiteness");
  d.portmanteau = number(w, "portmanteau", where + ": whiteness");
  d.portmanteau_threshold = number(w, "threshold", where + ": whiteness");
  const json& ic = array_member(s, "input_correlation", where);
  require(ic.size() == inputs.size(), where + ": input_correlation", "expected one entry per input");
  for (std::size_t j = 0; j < ic.size(); ++j) {
    const std::string at = where + ": input_correlation[" + std::to_string(j) + "]";
    d.inputs.push_back({number(ic[j], "peak", at), int(number(ic[j], "lag", at)), flag(ic[j], "significant", at)});
  }
  for (const json& p : array_member(s, "spectral_peaks", where))
    d.peaks.push_back({number(p, "frequency_hz", where + ": spectral_peaks"), number(p, "ratio", where + ": spectral_peaks"),
                       flag(p, "input_coherent", where + ": spectral_peaks")});
  d.autocorrelation = numbers(member(s, "autocorrelation", where), where + ": autocorrelation");
  for (const json& c : array_member(s, "cross_correlation", where))
    d.cross_correlation.push_back(numbers(c, where + ": cross_correlation"));
  const json& psd = member(s, "psd", where);
  d.psd_frequency_hz = numbers(member(psd, "frequency_hz", where + ": psd"), where + ": psd: frequency_hz");
  d.psd = numbers(member(psd, "value", where + ": psd"), where + ": psd: value");
  require(d.psd.size() == d.psd_frequency_hz.size(), where + ": psd", "frequency_hz and value differ in length");
  return d;
}

// The signature's entry of output `name` (they are listed in the outputs' order, but say whose they are).
const json& signature_of(const json& signature, const std::string& name, std::size_t i, const std::string& where) {
  const json& outs = array_member(signature, "outputs", where);
  require(i < outs.size() && text(outs[i], "output", where + ": outputs") == name, where + ": outputs",
          std::string("expected the signature of output '") + name + "' at position " + std::to_string(i + 1));
  return outs[i];
}

std::vector<double> trace(const json& traces, const char* key, const std::string& output, const std::string& where) {
  const json& t = member(traces, key, where);
  require(t.is_object() && t.contains(output), where + ": " + key, "has no trace of output '" + output + "'");
  return numbers(t[output], where + ": " + key + ": " + output);
}

// ---- the page ----

std::string fmt(double v, const char* spec = "%.4g") {
  if (!std::isfinite(v)) return "—";
  char buf[48];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

std::string pct(double fraction) { return fmt(100 * fraction, "%.2f") + " %"; }

std::string cell(const std::string& escaped, const char* tag = "td") {
  return std::string("<") + tag + ">" + escaped + "</" + tag + ">";
}

std::string list(const std::vector<std::string>& items) {
  if (items.empty()) return "—";
  std::string s = "<ul>";
  for (const std::string& i : items) s += std::string("<li>") + html_escape(i) + "</li>";
  return s + "</ul>";
}

std::string unit_suffix(const std::string& unit) { return unit.empty() ? std::string() : " " + unit; }

std::string figure_block(const DiscrepancyReport& r, DiscrepancyFigure kind, const char* caption) {
  const std::unique_ptr<widgets::PlotView> view = discrepancy_figure(kind, r.figures);
  const widgets::FigureSize size = page_figure_size(kind, r.outputs.size());
  view->resize(size.width, size.height);
  const std::string png = view->render_image("png", size);
  const QByteArray b64 = QByteArray(png.data(), int(png.size())).toBase64();
  return std::string("<figure><img alt=\"") + html_escape(caption) + "\" width=\"" + std::to_string(size.width) + "\" src=\"data:image/png;base64," +
         std::string(b64.constData(), std::size_t(b64.size())) + "\"><figcaption>" + html_escape(caption) +
         "</figcaption></figure>\n";
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222;line-height:1.4}"
    "table{border-collapse:collapse;margin:0.5em 0 1.5em}th,td{border:1px solid #ccc;padding:4px 8px;text-align:left;"
    "vertical-align:top}th{background:#f2f2f2}td.n{text-align:right;font-variant-numeric:tabular-nums}"
    "tr.accepted td{background:#eaf6ea}ul{margin:0;padding-left:1.2em}figure{margin:1em 0}img{max-width:100%}"
    "figcaption{color:#555;font-size:90%}pre{background:#f7f7f7;padding:8px;overflow:auto;font-size:85%}";

}  // namespace

std::string html_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  return out;
}

std::string params_text(const json& params) {
  if (!params.is_object()) return params.is_null() ? std::string() : params.dump();
  std::string s;
  for (auto it = params.begin(); it != params.end(); ++it) {
    const json& v = it.value();
    const std::string value = v.is_number() ? fmt(v.get<double>()) : v.is_string() ? v.get<std::string>() : v.dump();
    s += (s.empty() ? "" : ", ") + it.key() + " = " + value;
  }
  return s;
}

DiscrepancyReport read_discrepancy_report(const json& j, const std::string& where) {
  const std::string format = j.is_object() && j.contains("format") && j["format"].is_string() ? j["format"].get<std::string>() : "";
  require(format == discrepancy::kReportFormat, where + ": format",
          std::string("expected \"") + discrepancy::kReportFormat + "\" (a report of ambstudio-cli discrepancy --out)" +
              (format.empty() ? std::string() : ", got \"" + format + "\""));
  DiscrepancyReport r;
  r.inputs = texts(member(j, "inputs", where), where + ": inputs");
  r.outputs = texts(member(j, "outputs", where), where + ": outputs");
  require(!r.inputs.empty() && !r.outputs.empty(), where, "expected at least one input and one output");
  r.Ts = number(j, "Ts", where);
  require(r.Ts > 0, where + ": Ts", "expected a positive sampling time");
  r.estimate = text(j, "estimate", where);
  r.validate = text(j, "validate", where);
  r.model = text(j, "model", where);
  r.stop_reason = text(j, "stop_reason", where);
  r.data = j.contains("data") && j["data"].is_string() ? j["data"].get<std::string>() : "";
  r.model_file = j.contains("model_file") && j["model_file"].is_string() ? j["model_file"].get<std::string>() : "";
  r.initial_state = j.contains("initial_state") && j["initial_state"].is_string() ? j["initial_state"].get<std::string>() : "";
  r.residual = j.contains("residual") && j["residual"].is_string() ? j["residual"].get<std::string>() : "";
  const json& skipped = member(j, "skipped_start_up", where);
  r.skipped_estimation = count(skipped, "estimation", where + ": skipped_start_up");
  r.skipped_validation = count(skipped, "validation", where + ": skipped_start_up");
  const json units = j.contains("units") && j["units"].is_object() ? j["units"] : json::object();
  for (const std::string& o : r.outputs)
    r.output_units.push_back(units.contains(o) && units[o].is_string() ? units[o].get<std::string>() : "");
  r.baseline = errors(member(j, "baseline", where), r.outputs, where + ": baseline");
  r.final = errors(member(j, "final", where), r.outputs, where + ": final");

  const json& effects = array_member(j, "effects", where);
  for (std::size_t k = 0; k < effects.size(); ++k) {
    const std::string at = where + ": effects[" + std::to_string(k) + "]";
    DiscrepancyEffect e;
    e.name = text(effects[k], "name", at);
    e.where = text(effects[k], "where", at);
    e.evidence = texts(member(effects[k], "evidence", at), at + ": evidence");
    e.params = member(effects[k], "params", at);
    e.parameters = int(count(effects[k], "parameters", at));
    e.gain = number(effects[k], "gain", at);
    e.after = errors(member(effects[k], "after", at), r.outputs, at + ": after");
    r.effects.push_back(std::move(e));
  }
  const json& rounds = array_member(j, "rounds", where);
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    const std::string at = where + ": rounds[" + std::to_string(k) + "]";
    std::vector<DiscrepancyHypothesis> round;
    for (const json& h : array_member(rounds[k], "hypotheses", at)) {
      DiscrepancyHypothesis d;
      d.name = text(h, "name", at);
      d.plausible = flag(h, "plausible", at + ": " + d.name);
      d.fitted = flag(h, "fitted", at + ": " + d.name);
      d.accepted = flag(h, "accepted", at + ": " + d.name);
      d.verdict = text(h, "verdict", at + ": " + d.name);
      d.evidence = texts(member(h, "evidence", at + ": " + d.name), at + ": " + d.name + ": evidence");
      if (d.fitted) {
        d.where = text(h, "where", at + ": " + d.name);
        d.params = member(h, "params", at + ": " + d.name);
        d.parameters = int(count(h, "parameters", at + ": " + d.name));
        d.gain = number(h, "gain", at + ": " + d.name);
        d.criterion_change = number_or_nan(h, "criterion_change", at + ": " + d.name);
      }
      round.push_back(std::move(d));
    }
    r.rounds.push_back(std::move(round));
  }

  widgets::DiscrepancyFigureData& f = r.figures;
  f.inputs = r.inputs;
  f.Ts = r.Ts;
  f.skipped_start_up = r.skipped_validation;
  for (const DiscrepancyEffect& e : r.effects) f.effects.push_back(e.name);
  const json& before = member(j, "signature_before", where), &after = member(j, "signature_after", where);
  const json& traces = member(j, "validation_traces", where);
  for (std::size_t i = 0; i < r.outputs.size(); ++i) {
    const std::string& name = r.outputs[i];
    widgets::DiscrepancyOutputData o;
    o.name = name;
    o.unit = r.output_units[i];
    o.before = side(signature_of(before, name, i, where + ": signature_before"), r.inputs, where + ": signature_before: " + name);
    o.after = side(signature_of(after, name, i, where + ": signature_after"), r.inputs, where + ": signature_after: " + name);
    o.measured = trace(traces, "measured", name, where + ": validation_traces");
    o.baseline = trace(traces, "baseline", name, where + ": validation_traces");
    o.final = trace(traces, "final", name, where + ": validation_traces");
    require(o.baseline.size() == o.measured.size() && o.final.size() == o.measured.size(), where + ": validation_traces",
            "the measured, baseline and final traces of '" + name + "' differ in length");
    o.baseline_nrmse = r.baseline.nrmse[i];
    o.final_nrmse = r.final.nrmse[i];
    f.outputs.push_back(std::move(o));
  }
  r.augmented_model = member(j, "augmented_model", where);
  return r;
}

DiscrepancyFigure discrepancy_figure_kind(const std::string& name) {
  for (int k = 0; k < 3; ++k)
    if (name == kDiscrepancyFigureKinds[k]) return DiscrepancyFigure(k);
  throw InvalidInput("figure kind '" + name + "': expected discrepancy-spectrum, discrepancy-correlations or discrepancy-traces");
}

std::unique_ptr<widgets::PlotView> discrepancy_figure(DiscrepancyFigure kind, const widgets::DiscrepancyFigureData& d) {
  if (kind == DiscrepancyFigure::Spectrum) return std::make_unique<widgets::ResidualSpectrumPlot>(d);
  if (kind == DiscrepancyFigure::Correlations) return std::make_unique<widgets::ResidualCorrelationPlot>(d);
  return std::make_unique<widgets::DiscrepancyTracePlot>(d);
}

widgets::FigureSize page_figure_size(DiscrepancyFigure kind, std::size_t outputs) {
  const int per_output = kind == DiscrepancyFigure::Spectrum ? 420 : 640;
  return {1000, int(std::min<std::size_t>(20000, std::max<std::size_t>(1, outputs) * std::size_t(per_output) + 40)), 100};
}

std::string discrepancy_html(const json& report, const std::string& where) {
  const DiscrepancyReport r = read_discrepancy_report(report, where);
  std::string h = std::string("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Residual \u2192 effect: ") +
                  html_escape(r.data.empty() ? std::string("discrepancy report") : r.data) + "</title><style>" + kStyle +
                  "</style></head><body>\n";
  h += "<h1>Residual \u2192 effect the model lacks</h1>\n";
  std::vector<std::string> found;
  for (const DiscrepancyEffect& e : r.effects) found.push_back(e.name + " (" + e.where + ")");
  h += "<table>\n";
  const std::pair<const char*, std::string> facts[] = {
      {"Data", r.data.empty() ? std::string("—") : r.data},
      {"Inputs", joined(r.inputs)},
      {"Outputs", joined(r.outputs)},
      {"Sampling", fmt(r.Ts, "%.6g") + " s (" + fmt(1 / r.Ts, "%.6g") + " Hz)"},
      {"Model", r.model + (r.model_file.empty() ? std::string() : " — " + r.model_file)},
      {"Estimation part (effects fitted)", "samples " + r.estimate + ", start-up of " + std::to_string(r.skipped_estimation) +
                                               " samples not scored"},
      {"Validation part (effects scored)",
       "samples " + r.validate +
           (r.initial_state.rfind("estimated", 0) == 0
                ? ", all scored, the initial state " + r.initial_state
                : ", start-up of " + std::to_string(r.skipped_validation) + " samples not scored") +
           (r.residual.empty() ? std::string() : "; residual: " + r.residual)},
      {"Effects found", found.empty() ? std::string("none") : joined(found)},
      {"Stopped because", r.stop_reason}};
  for (const auto& [label, value] : facts) h += std::string("<tr>") + cell(html_escape(label), "th") + cell(html_escape(value)) + "</tr>\n";
  h += "</table>\n";

  h += "<h2>Error on the validation part, before and after</h2>\n<table><tr><th>output</th><th>baseline NRMSE</th>"
       "<th>baseline R\u00b2</th><th>baseline RMS</th><th>final NRMSE</th><th>final R\u00b2</th><th>final RMS</th>"
       "<th>NRMSE after / before</th></tr>\n";
  for (std::size_t i = 0; i < r.outputs.size(); ++i) {
    const std::string u = unit_suffix(r.output_units[i]);
    h += std::string("<tr>") + cell(html_escape(r.outputs[i])) + "<td class=\"n\">" + pct(r.baseline.nrmse[i]) + "</td><td class=\"n\">" +
         fmt(r.baseline.r2[i]) + "</td><td class=\"n\">" + html_escape(fmt(r.baseline.rms[i]) + u) + "</td><td class=\"n\">" +
         pct(r.final.nrmse[i]) + "</td><td class=\"n\">" + fmt(r.final.r2[i]) + "</td><td class=\"n\">" +
         html_escape(fmt(r.final.rms[i]) + u) + "</td><td class=\"n\">" +
         fmt(r.baseline.nrmse[i] > 0 ? r.final.nrmse[i] / r.baseline.nrmse[i] : std::nan(""), "%.3g") + "</td></tr>\n";
  }
  h += "</table>\n<p>NRMSE = \u2016y \u2212 \u0177\u2016 / \u2016y \u2212 \u0233\u2016 on the scored validation samples "
       "(combined over outputs: " + pct(r.baseline.combined) + " \u2192 " + pct(r.final.combined) + ").</p>\n";

  h += "<h2>Effects found</h2>\n";
  if (r.effects.empty()) {
    h += "<p>None: no hypothesis improved the validation error enough (" + html_escape(r.stop_reason) + ").</p>\n";
  } else {
    h += "<table><tr><th>#</th><th>effect</th><th>where</th><th>fitted parameters</th><th>NRMSE after / before</th>"
         "<th>combined NRMSE after</th><th>evidence</th></tr>\n";
    for (std::size_t k = 0; k < r.effects.size(); ++k) {
      const DiscrepancyEffect& e = r.effects[k];
      h += std::string("<tr><td class=\"n\">") + std::to_string(k + 1) + "</td>" + cell(html_escape(e.name)) + cell(html_escape(e.where)) +
           cell(html_escape(params_text(e.params))) + "<td class=\"n\">" + fmt(e.gain, "%.3g") + "</td><td class=\"n\">" +
           pct(e.after.combined) + "</td>" + cell(list(e.evidence)) + "</tr>\n";
    }
    h += "</table>\n";
  }

  h += "<h2>Figures</h2>\n";
  h += figure_block(r, DiscrepancyFigure::Spectrum,
                    "Residual spectrum (Welch PSD) before and after, the spectral peaks of the signature marked");
  h += figure_block(r, DiscrepancyFigure::Correlations,
                    "Residual autocorrelation and residual\u2013input cross-correlations before (dashed) and after "
                    "(solid), with the 99 % band of a white residual");
  h += figure_block(r, DiscrepancyFigure::Traces,
                    "Validation part: measured output, the baseline model's and the final model's simulated outputs");

  h += "<h2>Hypotheses, round by round</h2>\n<p>Each round fits every plausible effect on the estimation part and "
       "scores it on the validation part; the best is accepted when it lowers Akaike's criterion and cuts the "
       "validation NRMSE enough.</p>\n";
  for (std::size_t k = 0; k < r.rounds.size(); ++k) {
    h += std::string("<h3>Round ") + std::to_string(k + 1) + "</h3>\n<table><tr><th>effect</th><th>plausible</th><th>where</th>"
         "<th>fitted parameters</th><th>NRMSE after / before</th><th>\u0394AIC</th><th>verdict</th><th>evidence</th></tr>\n";
    for (const DiscrepancyHypothesis& d : r.rounds[k]) {
      h += std::string(d.accepted ? "<tr class=\"accepted\">" : "<tr>") + cell(html_escape(d.name)) +
           cell(d.plausible ? "yes" : "no") + cell(d.fitted ? html_escape(d.where) : "—") +
           cell(d.fitted ? html_escape(params_text(d.params)) : "—") + "<td class=\"n\">" +
           (d.fitted ? fmt(d.gain, "%.3g") : "—") + "</td><td class=\"n\">" + (d.fitted ? fmt(d.criterion_change, "%.4g") : "—") +
           "</td>" + cell(html_escape(d.verdict)) + cell(list(d.evidence)) + "</tr>\n";
    }
    h += "</table>\n";
  }
  if (r.rounds.empty()) h += "<p>No round was run.</p>\n";

  h += "<h2>Augmented model</h2>\n<details><summary>format ambstudio.augmented_model/1 (its LTI core and stages)"
       "</summary><pre>" + html_escape(r.augmented_model.dump(2)) + "</pre></details>\n";
  h += "<p style=\"color:#777;font-size:85%\">AMB Studio, report format " + html_escape(discrepancy::kReportFormat) +
       ".</p>\n</body></html>\n";
  return h;
}

}  // namespace ambstudio::reports
