#include "app/gui/analysis_tasks.hpp"

#include <algorithm>
#include <sstream>

#include "app/common/discrepancy_page.hpp"
#include "app/common/discrepancy_task.hpp"
#include "core/errors.hpp"
#include "discrepancy/discrepancy_analysis.hpp"
#include "core/message_text.hpp"
#include "lti/interconnect.hpp"
#include "mu/mu_json.hpp"
#include "mu/mu_sweep.hpp"
#include "stats/binomial_interval.hpp"
#include "validate/monte_carlo_json.hpp"

namespace ambstudio::gui {
namespace {

using nlohmann::json;

// "K may vary by ±100 % about 1.195 (0 < K < 2.39)" for each parameter of a study (as `mu --benchmark`).
const json& member(const json& j, const char* key, const std::string& where) {
  require(j.is_object() && j.contains(key), where, std::string("expected \"") + key + "\"");
  return j[key];
}

double number(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  require(v.is_number(), where + ": " + key, "expected a number");
  return v.get<double>();
}

Eigen::VectorXd number_vector(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  require(v.is_array(), where + ": " + key, "expected an array of numbers");
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) {
    require(v[k].is_number(), where + ": " + key, "item " + std::to_string(k + 1) + " is not a number");
    out(static_cast<Eigen::Index>(k)) = v[k].get<double>();
  }
  return out;
}

std::vector<std::complex<double>> roots(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  require(v.is_array(), where + ": " + key, "expected an array of [re, im] pairs");
  std::vector<std::complex<double>> out;
  for (const json& r : v) {
    require(r.is_array() && r.size() == 2 && r[0].is_number() && r[1].is_number(), where + ": " + key,
            "expected an array of [re, im] pairs");
    out.emplace_back(r[0].get<double>(), r[1].get<double>());
  }
  return out;
}

}  // namespace

MuProblem mu_problem(const MuTask& task) {
  MuProblem p;
  if (task.appendix_c) {
    p.study = mu::appendix_c_study();
    p.M = p.study->M;
    p.blocks = p.study->blocks;
    return p;
  }
  require(task.model != nullptr, "Model", "choose a model");
  p.blocks = mu::BlockStructure::parse(task.blocks);
  p.M = task.controller ? lti::lft_lower(*task.model, *task.controller) : *task.model;
  p.blocks.require_fits(p.M.num_outputs(), p.M.num_inputs(),
                        task.controller ? task.source + " closed with its controller" : task.source);
  return p;
}

json run_mu(const MuTask& task, const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel) {
  const MuProblem p = mu_problem(task);
  mu::MuSweepOptions o;
  o.points = task.grid;
  o.refine = task.refine;
  o.lower.dither = task.dither;
  if (p.study) o.fmin_hz = p.study->fmin_hz, o.fmax_hz = p.study->fmax_hz;
  if (task.fmin_hz > 0) o.fmin_hz = task.fmin_hz;
  if (task.fmax_hz > 0) o.fmax_hz = task.fmax_hz;
  o.progress = progress;
  o.cancel = cancel;
  mu::MuSweep s;
  json j = mu::mu_study_json(p.M, p.blocks, o, &s);
  j["source"] = p.study ? p.study->name : task.source;
  if (p.study) {
    j["benchmark"] = p.study->name;
    j["margin_text"] = mu::margin_in_units(*p.study, s.margin);
  }
  return j;
}

json run_weights(const WeightsTask& task, const jobs::CancellationToken& cancel) {
  require(task.data != nullptr, "ETFE", "choose an ETFE file");
  require(!task.methods.empty(), "Method", "choose a fitter");
  json fits = json::array();
  for (const uncertainty::WeightFitMethod method : task.methods) {
    cancel.throw_if_cancelled();
    uncertainty::WeightFitOptions o = task.options;
    o.method = method;
    fits.push_back(uncertainty::weight_fit_to_json(uncertainty::fit_weight(*task.data, o)));
  }
  const Eigen::VectorXd& f = task.data->frequency_hz;
  const Eigen::VectorXd& m = task.data->magnitude;
  return {{"format", kWeightStudyFormat},
          {"etfe", task.etfe},
          {"frequency_hz", std::vector<double>(f.data(), f.data() + f.size())},
          {"magnitude", std::vector<double>(m.data(), m.data() + m.size())},
          {"peaks", task.options.peaks},
          {"tol_db", task.options.tol_db},
          {"fits", fits}};
}

WeightStudy read_weight_study(const json& j, const std::string& where) {
  require(j.is_object() && j.value("format", "") == kWeightStudyFormat, where + ": format",
          std::string("expected \"") + kWeightStudyFormat + "\"");
  WeightStudy s;
  s.etfe = j.value("etfe", "");
  s.data.frequency_hz = number_vector(j, "frequency_hz", where);
  s.data.magnitude = number_vector(j, "magnitude", where);
  uncertainty::check_magnitude_data(s.data, where);
  s.peaks = static_cast<int>(number(j, "peaks", where));
  require(s.peaks >= 1, where + ": peaks", "expected at least 1");
  s.tol_db = number(j, "tol_db", where);
  const json& fits = member(j, "fits", where);
  require(fits.is_array() && !fits.empty(), where + ": fits", "expected an array of at least one fit");
  for (std::size_t k = 0; k < fits.size(); ++k) {
    const std::string at = where + ": fits[" + std::to_string(k) + "]";
    WeightStudy::Fit f;
    require(fits[k].is_object() && fits[k].value("method", json()).is_string(), at, "expected a text \"method\"");
    f.method = fits[k]["method"].get<std::string>();
    f.order_num = static_cast<int>(number(fits[k], "order_num", at));
    f.order_den = static_cast<int>(number(fits[k], "order_den", at));
    f.max_under_db = number(fits[k], "max_under_db", at);
    f.max_over_db = number(fits[k], "max_over_db", at);
    f.within_tolerance = fits[k].value("within_tolerance", false);
    f.weight.gain = number(fits[k], "gain", at);
    f.weight.zeros = roots(fits[k], "zeros", at);
    f.weight.poles = roots(fits[k], "poles", at);
    s.fits.push_back(std::move(f));
  }
  return s;
}

