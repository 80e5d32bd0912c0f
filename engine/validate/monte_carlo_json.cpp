#include "validate/monte_carlo_json.hpp"

#include <map>

#include "core/errors.hpp"
#include "jobs/cancellation.hpp"

namespace ambstudio::validate {
namespace {

using nlohmann::json;

const char* form_name(StudyForm f) { return f == StudyForm::Lti ? "lti" : "nonlinear"; }

json study_to_json(const StudyDescription& d) {
  json parameters = json::array();
  for (const DrawnParameter& p : d.parameters)
    parameters.push_back({{"name", p.name}, {"unit", p.unit}, {"nominal", p.nominal}, {"low", p.low}, {"high", p.high}});
  json j = d.inputs;
  j["form"] = form_name(d.form);
  j["trials"] = d.trials;
  j["seed"] = d.seed;
  j["parameters"] = parameters;
  return j;
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json trial_to_json(const Trial& t, StudyForm form) {
  json j = {{"index", t.index}, {"seed", t.seed}, {"draw", t.draw}, {"outcome", outcome_name(t.outcome)}};
  if (form == StudyForm::Lti) {
    j["spectral_abscissa"] = optional_number(t.spectral_abscissa);
  } else {
    j["delevitation_time"] = optional_number(t.delevitation_time_s);
    j["max_radial_m"] = t.max_radial_m;
  }
  return j;
}

json shard_to_json(const Shard& s, std::uint64_t trials) {
  return {{"index", s.index}, {"count", s.count}, {"first_trial", s.first_trial(trials)}, {"end_trial", s.end_trial(trials)}};
}

// Field readers: each names where it is and what it expected.
const json& field(const json& j, const char* key, const std::string& at) {
  require(j.is_object(), at, "expected a JSON object");
  require(j.contains(key), at, std::string("missing '") + key + "'");
  return j.at(key);
}
std::uint64_t whole(const json& j, const char* key, const std::string& at) {
  const json& v = field(j, key, at);
  require(v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0), at + "." + key,
          "expected a whole number ≥ 0");
  return v.get<std::uint64_t>();
}
double number(const json& j, const char* key, const std::string& at) {
  const json& v = field(j, key, at);
  require(v.is_number(), at + "." + key, "expected a number");
  return v.get<double>();
}
std::optional<double> number_or_null(const json& j, const char* key, const std::string& at) {
  const json& v = field(j, key, at);
  if (v.is_null()) return std::nullopt;
  require(v.is_number(), at + "." + key, "expected a number or null");
  return v.get<double>();
}
std::string text(const json& j, const char* key, const std::string& at) {
  const json& v = field(j, key, at);
  require(v.is_string(), at + "." + key, "expected a string");
  return v.get<std::string>();
}

StudyDescription study_from_json(const json& j, const std::string& at) {
  StudyDescription d;
  const std::string form = text(j, "form", at);
  require(form == "lti" || form == "nonlinear", at + ".form", "expected \"lti\" or \"nonlinear\", got '" + form + "'");
  d.form = form == "lti" ? StudyForm::Lti : StudyForm::Nonlinear;
  d.trials = whole(j, "trials", at);
  require(d.trials >= 1 && d.trials <= kMaxTrials, at + ".trials", "expected 1 … " + std::to_string(kMaxTrials));
  d.seed = whole(j, "seed", at);
  const json& parameters = field(j, "parameters", at);
  require(parameters.is_array() && !parameters.empty(), at + ".parameters", "expected a non-empty array");
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const std::string p_at = at + ".parameters[" + std::to_string(k) + "]";
    const json& p = parameters[k];
    DrawnParameter q{text(p, "name", p_at), text(p, "unit", p_at), number(p, "nominal", p_at), number(p, "low", p_at),
                     number(p, "high", p_at)};
    require(q.low < q.high, p_at, "expected low < high");
    d.parameters.push_back(q);
  }
  d.inputs = j;
  for (const char* key : {"form", "trials", "seed", "parameters"}) d.inputs.erase(key);
  return d;
}

TrialOutcome outcome_from(const std::string& name, StudyForm form, const std::string& at) {
  if (form == StudyForm::Lti) {
    if (name == "stable") return TrialOutcome::Stable;
    if (name == "unstable") return TrialOutcome::Unstable;
    if (name == "ill_posed") return TrialOutcome::IllPosed;
    throw InvalidInput(at + ": expected \"stable\", \"unstable\" or \"ill_posed\", got '" + name + "'");
  }
  if (name == "levitated") return TrialOutcome::Levitated;
  if (name == "delevitated") return TrialOutcome::Delevitated;
  throw InvalidInput(at + ": expected \"levitated\" or \"delevitated\", got '" + name + "'");
}

Trial trial_from_json(const json& j, const StudyDescription& d, std::uint64_t index, const std::string& at) {
  Trial t;
  t.index = whole(j, "index", at);
  require(t.index == index, at + ".index", "expected " + std::to_string(index) + " (the trials in order, none missing)");
  t.seed = whole(j, "seed", at);
  require(t.seed == jobs::task_seed(d.seed, index), at + ".seed",
          "does not derive from the study's seed and the trial's index (expected " +
              std::to_string(jobs::task_seed(d.seed, index)) + ")");
  const json& draw = field(j, "draw", at);
  require(draw.is_array() && draw.size() == d.parameters.size(), at + ".draw",
          "expected " + std::to_string(d.parameters.size()) + " numbers, one per parameter");
  for (std::size_t k = 0; k < draw.size(); ++k) {
    require(draw[k].is_number(), at + ".draw[" + std::to_string(k) + "]", "expected a number");
    t.draw.push_back(draw[k].get<double>());
  }
  require(t.draw == draw_parameters(d.parameters, t.seed), at + ".draw",
          "is not the draw of the trial's seed within the study's parameter ranges");
  t.outcome = outcome_from(text(j, "outcome", at), d.form, at + ".outcome");
  if (d.form == StudyForm::Lti) {
    t.spectral_abscissa = number_or_null(j, "spectral_abscissa", at);
  } else {
    t.delevitation_time_s = number_or_null(j, "delevitation_time", at);
    t.max_radial_m = number(j, "max_radial_m", at);
  }
  return t;
}

// The first field in which two studies differ, as "'seed' is 2 here and 1 there".
std::string first_difference(const json& here, const json& there) {
  json keys = json::object();
  for (const auto& item : here.items()) keys[item.key()] = true;
  for (const auto& item : there.items()) keys[item.key()] = true;
  const auto shown = [](const json& j, const std::string& key) {
    if (!j.contains(key)) return std::string("absent");
    std::string s = j.at(key).dump();
    return s.size() > 80 ? s.substr(0, 77) + "..." : s;
  };
  for (const auto& item : keys.items()) {
    const std::string& key = item.key();
    if (here.contains(key) && there.contains(key) && here.at(key) == there.at(key)) continue;
    return "'" + key + "' is " + shown(here, key) + " here and " + shown(there, key) + " there";
  }
  return "";
}

}  // namespace

