// `ambstudio-cli montecarlo`: the probability of instability (LTI form) or delevitation (nonlinear form) under
// uniformly drawn perturbations, with its Clopper–Pearson 95 % interval (engine/validate, reference
// section 4.5 and table 5.1); `--shard K/N` runs a part of a study, `montecarlo merge FILES…` combines the
// parts into the whole study's result.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "amb/simulation_request.hpp"
#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "core/message_text.hpp"
#include "io/atomic_file.hpp"
#include "io/json_text.hpp"
#include "io/model_file.hpp"
#include "jobs/thread_pool.hpp"
#include "validate/monte_carlo_json.hpp"

namespace ambstudio::cli {
namespace {

struct MonteCarloArgs {
  // LTI form
  std::string model, blocks;
  double scale = 1;
  // nonlinear form
  amb::SimulationRequest trial;
  std::vector<std::string> sets;
  std::string vary;
  bool nonlinear = false;
  // both
  std::int64_t trials = 100;
  std::uint64_t seed = 1;
  std::string shard = "1/1", out;
  int threads = 0;
  // merge
  std::vector<std::string> files;
  std::string merge_out;
};

validate::MonteCarloOptions options_of(const MonteCarloArgs& a) {
  validate::MonteCarloOptions o;
  o.trials = a.trials;
  o.seed = a.seed;
  o.shard = validate::parse_shard(a.shard);
  o.progress = [](double f, const std::string& m) { show_progress(std::cerr, m, f); };
  o.cancel = polled_interrupt_token();
  return o;
}

CommandResult report(const validate::MonteCarloResult& r, const std::string& out) {
  if (!out.empty()) io::write_text_atomically(out, validate::result_text(r));
  CommandResult c;
  c.summary = validate::summary_to_json(r);
  c.summary["wall_s"] = r.wall_s;
  if (!out.empty()) c.summary["out"] = out;
  const validate::ProbabilityEstimate& e = r.estimate;
  const bool lti = r.study.form == validate::StudyForm::Lti;
  c.text = std::string(lti ? "probability of instability " : "probability of delevitation ") + format_number(e.p) +
           " (" + std::to_string(e.unstable) + " of " + std::to_string(e.trials) + " trials";
  if (!r.shard.whole()) c.text += ", shard " + r.shard.text();
  c.text += "), 95 % Clopper-Pearson interval [" + format_number(e.ci95.lower) + ", " + format_number(e.ci95.upper) + "]";
  if (!out.empty()) c.text += ", wrote " + out;
  return c;
}

CommandResult run_study(const MonteCarloArgs& a) {
  const validate::MonteCarloOptions options = options_of(a);
  jobs::ThreadPool pool(a.threads);
  if (!a.model.empty()) {
    validate::LtiStudy s;
    s.model_file = a.model;
    s.model = io::read_model(a.model);
    s.blocks = mu::BlockStructure::parse(a.blocks);
    s.scale = a.scale;
    return report(validate::run_lti_monte_carlo(s, options, pool), a.out);
  }
  validate::NonlinearStudy s;
  s.trial = a.trial;
  s.trial.seed = a.seed;
  apply_set_options(a.sets, s.trial.overrides);
  s.vary = validate::parse_variations(a.vary);
  return report(validate::run_nonlinear_monte_carlo(s, options, pool), a.out);
}

CommandResult run_merge(const MonteCarloArgs& a) {
  std::vector<validate::MonteCarloResult> shards;
  for (const std::string& f : a.files)
    shards.push_back(validate::result_from_json(io::parse_json_text(io::read_text_file(f), f), f));
  return report(validate::merge_shards(shards, a.files), a.merge_out);
}

}  // namespace

void add_montecarlo_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto a = std::make_shared<MonteCarloArgs>();
  amb::SimulationRequest& r = a->trial;
  r.duration_s = 1;
  auto* cmd = app.add_subcommand("montecarlo",
                                 "Monte Carlo: probability of instability (--model) or delevitation (--system) under "
                                 "uniform perturbations, with its Clopper-Pearson 95 % interval (section 4.5)");
  cmd->require_subcommand(0, 1);
  auto* model = cmd->add_option("--model", a->model,
                                "LTI form: state-space model file M whose first inputs/outputs are the uncertainty channels")
                    ->check(non_empty());
  auto* blocks = cmd->add_option("--blocks", a->blocks, "LTI form: real blocks of Delta on M's first channels, e.g. r1,r2");
  auto* scale = cmd->add_option("--scale", a->scale, "LTI form: each delta drawn uniformly in [-scale, scale]")
                    ->check(finite_positive())->capture_default_str();
  auto* system = cmd->add_option("--system", r.system, "Nonlinear form: bundled system (sensed, self_sensing) or system file")
                     ->check(non_empty());
  auto* nonlinear = cmd->add_flag("--nonlinear", a->nonlinear, "Nonlinear form (implied by --system)");
  auto* vary = cmd->add_option("--vary", a->vary,
                               "Nonlinear form: parameters drawn uniformly in nominal(1 +- P), KEY=+-P%,... (e.g. "
                               "kd=+-50%; K_P, K_I, K_D name kp, ki, kd)");
  auto* sets = cmd->add_option("--set", a->sets, "Nonlinear form: override a system key, key=value (repeatable)");
  auto* excitation = cmd->add_option("--excitation", r.excitation,
                                     "Nonlinear form: excitation of every trial, JSON file or TYPE:key=value,... (default "
                                     "none: the rotor starts centred at rest and gravity pulls it)")
                         ->check(non_empty());
  auto* point = cmd->add_option("--point", r.point, "Nonlinear form: injection point 1, 2 or 3")
                    ->check(CLI::Range(1, 3))->capture_default_str();
  auto* axis = cmd->add_option("--axis", r.axis, "Nonlinear form: injection axis")
                   ->check(CLI::IsMember({"x", "y", "xy"}))->capture_default_str();
  auto* duration = cmd->add_option("--duration", r.duration_s, "Nonlinear form: simulated seconds per trial")
                       ->check(finite_positive())->capture_default_str();
  cmd->add_option("--trials", a->trials, "Trials N of the study")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed: trial i draws from a seed derived from (seed, i)")
      ->check(unsigned_integer())->capture_default_str();
  cmd->add_option("--shard", a->shard, "Run only shard K of N of the study's trials, K/N (same seeds as the whole run)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Write the result to FILE.json (format ambstudio.montecarlo/1)")->check(non_empty());
  cmd->add_option("--threads", a->threads, "Worker threads (0 = one per core; results do not depend on it)")
      ->check(CLI::Range(0, 1024))->capture_default_str();
  model->excludes(system);

