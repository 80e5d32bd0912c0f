#pragma once
// The result file of a Monte Carlo study ("format": "ambstudio.montecarlo/1", engine/validate/README.md):
// what `ambstudio-cli montecarlo --out` writes, `montecarlo merge` combines and `figure montecarlo --from`
// reads, with every trial's seed, draw and outcome; and the CLI's summary.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "validate/monte_carlo.hpp"

namespace ambstudio::validate {

inline constexpr const char* kMonteCarloFormat = "ambstudio.montecarlo/1";

/// {format, study {form, trials, seed, parameters [{name, unit, nominal, low, high}], and the form's inputs},
/// shard {index, count, first_trial, end_trial} (shards only), trials [{index, seed, draw [..], outcome, and
/// spectral_abscissa (LTI) or delevitation_time, max_radial_m (nonlinear)}], summary (estimate_to_json)}.
/// Deterministic: no time or host in it, so that merged shards give the whole study's file byte for byte.
nlohmann::json result_to_json(const MonteCarloResult& result);

/// The file's text: result_to_json with one line per top-level field and one per trial (format, study, shard,
/// summary, trials), so that a file of many trials stays readable, greppable and diffable.
std::string result_text(const MonteCarloResult& result);

/// Reads a result file, checking the format, every field, that the trials are the shard's range in order, and
/// that each trial's seed and draw are the ones its index and the study's seed give (so that a merge cannot
/// combine edited or corrupted trials). The summary is recomputed from the trials. Throws InvalidInput naming
/// `where` and the field.
MonteCarloResult result_from_json(const nlohmann::json& j, const std::string& where);

/// {trials, unstable, p_unstable, ci95 [lower, upper], confidence (0.95), interval ("Clopper-Pearson")}.
nlohmann::json estimate_to_json(const ProbabilityEstimate& estimate);

/// The CLI's summary (DESIGN.md: p_unstable, ci95): estimate_to_json with form, study_trials, seed,
/// shard (null for the whole study), parameters [{name, unit, nominal, low, high}] and the count of each
/// outcome (`outcomes` {stable, unstable, ill_posed} or {levitated, delevitated}).
nlohmann::json summary_to_json(const MonteCarloResult& result);

/// The whole study from all its shards (any order): the same study in every file, each shard K of the same N
/// exactly once. Throws InvalidInput naming the file (`names`, one per shard) and what differs or is missing.
MonteCarloResult merge_shards(const std::vector<MonteCarloResult>& shards, const std::vector<std::string>& names);

}  // namespace ambstudio::validate