json estimate_to_json(const ProbabilityEstimate& e) {
  return {{"trials", e.trials},
          {"unstable", e.unstable},
          {"p_unstable", e.p},
          {"ci95", {e.ci95.lower, e.ci95.upper}},
          {"confidence", 0.95},
          {"interval", "Clopper-Pearson"}};
}

json result_to_json(const MonteCarloResult& r) {
  json trials = json::array();
  for (const Trial& t : r.trials) trials.push_back(trial_to_json(t, r.study.form));
  json j = {{"format", kMonteCarloFormat}, {"study", study_to_json(r.study)}, {"trials", trials},
            {"summary", estimate_to_json(r.estimate)}};
  if (!r.shard.whole()) j["shard"] = shard_to_json(r.shard, r.study.trials);
  return j;
}

std::string result_text(const MonteCarloResult& r) {
  const json j = result_to_json(r);
  std::string text = "{";
  for (const char* key : {"format", "study", "shard", "summary"}) {
    if (!j.contains(key)) continue;
    text += json(key).dump();
    text += ':';
    text += j.at(key).dump();
    text += ",\n";
  }
  text += "\"trials\":[";
  const json& trials = j.at("trials");
  for (std::size_t k = 0; k < trials.size(); ++k) {
    text += k ? ",\n" : "\n";
    text += trials[k].dump();
  }
  text += "\n]}\n";
  return text;
}

