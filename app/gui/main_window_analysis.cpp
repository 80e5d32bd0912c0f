// MainWindow's robustness analyses (issue 13): the μ, uncertainty-weights and Monte Carlo docks, and their
// runs as jobs that deliver Analysis entries (analysis_tasks.hpp computes, analysis_views.hpp draws).
#include <QDockWidget>
#include <QFileInfo>
#include <QScrollArea>

#include "amb/system_parameters.hpp"
#include "app/gui/analysis_tasks.hpp"
#include "app/gui/diagnosis_panel.hpp"
#include "app/gui/discrepancy_panel.hpp"
#include "app/gui/identify_amb_panel.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/montecarlo_panel.hpp"
#include "app/gui/mu_panel.hpp"
#include "app/gui/weights_panel.hpp"
#include "core/message_text.hpp"
#include "pipeline/augmented_sweep.hpp"
#include "pipeline/controller_uncertainty.hpp"
#include "pipeline/dynamic_uncertainty.hpp"
#include "pipeline/position_information.hpp"

namespace ambstudio::gui {
namespace {

std::shared_ptr<ProjectEntry> analysis_entry(const QString& name, const QString& source, nlohmann::json result) {
  auto entry = std::make_shared<ProjectEntry>();
  entry->kind = EntryKind::Analysis;
  entry->name = name;
  entry->source = source;
  entry->summary = std::move(result);
  return entry;
}

QString mu_message(const QString& name, const nlohmann::json& r) {
  QString m = QString("%1: \u03bc peak %2 at %3 Hz, margin %4")
                  .arg(name)
                  .arg(r.value("mu_upper_peak", 0.0), 0, 'g', 4)
                  .arg(r.value("peak_frequency_hz", 0.0), 0, 'g', 4)
                  .arg(r["margin"].is_number() ? QString::number(r["margin"].get<double>(), 'g', 4) : QString("\u221e"));
  if (r["exact_margin"].is_number()) m += QString(", exact margin %1").arg(r["exact_margin"].get<double>(), 0, 'g', 4);
  return m;
}

QString weights_message(const QString& name, const nlohmann::json& r) {
  QStringList fits;
  for (const auto& f : r["fits"])
    fits << QString("%1 %2/%3").arg(QString::fromStdString(f["method"].get<std::string>())).arg(f["order_num"].get<int>())
                .arg(f["order_den"].get<int>());
  return QString("%1 at %2 dB: %3 (zeros/poles)").arg(name).arg(r["tol_db"].get<double>()).arg(fits.join(", "));
}

QString percent(const nlohmann::json& v) { return v.is_number() ? QString::number(v.get<double>(), 'f', 2) + " %" : QString("-"); }

QString chain_message(const QString& name, const nlohmann::json& s) {
  QString m = QString("%1: closed loop %2").arg(name, s["stable"].get<bool>() ? "stable" : "unstable");
  for (const char* check : {"a", "b", "c"})
    m += QString(", (%1) R\u00b2 x %2 y %3").arg(check, percent(s["closed_loop_r2"][check]["x"]), percent(s["closed_loop_r2"][check]["y"]));
  if (s.contains("dynamic_uncertainty")) {
    const nlohmann::json& d = s["dynamic_uncertainty"];
    m += QString("; dynamic uncertainty in the %1: \u03bc peak %2 at %3 Hz (%4 in the measured band), weight scale factor %5")
             .arg(QString::fromStdString(d["subsystem"].get<std::string>()))
             .arg(d["mu_upper_peak"].get<double>(), 0, 'g', 4)
             .arg(d["peak_frequency_hz"].get<double>(), 0, 'g', 4)
             .arg(d["mu_peak_in_band"].get<double>(), 0, 'g', 4)
             .arg(d["scale_factor"].is_number() ? d["scale_factor"].get<double>() : INFINITY, 0, 'g', 3);
  }
  return m;
}

std::shared_ptr<ProjectEntry> model_entry(const QString& name, const QString& source, const lti::StateSpace& model,
                                          nlohmann::json summary) {
  auto e = std::make_shared<ProjectEntry>();
  e->kind = EntryKind::Model;
  e->name = name, e->source = source;
  e->model = std::make_shared<const lti::StateSpace>(model);
  e->summary = std::move(summary);
  return e;
}

std::shared_ptr<ProjectEntry> data_entry(const QString& name, const QString& source, const io::TimeSeries& record,
                                         std::vector<std::string> inputs, std::vector<std::string> outputs) {
  auto e = std::make_shared<ProjectEntry>();
  e->kind = EntryKind::DataSet;
  e->name = name, e->source = source;
  e->record = std::make_shared<const io::TimeSeries>(record);
  e->inputs = std::move(inputs), e->outputs = std::move(outputs);
  return e;
}

}  // namespace

void MainWindow::build_analysis_panels() {
  mu_panel_ = new MuPanel(project_);
  mu_dock_ = add_panel("\u03bc analysis", "mu_panel", mu_panel_, Qt::RightDockWidgetArea);
  connect(mu_panel_, &MuPanel::run_requested, this, &MainWindow::run_mu);
  weights_panel_ = new WeightsPanel;
  weights_dock_ = add_panel("Uncertainty weights", "weights_panel", weights_panel_, Qt::RightDockWidgetArea);
  connect(weights_panel_, &WeightsPanel::run_requested, this, &MainWindow::run_weights);
  connect(weights_panel_, &WeightsPanel::retune_requested, this, &MainWindow::retune_weights);
  montecarlo_panel_ = new MonteCarloPanel(project_);
  montecarlo_dock_ = add_panel("Monte Carlo", "montecarlo_panel", montecarlo_panel_, Qt::RightDockWidgetArea);
  connect(montecarlo_panel_, &MonteCarloPanel::run_requested, this, &MainWindow::run_montecarlo);
  amb_chain_panel_ = new AmbChainPanel;
  amb_chain_dock_ = add_panel("AMB subsystem chain", "amb_chain_panel", amb_chain_panel_, Qt::RightDockWidgetArea);
  connect(amb_chain_panel_, &AmbChainPanel::run_requested, this, &MainWindow::run_amb_chain);
  diagnosis_panel_ = new DiagnosisPanel(project_);
  diagnosis_dock_ = add_panel("Is this data LTI?", "diagnosis_panel", diagnosis_panel_, Qt::RightDockWidgetArea);
  connect(diagnosis_panel_, &DiagnosisPanel::run_requested, this, &MainWindow::run_diagnosis);
  discrepancy_panel_ = new DiscrepancyPanel(project_);
  // Scrolled: the form, the result tables and the plots' tabs together are taller than a laptop screen allows
  // a dock, and a dock's minimum height would push the window's bottom docks off the screen.
  auto* discrepancy_scroll = new QScrollArea;
  discrepancy_scroll->setWidget(discrepancy_panel_);
  discrepancy_scroll->setWidgetResizable(true);
  discrepancy_scroll->setFrameShape(QFrame::NoFrame);
  discrepancy_dock_ = add_panel("Residual \u2192 effect", "discrepancy_panel", discrepancy_scroll, Qt::RightDockWidgetArea);
  connect(discrepancy_panel_, &DiscrepancyPanel::run_requested, this, &MainWindow::run_discrepancy);
  connect(discrepancy_panel_, &DiscrepancyPanel::cancel_requested, jobs_, &JobRunner::cancel);
  connect(discrepancy_panel_, &DiscrepancyPanel::model_requested, this,
          [this](std::shared_ptr<const lti::StateSpace> model, const QString& name) {
            const QString left_out = QString::fromStdString(model->meta.count("left_out") ? model->meta.at("left_out") : "");
            const int id = project_->add(std::move(*model_entry(name, "residual \u2192 effect", *model, {{"left_out", left_out.toStdString()}})));
            set_modified(true);
            open_entry(id);
            log(QString("%1 added to Models (not in it: %2)").arg(name, left_out));
          });
  // The dock follows its own job: progress, and how it ended (a success shows through show_result).
  connect(jobs_, &JobRunner::progress, discrepancy_panel_, &DiscrepancyPanel::job_progress);
  connect(jobs_, &JobRunner::finished, discrepancy_panel_, [this](int id, const QString&) { discrepancy_panel_->job_ended(id, {}); });
  connect(jobs_, &JobRunner::cancelled, discrepancy_panel_, [this](int id) { discrepancy_panel_->job_ended(id, "Cancelled."); });
  connect(jobs_, &JobRunner::failed, discrepancy_panel_,
          [this](int id, const QString& e) { discrepancy_panel_->job_ended(id, "Failed: " + e); });
  for (QDockWidget* dock : {mu_dock_, weights_dock_, montecarlo_dock_, amb_chain_dock_, diagnosis_dock_, discrepancy_dock_})
    dock->hide();  // the Analysis menu shows them
}

int MainWindow::run_mu(const MuTask& task) {
  const QString what = task.appendix_c ? QString("appendix C") : QString::fromStdString(task.source);
  const QString name = QString("\u03bc %1 %2").arg(what).arg(++analyses_);
  return jobs_->start("\u03bc analysis of " + what, [this, task, name, what](const jobs::ProgressCallback& progress,
                                                                             const jobs::CancellationToken& cancel) {
    nlohmann::json result = gui::run_mu(task, progress, cancel);
    const QString message = mu_message(name, result);
    return result_completion(message, analysis_entry(name, what, std::move(result)), {});
  });
}

int MainWindow::run_weights(const WeightsTask& task) {
  const QString etfe = QString::fromStdString(task.etfe);
  const QString name = QString("weights %1 %2").arg(QFileInfo(etfe).completeBaseName()).arg(++analyses_);
  return jobs_->start("weights of " + etfe, [this, task, name, etfe](const jobs::ProgressCallback&,
                                                                     const jobs::CancellationToken& cancel) {
    auto entry = analysis_entry(name, etfe, gui::run_weights(task, cancel));
    const QString message = weights_message(name, entry->summary);
    return JobRunner::Completion{message, [this, entry] {
                                   const int id = project_->add(std::move(*entry));
                                   weights_entry_ = id;  // what a later tolerance change re-fits
                                   set_modified(true);
                                   open_entry(id);
                                 }};
  });
}

int MainWindow::retune_weights(const WeightsTask& task) {
  const ProjectEntry* e = project_->entry(weights_entry_);
  if (!e || e->kind != EntryKind::Analysis || e->summary.value("etfe", "") != task.etfe) return 0;
  jobs_->cancel(retune_job_);  // only the latest settings matter
  const int target = weights_entry_;
  const QString name = e->name;
  retune_job_ = jobs_->start("re-fit of " + name, [this, task, target, name](const jobs::ProgressCallback&,
                                                                            const jobs::CancellationToken& cancel) {
    nlohmann::json result = gui::run_weights(task, cancel);
    const QString message = weights_message(name, result);
    return JobRunner::Completion{message, [this, target, result = std::move(result)] {
                                   project_->set_summary(target, result);  // redraws its open view
                                 }};
  });
  return retune_job_;
}

int MainWindow::run_montecarlo(const MonteCarloTask& task) {
  const QString what = QString::fromStdString(task.lti ? task.lti_study.model_file : task.nonlinear.trial.system);
  const QString name = QString("Monte Carlo %1 %2").arg(QFileInfo(what).completeBaseName()).arg(++analyses_);
  // The running estimates go to the dock's live plot through a mailbox it empties on the GUI thread.
  auto estimates = std::make_shared<RunningEstimates>();
  const int id = jobs_->start("Monte Carlo of " + what, [this, task, name, what, estimates](
                                                            const jobs::ProgressCallback& progress,
                                                            const jobs::CancellationToken& cancel) {
    jobs::ThreadPool pool;  // the trials on every core, beside the job's own thread
    const auto running = [estimates](const validate::ProbabilityEstimate& e) { estimates->add(e); };
    nlohmann::json result = gui::run_montecarlo(task, pool, progress, cancel, running);
    const nlohmann::json& e = result["summary"];
    const QString message = QString("%1: p = %2 (%3 of %4), 95 % [%5, %6]")
                                .arg(name)
                                .arg(e.value("p_unstable", 0.0), 0, 'g', 3)
                                .arg(e.value("unstable", 0))
                                .arg(e.value("trials", 0))
                                .arg(e["ci95"][0].get<double>(), 0, 'g', 3)
                                .arg(e["ci95"][1].get<double>(), 0, 'g', 3);
    return result_completion(message, analysis_entry(name, what, std::move(result)), {});
  });
  montecarlo_panel_->follow_job(jobs_, id, task, estimates);
  return id;
}

int MainWindow::run_amb_chain(const AmbChainTask& task) {
  amb::SystemParameters system;
  try {
    system = amb::load_system(task.system);
  } catch (const std::exception&) {
    return 0;  // the panel shows why
  }
  const QString what = QString::fromStdString(task.system);
  const QString name = QString("chain %1 %2").arg(QFileInfo(what).completeBaseName()).arg(++analyses_);
  return jobs_->start("AMB subsystem chain of " + what, [this, task, system, name, what](const jobs::ProgressCallback& progress,
                                                                                        const jobs::CancellationToken& cancel) {
    pipeline::AmbIdentificationOptions o = task.options;
    o.experiment.rate_hz = system.control_frequency;
    o.progress = progress;
    o.cancel = cancel;
    const pipeline::AmbIdentificationResult r = pipeline::identify_amb(system, o);
    nlohmann::json summary = pipeline::summary_to_json(r);
    summary["system"] = task.system;
    std::vector<std::shared_ptr<ProjectEntry>> entries;
    for (const auto& s : r.subsystems)
      entries.push_back(model_entry(name + " " + QString::fromStdString(s.name), what, s.result.model.plant, ident::summary_to_json(s.result)));
    const pipeline::AmbLoopModels loop = pipeline::loop_models(r, system);
    if (!task.vary.empty() && r.stable) {
      const pipeline::PidGains gains = pipeline::PidGains::of(system);
      const pipeline::ControllerUncertaintyStudy u = pipeline::controller_uncertainty_study(
          loop, gains, validate::parse_variations(task.vary), name.toStdString() + " " + task.vary, cancel);
      summary["controller_uncertainty"] = pipeline::study_summary(u);
      summary["controller_uncertainty"]["vary"] = task.vary;
      entries.push_back(model_entry(name + " uncertain loop", what, u.loop.M, summary["controller_uncertainty"]));
      entries.push_back(model_entry(name + " uncertain loop N11", what, u.loop.n11(), summary["controller_uncertainty"]));
      entries.push_back(analysis_entry("\u03bc " + name + " " + QString::fromStdString(task.vary), what, u.mu));
    }
    if (!task.dynamic.empty() && r.stable) {
      pipeline::DynamicUncertaintyOptions d;
      d.subsystem = pipeline::uncertain_subsystem_from_string(task.dynamic);
      d.cancel = cancel, d.progress = progress;
      const pipeline::DynamicUncertaintyStudy u = pipeline::dynamic_uncertainty_study(system, loop, d);
      summary["dynamic_uncertainty"] = pipeline::summary_to_json(u);
      const QString label = name + " dynamic " + QString::fromStdString(task.dynamic);
      for (const auto& c : u.channels) {  // the ETFE against both fitters' weights, as the weights dock shows them
        WeightsTask w;
        w.etfe = c.input + " → " + c.output;
        w.data = std::make_shared<const uncertainty::MagnitudeData>(
            uncertainty::MagnitudeData{Eigen::Map<const Eigen::VectorXd>(c.frequency_hz.data(), static_cast<Eigen::Index>(c.frequency_hz.size())),
                                       c.mismatch[0]});
        w.methods = {uncertainty::WeightFitMethod::LowestOrder, uncertainty::WeightFitMethod::Thesis};
        w.options = d.fit;
        entries.push_back(analysis_entry("weights " + label + " " + QString::fromStdString(w.etfe), what, gui::run_weights(w, cancel)));
      }
      entries.push_back(model_entry(label + " loop", what, u.M, summary["dynamic_uncertainty"]));
      entries.push_back(model_entry(label + " loop N11", what, u.n11(), summary["dynamic_uncertainty"]));
      entries.push_back(analysis_entry("\u03bc " + label, what, u.mu));
      const pipeline::AugmentedSweep sweep = pipeline::augmented_sweep(system, loop, u, {}, cancel);
      summary["augmented_sweep"] = pipeline::summary_to_json(sweep);  // figure 4.9: the weights with Δ = 1 on a sine sweep
      entries.push_back(data_entry(label + " augmented sweep", QString::fromStdString(sweep.description), sweep.record, {"ref_x", "ref_y"},
                                   {"x", "y", "x_nominal", "y_nominal", "x_augmented", "y_augmented"}));
    }
    if (task.position_check) {
      pipeline::PositionInformationOptions po;
      po.experiment.cancel = cancel;
      const pipeline::PositionInformationCheck check = pipeline::position_information_check(system, po);
      summary["position_information"] = pipeline::summary_to_json(check);
      std::vector<std::string> envelopes;
      for (const auto& c : check.coils) envelopes.insert(envelopes.end(), {"env_" + c.coil, "env_" + c.coil + "_model"});
      entries.push_back(data_entry(name + " position information", QString::fromStdString(check.description), check.record, {"x", "y"},
                                   envelopes));
    }
    entries.push_back(model_entry(name + " closed loop", what, r.closed_loop, summary));
    for (const auto& c : r.checks) {
      if (c.record.samples() == 0) continue;
      entries.push_back(data_entry(name + " check " + QString::fromStdString(c.name), QString::fromStdString(c.description), c.record,
                                   {"ref_x", "ref_y"}, {"x", "y", "x_model", "y_model"}));
    }
    return JobRunner::Completion{chain_message(name, summary), [this, entries] {
                                   int last = 0, shown = 0;  // the last μ study if there is one, else check (a)
                                   for (const auto& e : entries) {
                                     const EntryKind kind = e->kind;
                                     last = project_->add(std::move(*e));
                                     if (kind == EntryKind::Analysis || (kind == EntryKind::DataSet && !shown)) shown = last;
                                   }
                                   set_modified(true);
                                   open_entry(shown ? shown : last);
                                 }};
  });
}

int MainWindow::run_diagnosis(const DiagnosisTask& task) {
  const QString data = QString::fromStdString(task.data_name);
  const QString name = QString("LTI diagnosis %1 %2").arg(data).arg(++analyses_);
  return jobs_->start("diagnosis of " + data, [this, task, name, data](const jobs::ProgressCallback& progress,
                                                                      const jobs::CancellationToken& cancel) {
    nlohmann::json result = gui::run_diagnosis(task, progress, cancel);
    const nlohmann::json& linear = result["linear"];
    const QString message =
        QString("%1: stationary %2, linear %3")
            .arg(name, result["stationary"].get<bool>() ? "yes" : "no",
                 linear.is_null() ? QString("not measured")
                                  : QString("%1 (R\u00b2 %2)")
                                        .arg(linear.get<bool>() ? "yes" : "no")
                                        .arg(result["linearity"]["r2_all"].get<double>(), 0, 'g', 4));
    auto entry = analysis_entry(name, data, result);
    return JobRunner::Completion{message, [this, entry, result] {
                                   diagnosis_panel_->show_result(result);
                                   const int id = project_->add(std::move(*entry));
                                   set_modified(true);
                                   open_entry(id);
                                 }};
  });
}

namespace {

QString discrepancy_message(const QString& name, const nlohmann::json& r) {
  QStringList outputs, effects;
  for (const auto& o : r["outputs"]) {
    const std::string n = o.get<std::string>();
    outputs << QString("%1 NRMSE %2 % \u2192 %3 %")
                   .arg(QString::fromStdString(n))
                   .arg(100 * r["baseline"]["nrmse"][n].get<double>(), 0, 'f', 2)
                   .arg(100 * r["final"]["nrmse"][n].get<double>(), 0, 'f', 2);
  }
  for (const auto& e : r["effects"]) effects << QString::fromStdString(e["name"].get<std::string>());
  return QString("%1: %2; %3").arg(name, outputs.join(", "), effects.isEmpty() ? QString("no effect found") : "with " + effects.join(", "));
}

}  // namespace

int MainWindow::run_discrepancy(const reports::DiscrepancyTask& task) {
  const QString data = QString::fromStdString(task.data_name);
  const QString name = QString("residual \u2192 effect %1 %2").arg(data).arg(++analyses_);
  const int id = jobs_->start("residual \u2192 effect of " + data, [this, task, name, data](const jobs::ProgressCallback& progress,
                                                                                         const jobs::CancellationToken& cancel) {
    nlohmann::json report = reports::run_discrepancy(task, progress, cancel).report;
    const QString message = discrepancy_message(name, report);
    if (task.system)  // the simulator variant's report shows in the dock only (no Analysis view reads it yet)
      return JobRunner::Completion{message, [this, report = std::move(report)] { discrepancy_panel_->show_result(report); }};
    auto entry = analysis_entry(name, data, report);
    return JobRunner::Completion{message, [this, entry, report = std::move(report)] {
                                   discrepancy_panel_->show_result(report);
                                   const int added = project_->add(std::move(*entry));
                                   set_modified(true);
                                   open_entry(added);
                                 }};
  });
  discrepancy_panel_->job_started(id);
  return id;
}

}  // namespace ambstudio::gui