std::string estimate_text(const validate::ProbabilityEstimate& e) {
  std::string t = "p = " + format_number(e.p, 3);
  t += " (";
  t += std::to_string(e.unstable);
  t += " of ";
  t += std::to_string(e.trials);
  t += " trials), 95 % [";
  t += format_number(e.ci95.lower, 3);
  t += ", ";
  t += format_number(e.ci95.upper, 3);
  t += "]";
  return t;
}

json run_montecarlo(const MonteCarloTask& task, jobs::ThreadPool& pool, const jobs::ProgressCallback& progress,
                    const jobs::CancellationToken& cancel, const validate::EstimateCallback& running) {
  require(task.trials >= 1, "Trials", "expected at least 1");
  // Parts big enough to keep every worker busy, at most 50 of them (each nonlinear part prepares its system).
  const std::uint64_t n = std::uint64_t(task.trials);
  const std::uint64_t per_part = 2 * std::uint64_t(std::max(1, pool.threads()));
  const std::uint64_t parts = std::clamp<std::uint64_t>(n / per_part, 1, 50);
  std::vector<validate::MonteCarloResult> done;
  std::vector<std::string> names;
  std::vector<validate::Trial> so_far;
  validate::ProbabilityEstimate before;  // over the parts done, which precede the running part's trials
  std::string running_text = "Monte Carlo";
  for (std::uint64_t k = 1; k <= parts; ++k) {
    validate::MonteCarloOptions o;
    o.trials = task.trials;
    o.seed = task.seed;
    o.shard = {k, parts};
    o.cancel = cancel;
    const double first = double(o.shard.first_trial(n)), size = double(o.shard.end_trial(n)) - first;
    if (progress)
      o.progress = [&](double f, const std::string&) { progress((first + f * size) / double(n), running_text); };
    if (running)
      o.running = [&](const validate::ProbabilityEstimate& e) {
        running(validate::estimate_of_counts(before.trials + e.trials, before.unstable + e.unstable));
      };
    done.push_back(task.lti ? validate::run_lti_monte_carlo(task.lti_study, o, pool)
                            : validate::run_nonlinear_monte_carlo(task.nonlinear, o, pool));
    names.push_back("part " + o.shard.text());
    so_far.insert(so_far.end(), done.back().trials.begin(), done.back().trials.end());
    before = validate::estimate(so_far);
    running_text = estimate_text(before);
    if (progress) progress(double(so_far.size()) / double(n), running_text);
  }
  validate::MonteCarloResult whole = parts == 1 ? std::move(done.front()) : validate::merge_shards(done, names);
  return validate::result_to_json(whole);
}

json run_diagnosis(const DiagnosisTask& task, const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel) {
  require(task.record != nullptr, "Data", "choose a data set or a simulation with a record");
  const ident::IdentificationData data = ident::data_from_record(*task.record, task.inputs, task.outputs);
  ident::DiagnosisOptions o = task.options;
  o.progress = progress;
  o.cancel = cancel;
  const std::optional<lti::StateSpace> model = task.model ? std::optional<lti::StateSpace>(*task.model) : std::nullopt;
  json j = ident::diagnosis_to_json(ident::diagnose(data, model, o));
  j["data"] = task.data_name;
  j["model_file"] = task.model ? json(task.model_name) : json();
  return j;
}

void check_analysis_result(const json& result, const std::string& where) {
  const std::string format = result.is_object() ? result.value("format", "") : "";
  if (format == "ambstudio.mu/1") mu::read_mu_curves(result, where);
  else if (format == kWeightStudyFormat) read_weight_study(result, where);
  else if (format == validate::kMonteCarloFormat) validate::result_from_json(result, where);
  else if (format == ident::kDiagnosisFormat) ident::diagnosis_from_json(result, where);
  else if (format == discrepancy::kReportFormat) reports::read_discrepancy_report(result, where);
  else
    throw InvalidInput(where + ": format: expected \"ambstudio.mu/1\", \"" + kWeightStudyFormat + "\", \"" +
                       validate::kMonteCarloFormat + "\", \"" + ident::kDiagnosisFormat + "\" or \"" +
                       discrepancy::kReportFormat + "\", got \"" + format + "\"");
}

json analysis_properties(const json& result) {
  if (result.value("format", "") == validate::kMonteCarloFormat)
    return validate::summary_to_json(validate::result_from_json(result, "result"));
  if (result.value("format", "") == discrepancy::kReportFormat) return reports::discrepancy_summary(result);
  json j = result;
  for (const char* key : {"frequency_hz", "upper", "lower", "dithered_lower", "refined", "magnitude", "worst_perturbation"}) j.erase(key);
  return j;
}

}  // namespace ambstudio::gui