json summary_to_json(const MonteCarloResult& r) {
  json j = estimate_to_json(r.estimate);
  const json study = study_to_json(r.study);
  j["form"] = study["form"];
  j["study_trials"] = r.study.trials;
  j["seed"] = r.study.seed;
  j["parameters"] = study["parameters"];
  j["shard"] = r.shard.whole() ? json(nullptr) : shard_to_json(r.shard, r.study.trials);
  std::map<std::string, std::uint64_t> counts;
  for (const TrialOutcome o : r.study.form == StudyForm::Lti
                                  ? std::vector{TrialOutcome::Stable, TrialOutcome::Unstable, TrialOutcome::IllPosed}
                                  : std::vector{TrialOutcome::Levitated, TrialOutcome::Delevitated})
    counts[outcome_name(o)] = 0;
  for (const Trial& t : r.trials) ++counts[outcome_name(t.outcome)];
  j["outcomes"] = counts;
  return j;
}

MonteCarloResult result_from_json(const json& j, const std::string& where) {
  require(j.is_object(), where, "expected a JSON object (a Monte Carlo result)");
  require(j.contains("format") && j["format"] == kMonteCarloFormat, where + ": format",
          std::string("expected \"") + kMonteCarloFormat + "\" (a result of ambstudio-cli montecarlo --out)");
  MonteCarloResult r;
  r.study = study_from_json(field(j, "study", where), where + ": study");
  if (j.contains("shard")) {
    const std::string at = where + ": shard";
    const json& s = j["shard"];
    r.shard.index = whole(s, "index", at);
    r.shard.count = whole(s, "count", at);
    require(r.shard.count >= 2 && r.shard.count <= r.study.trials && r.shard.index >= 1 && r.shard.index <= r.shard.count,
            at, "expected 1 ≤ index ≤ count, 2 ≤ count ≤ the study's trials");
    require(whole(s, "first_trial", at) == r.shard.first_trial(r.study.trials) &&
                whole(s, "end_trial", at) == r.shard.end_trial(r.study.trials),
            at, "first_trial/end_trial are not the range of shard " + r.shard.text() + " of the study's trials");
  }
  const std::uint64_t first = r.shard.first_trial(r.study.trials), end = r.shard.end_trial(r.study.trials);
  const json& trials = field(j, "trials", where);
  require(trials.is_array() && trials.size() == end - first, where + ": trials",
          "expected an array of the " + std::to_string(end - first) + " trials " + std::to_string(first) + " … " +
              std::to_string(end - 1) + " (shard " + r.shard.text() + ")");
  for (std::uint64_t k = 0; k < end - first; ++k)
    r.trials.push_back(trial_from_json(trials[k], r.study, first + k, where + ": trials[" + std::to_string(k) + "]"));
  r.estimate = estimate(r.trials);
  return r;
}

MonteCarloResult merge_shards(const std::vector<MonteCarloResult>& shards, const std::vector<std::string>& names) {
  require(!shards.empty() && shards.size() == names.size(), "merge", "expected the shard files of one study");
  const json study = study_to_json(shards[0].study);
  const std::uint64_t count = shards[0].shard.count;
  std::vector<const MonteCarloResult*> by_index(count, nullptr);
  std::vector<std::string> name_of(count);
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const MonteCarloResult& s = shards[i];
    const json other = study_to_json(s.study);
    require(other == study, names[i],
            "not a shard of the study in " + names[0] + " (" + first_difference(other, study) + ")");
    require(s.shard.count == count, names[i],
            "is shard " + s.shard.text() + ", but " + names[0] + " is one of " + std::to_string(count));
    require(!by_index[s.shard.index - 1], names[i], "shard " + s.shard.text() + " again (also " + name_of[s.shard.index - 1] + ")");
    by_index[s.shard.index - 1] = &s;
    name_of[s.shard.index - 1] = names[i];
  }
  std::string missing;
  for (std::uint64_t k = 0; k < count; ++k)
    if (!by_index[k]) missing += (missing.empty() ? "" : ", ") + Shard{k + 1, count}.text();
  require(missing.empty(), "merge", "shards missing: " + missing);
  MonteCarloResult merged;
  merged.study = shards[0].study;
  for (const MonteCarloResult* s : by_index) {
    merged.trials.insert(merged.trials.end(), s->trials.begin(), s->trials.end());
  }
  merged.estimate = estimate(merged.trials);
  return merged;
}

}  // namespace ambstudio::validate