  auto* merge = cmd->add_subcommand("merge", "Combine the --shard K/N result files of one study into the whole study's result");
  merge->add_option("files", a->files, "Result files of montecarlo --shard K/N --out FILE, all N of them")
      ->required()->check(non_empty());
  merge->add_option("--out", a->merge_out, "Write the merged result to FILE.json")->check(non_empty());
  merge->fallthrough();
  merge->callback([a, set_action] { set_action([a] { return run_merge(*a); }); });

  const std::vector<CLI::Option*> lti_only = {blocks, scale};
  const std::vector<CLI::Option*> nonlinear_only = {nonlinear, vary, sets, excitation, point, axis, duration};
  cmd->callback([=] {
    if (merge->parsed()) {
      for (const CLI::Option* o : cmd->get_options())
        if (o->count() > 0 && o->get_name() != "--json")
          throw CLI::ValidationError(o->get_name(), "not for montecarlo merge, which reads everything from its files");
      return;
    }
    if (model->count() == 0 && system->count() == 0) throw CLI::RequiredError("--model (LTI form) or --system (nonlinear form)");
    const bool lti = model->count() > 0;
    for (const CLI::Option* o : lti ? nonlinear_only : lti_only)
      if (o->count() > 0)
        throw CLI::ValidationError(o->get_name(), lti ? "only for the nonlinear form (--system)" : "only for the LTI form (--model)");
    if (lti && blocks->count() == 0) throw CLI::RequiredError("--blocks");
    if (!lti && vary->count() == 0) throw CLI::RequiredError("--vary");
    set_action([a] { return run_study(*a); });
  });
}

}  // namespace ambstudio::cli
