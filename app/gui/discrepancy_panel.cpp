#include "app/gui/discrepancy_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QSignalBlocker>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "app/common/discrepancy_page.hpp"
#include "app/gui/data_choice.hpp"
#include "app/gui/form_problems.hpp"
#include "app/gui/identify_panel.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"
#include "discrepancy/discrepancy_analysis.hpp"
#include "discrepancy/effect.hpp"
#include "io/atomic_file.hpp"

namespace ambstudio::gui {
namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

QString number(double v, int digits = 4) { return std::isfinite(v) ? QString::number(v, 'g', digits) : QString("\u2014"); }

QString percent(double fraction) { return QString::number(100 * fraction, 'f', 2) + " %"; }

// Columns of the hypotheses tree.
enum Column { kEffect, kPlausible, kWhere, kParameters, kGain, kCriterion, kVerdict, kColumns };

}  // namespace

DiscrepancyPanel::DiscrepancyPanel(ProjectModel* project, QWidget* parent)
    : QWidget(parent), project_(project), data_(new QComboBox), model_(new QComboBox), inputs_(new QLineEdit),
      outputs_(new QLineEdit), estimate_(new QLineEdit), validate_(new QLineEdit), fraction_(new QDoubleSpinBox),
      order_(new QSpinBox), max_effects_(new QSpinBox), point_(new QSpinBox),
      initial_state_(new QCheckBox("Estimate the initial state (score the whole validation part)")), effects_(new QListWidget), problems_(new_problem_label()),
      status_(new QLabel), errors_(new QLabel), run_(new QPushButton("Run")), cancel_(new QPushButton("Cancel")),
      reject_(new QPushButton("Reject the selected effect and run again")),
      add_model_(new QPushButton("Add linear part to Models")), export_(new QPushButton("Export HTML report\u2026")),
      progress_(new QProgressBar), hypotheses_(new QTreeWidget), found_(new QTableWidget), tabs_(new QTabWidget) {
  data_->setToolTip("A data set of the project, or a simulation's record (closed-loop data is fine: say which "
                    "signals are the inputs)");
  inputs_->setToolTip("Input signals, comma separated (the data set's inputs by default)");
  outputs_->setToolTip("Output signals, comma separated");
  model_->setToolTip("The model whose residual is traced (its signals named as the data's; a continuous model is "
                     "ZOH-discretised); none: a linear model is fitted on the estimation part (PEM, simulation focus)");
  order_->setRange(0, 40);
  order_->setSpecialValueText("auto");
  order_->setToolTip("Without a model: the fitted model's order (auto: from the singular-value gap)");
  fraction_->setRange(0.05, 0.95), fraction_->setSingleStep(0.05), fraction_->setDecimals(2), fraction_->setValue(0.5);
  fraction_->setToolTip("The first share of the record estimates (the effects are fitted there), the rest validates "
                        "(they are scored there); ignored when sample ranges are given");
  estimate_->setPlaceholderText("A:B (empty: by the share)");
  validate_->setPlaceholderText("C:D (empty: by the share)");
  for (QLineEdit* e : {estimate_, validate_})
    e->setToolTip("Samples, 0-based, end exclusive; the two parts must not overlap");
  max_effects_->setRange(0, 20), max_effects_->setValue(4);
  point_->setRange(1, 3), point_->setValue(1), point_->setEnabled(false);
  point_->setToolTip("With a simulator system: where the inputs (the two excitation channels x, y) were injected "
                     "(1 reference [m], 2 controller output [A], 3 output [m]); a simulation's ref_x, ref_y at point 1");
  max_effects_->setToolTip("At most this many effects are added (greedily, the best first)");
  initial_state_->setChecked(true);
  initial_state_->setToolTip("Each model's validation response starts from the state that fits the part's first "
                             "samples best, as MATLAB's compare does; unticked: from zero, the start-up skipped");
  effects_->setToolTip("The effects of the library to consider; untick one to reject it (the next run goes without it)");
  effects_->setFlow(QListView::LeftToRight);
  effects_->setWrapping(true);
  effects_->setResizeMode(QListView::Adjust);
  effects_->setSpacing(2);
  for (const std::string& name : discrepancy::effect_names()) {
    auto* item = new QListWidgetItem(q(name), effects_);
    item->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
    item->setCheckState(Qt::Checked);
  }
  model_->setToolTip(model_->toolTip() + "; or a simulator system of the project (its effect keys are the hypotheses, "
                     "fitted by re-simulating the record's excitation)");
  effects_->setMaximumHeight(4 * effects_->fontMetrics().height() + 16);
  cancel_->setEnabled(false);
  cancel_->setToolTip("Stop the running analysis (at its next check)");
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setTextVisible(false);
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  errors_->setWordWrap(true);
  errors_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  errors_->setStyleSheet("font-weight: bold");

  hypotheses_->setColumnCount(kColumns);
  hypotheses_->setHeaderLabels({"Effect", "Plausible", "Where", "Fitted parameters", "NRMSE \u00d7", "\u0394AIC", "Verdict"});
  hypotheses_->setToolTip("Every round fits each plausible effect on the estimation part and scores it on the validation "
                          "part; the best is accepted (green) when it lowers Akaike's criterion and cuts the NRMSE "
                          "enough. Expand an effect for its evidence.");
  hypotheses_->setAlternatingRowColors(true);
  found_->setColumnCount(5);
  found_->setHorizontalHeaderLabels({"Effect", "Where", "Fitted parameters", "NRMSE \u00d7", "Evidence"});
  found_->setSelectionBehavior(QAbstractItemView::SelectRows);
  found_->setSelectionMode(QAbstractItemView::SingleSelection);
  found_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  found_->horizontalHeader()->setStretchLastSection(true);
  found_->verticalHeader()->setVisible(true);
  reject_->setToolTip("Untick this effect in the library and run the analysis again without it");
  add_model_->setToolTip("The augmented model's linear part (its core with delays and lags; the nonlinear stages are "
                         "listed in the model's meta \u201cleft_out\u201d) as a new entry under Models");
  for (QPushButton* b : {reject_, add_model_, export_}) b->setEnabled(false);

  auto* form = new QFormLayout;
  form->addRow("Data", data_);
  form->addRow("Inputs", inputs_);
  form->addRow("Outputs", outputs_);
  form->addRow("Model", model_);
  form->addRow("Order (fitted)", order_);
  form->addRow("Injection point", point_);
  form->addRow("Estimation share", fraction_);
  auto* ranges = new QHBoxLayout;
  ranges->addWidget(new QLabel("estimate"));
  ranges->addWidget(estimate_);
  ranges->addWidget(new QLabel("validate"));
  ranges->addWidget(validate_);
  form->addRow("Or samples", ranges);
  form->addRow("Effects", effects_);
  form->addRow("At most", max_effects_);
  form->addRow(initial_state_);
  form->addRow(problems_);
  auto* run_row = new QHBoxLayout;
  run_row->addWidget(run_);
  run_row->addWidget(cancel_);
  run_row->addWidget(progress_, 1);

  auto* found_page = new QWidget;
  auto* found_layout = new QVBoxLayout(found_page);
  found_layout->setContentsMargins(0, 0, 0, 0);
  found_layout->addWidget(found_, 1);
  found_layout->addWidget(reject_);
  tabs_->addTab(hypotheses_, "Hypotheses");
  tabs_->addTab(found_page, "Effects found");
  auto* result_row = new QHBoxLayout;
  result_row->addWidget(add_model_);
  result_row->addWidget(export_);
  result_row->addStretch(1);

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addLayout(run_row);
  layout->addWidget(status_);
  layout->addWidget(errors_);
  layout->addWidget(tabs_, 1);
  layout->addLayout(result_row);

  connect(data_, qOverload<int>(&QComboBox::currentIndexChanged), this, &DiscrepancyPanel::take_roles);
  connect(model_, qOverload<int>(&QComboBox::currentIndexChanged), this, &DiscrepancyPanel::model_changed);
  connect(point_, qOverload<int>(&QSpinBox::valueChanged), this, &DiscrepancyPanel::check);
  for (QLineEdit* e : {inputs_, outputs_, estimate_, validate_}) connect(e, &QLineEdit::textChanged, this, &DiscrepancyPanel::check);
  connect(fraction_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &DiscrepancyPanel::check);
  connect(effects_, &QListWidget::itemChanged, this, &DiscrepancyPanel::check);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(task()); });
  connect(cancel_, &QPushButton::clicked, this, [this] {
    if (job_) Q_EMIT cancel_requested(job_);
  });
  connect(found_, &QTableWidget::itemSelectionChanged, this,
          [this] { reject_->setEnabled(!found_->selectedItems().isEmpty() && !job_); });
  connect(reject_, &QPushButton::clicked, this, [this] {
    const auto rows = found_->selectionModel()->selectedRows();
    if (!rows.isEmpty()) reject_effect(rows.front().row());
  });
  connect(add_model_, &QPushButton::clicked, this, &DiscrepancyPanel::add_linear_part);
  connect(export_, &QPushButton::clicked, this, &DiscrepancyPanel::export_dialog);
  connect(project_, &QStandardItemModel::rowsInserted, this, &DiscrepancyPanel::list_entries);
  connect(project_, &QStandardItemModel::rowsRemoved, this, &DiscrepancyPanel::list_entries);
  connect(project_, &ProjectModel::entry_changed, this, &DiscrepancyPanel::list_entries);
  list_entries();
}

// Data sets then simulations, and the project's models after "none"; the choices are kept where they exist.
void DiscrepancyPanel::list_entries() {
  const int chosen = model_->currentData().toInt();
  const bool roles = list_data_and_models(*project_, data_, model_, "none: fit one (PEM)");
  {
    const QSignalBlocker block(model_);
    for (int id : project_->ids(EntryKind::System)) {  // after the models: the simulator variant
      model_->addItem("system: " + project_->entry(id)->name, id);
      if (id == chosen) model_->setCurrentIndex(model_->count() - 1);
    }
  }
  model_changed();
  if (roles) take_roles();
  check();
}

bool DiscrepancyPanel::system_chosen() const {
  const ProjectEntry* m = project_->entry(model_->currentData().toInt());
  return m && m->kind == EntryKind::System;
}

// The library follows the model: discrepancy's effects for a state-space model (or none), the simulator's
// keys for a system; the fitted order is for no model only, the injection point for a system only.
void DiscrepancyPanel::model_changed() {
  const bool simulator = system_chosen();
  point_->setEnabled(simulator);
  order_->setEnabled(!simulator);
  initial_state_->setEnabled(!simulator);
  if (simulator != listing_simulator_effects_) {
    const QSignalBlocker block(effects_);
    effects_->clear();
    for (const std::string& name : simulator ? pipeline::simulator_effect_names() : discrepancy::effect_names()) {
      auto* item = new QListWidgetItem(q(name), effects_);
      item->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
      item->setCheckState(Qt::Checked);
    }
    listing_simulator_effects_ = simulator;
  }
  check();
}

void DiscrepancyPanel::take_roles() {
  show_default_roles(project_->entry(data_->currentData().toInt()), inputs_, outputs_);
  check();
}

std::vector<std::string> DiscrepancyPanel::chosen_effects() const {
  std::vector<std::string> names;
  for (int k = 0; k < effects_->count(); ++k)
    if (effects_->item(k)->checkState() == Qt::Checked) names.push_back(effects_->item(k)->text().toStdString());
  return names;
}

reports::DiscrepancyTask DiscrepancyPanel::task() const {
  const ProjectEntry* e = project_->entry(data_->currentData().toInt());
  require(e && e->record, "Data", "import a data set or run a simulation first");
  reports::DiscrepancyTask t;
  t.record = e->record;
  t.data_name = e->name.toStdString();
  t.inputs = signal_list(inputs_->text());
  t.outputs = signal_list(outputs_->text());
  if (const ProjectEntry* m = project_->entry(model_->currentData().toInt()); m && m->model) {
    t.model = m->model;
    t.model_name = m->name.toStdString();
  } else if (m && m->kind == EntryKind::System) {
    t.system = amb::load_system(m->source.toStdString(), m->overrides);
    t.system_name = m->name.toStdString();
    t.point = point_->value();
  }
  const QString est = estimate_->text().trimmed(), val = validate_->text().trimmed();
  require(est.isEmpty() == val.isEmpty(), "Samples", "give both ranges, or neither (then the share splits the record)");
  if (!est.isEmpty())
    t.split = ident::DataSplit{ident::parse_sample_range(est.toStdString(), "Estimate"),
                               ident::parse_sample_range(val.toStdString(), "Validate")};
  t.fraction = fraction_->value();
  const std::vector<std::string> chosen = chosen_effects();
  require(!chosen.empty(), "Effects", "tick at least one effect of the library");
  // All ticked is the whole library (also effects added to it later); else exactly those.
  if (int(chosen.size()) < effects_->count()) t.options.effects = chosen;
  t.options.order = order_->value();
  t.options.max_effects = max_effects_->value();
  t.options.estimate_initial_state = initial_state_->isChecked();
  return t;
}

// What can be told before a run: data, signals it has, the split and the parts' lengths (the signature needs
// 20 of its lags' worth of samples in each), an effect to consider; the engine checks the rest (NaN, the
// model's signals and Ts) and a refusal shows in the status line and the jobs panel.
void DiscrepancyPanel::check() {
  const ProjectEntry* e = project_->entry(data_->currentData().toInt());
  const std::vector<std::string> in = signal_list(inputs_->text()), out = signal_list(outputs_->text());
  QString problem = signal_choice_problem(e, in, out);
  if (problem.isEmpty()) {
    try {
      const reports::DiscrepancyTask t = task();
      const Eigen::Index samples = e->record->samples();
      if (t.system) {
        require(!t.split, "Samples", "a simulator system splits by the share only: leave the ranges empty");
        require(t.inputs.size() == 2, "Inputs", "a simulator system takes the two excitation channels (x, y), e.g. ref_x, ref_y");
      }
      const ident::DataSplit split = t.split ? *t.split : ident::split_by_fraction(samples, t.fraction);
      ident::check_split(split, samples);
      const Eigen::Index least = 20 * Eigen::Index(t.options.signature.max_lag);
      if (split.estimation.size() < least || split.validation.size() < least)
        problem = QString("Split: the parts have %1 and %2 samples; each needs at least %3")
                      .arg(split.estimation.size())
                      .arg(split.validation.size())
                      .arg(least);
    } catch (const std::exception& error) {
      problem = QString::fromUtf8(error.what());
    }
  }
  show_problem(problems_, problem);
  mark_field(inputs_, problem.startsWith("Inputs"));
  mark_field(outputs_, problem.startsWith("Outputs"));
  mark_field(estimate_, problem.startsWith("Estimate") || problem.startsWith("Samples") || problem.contains("estimation"));
  mark_field(validate_, problem.startsWith("Validate") || problem.startsWith("Samples") || problem.contains("validation"));
  mark_field(effects_, problem.startsWith("Effects"));
  run_->setEnabled(problem.isEmpty() && !job_);
}

void DiscrepancyPanel::job_started(int id) {
  job_ = id;
  progress_->setValue(0);
  status_->setText("Running\u2026");
  cancel_->setEnabled(true);
  reject_->setEnabled(false);
  check();
}

void DiscrepancyPanel::job_progress(int id, double fraction, const QString& message) {
  if (id != job_) return;
  progress_->setValue(int(1000 * std::clamp(fraction, 0.0, 1.0)));
  status_->setText(message);
}

void DiscrepancyPanel::job_ended(int id, const QString& how) {
  if (id != job_) return;
  job_ = 0;
  cancel_->setEnabled(false);
  if (!how.isEmpty()) status_->setText(how);  // a success has shown its result already
  reject_->setEnabled(!found_->selectedItems().isEmpty());
  check();
}

// The simulator variant's report (ambstudio.simulator_discrepancy/1): the same errors line, hypotheses and
// effects; no plots (no LTI core: no traces or signatures are kept), no linear part, no page.
void DiscrepancyPanel::show_simulator_result(const nlohmann::json& report) {
  const std::string where = "simulator discrepancy report";
  require(report.value("format", "") == "ambstudio.simulator_discrepancy/1", where, "format ambstudio.simulator_discrepancy/1 expected");
  for (const char* key : {"outputs", "baseline", "final", "effects", "rounds", "stop_reason", "system"})
    require(report.contains(key), where, std::string("key '") + key + "' is missing");
  progress_->setValue(1000);
  QStringList lines, names;
  for (const auto& o : report["outputs"]) {
    const std::string n = o.get<std::string>();
    const auto& b = report["baseline"];
    const auto& f = report["final"];
    lines << QString("%1: NRMSE %2 → %3 (R² %4 → %5; RMS %6 → %7)")
                 .arg(q(n), percent(b["nrmse"][n].get<double>()), percent(f["nrmse"][n].get<double>()),
                      number(b["r2"][n].get<double>(), 5), number(f["r2"][n].get<double>(), 5), number(b["rms"][n].get<double>()),
                      number(f["rms"][n].get<double>()));
  }
  for (const auto& e : report["effects"]) names << q(e["name"].get<std::string>());
  lines << (names.isEmpty() ? QString("No effect found") : "Effects found: " + names.join(", "));
  errors_->setText(lines.join("\n"));
  status_->setText(QString("Model: simulator system %1 · %2 simulations · stopped: %3")
                       .arg(q(report["system"].get<std::string>()))
                       .arg(report.value("simulations", 0))
                       .arg(q(report["stop_reason"].get<std::string>())));
  hypotheses_->clear();
  for (std::size_t k = 0; k < report["rounds"].size(); ++k) {
    auto* round = new QTreeWidgetItem(hypotheses_, {QString("Round %1").arg(k + 1)});
    round->setFirstColumnSpanned(true);
    for (const auto& h : report["rounds"][k]["hypotheses"]) {
      auto* item = new QTreeWidgetItem(round);
      item->setText(kEffect, q(h["name"].get<std::string>()));
      const std::string verdict = h["verdict"].get<std::string>();
      item->setText(kPlausible, verdict == "not plausible" ? "no" : "yes");
      if (h["fitted"].get<bool>()) {
        item->setText(kParameters, q(reports::params_text(h["params"])));
        item->setText(kGain, number(h["gain"].get<double>(), 3));
      }
      item->setText(kVerdict, q(verdict));
      item->setToolTip(kVerdict, q(verdict));
      if (h["accepted"].get<bool>())
        for (int c = 0; c < kColumns; ++c) {
          item->setBackground(c, QColor(226, 243, 226));
          QFont f = item->font(c);
          f.setBold(true);
          item->setFont(c, f);
        }
    }
    round->setExpanded(true);
  }
  hypotheses_->resizeColumnToContents(kEffect);
  found_->clearContents();
  found_->setRowCount(int(report["effects"].size()));
  for (int k = 0; k < found_->rowCount(); ++k) {
    const auto& e = report["effects"][std::size_t(k)];
    QStringList evidence;
    for (const auto& s : e["evidence"]) evidence << q(s.get<std::string>());
    const QString cells[5] = {q(e["name"].get<std::string>()), q(e["where"].get<std::string>()), q(reports::params_text(e["params"])),
                              number(e["gain"].get<double>(), 3), evidence.join("; ")};
    for (int c = 0; c < 5; ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      item->setToolTip(c == 4 ? evidence.join("\n") : cells[c]);
      found_->setItem(k, c, item);
    }
  }
  found_->resizeColumnsToContents();
  if (found_->rowCount() > 0) found_->selectRow(0);
  while (tabs_->count() > 2) {
    QWidget* w = tabs_->widget(2);
    tabs_->removeTab(2);
    delete w;
  }
  plots_.clear();
  result_ = report;
  add_model_->setEnabled(false);
  export_->setEnabled(false);
  reject_->setEnabled(found_->rowCount() > 0 && !job_);
}

void DiscrepancyPanel::show_result(const nlohmann::json& report) {
  if (report.value("format", "") == "ambstudio.simulator_discrepancy/1") return show_simulator_result(report);
  const reports::DiscrepancyReport r = reports::read_discrepancy_report(report, "discrepancy report");
  progress_->setValue(1000);

  QStringList lines;
  for (std::size_t i = 0; i < r.outputs.size(); ++i) {
    const QString unit = r.output_units[i].empty() ? QString() : " " + q(r.output_units[i]);
    lines << QString("%1: NRMSE %2 \u2192 %3 (R\u00b2 %4 \u2192 %5; RMS %6 \u2192 %7%8)")
                 .arg(q(r.outputs[i]), percent(r.baseline.nrmse[i]), percent(r.final.nrmse[i]), number(r.baseline.r2[i], 5),
                      number(r.final.r2[i], 5), number(r.baseline.rms[i]), number(r.final.rms[i]), unit);
  }
  QStringList names;
  for (const auto& e : r.effects) names << q(e.name);
  lines << (names.isEmpty() ? QString("No effect found") : "Effects found: " + names.join(", "));
  errors_->setText(lines.join("\n"));
  status_->setText(QString("Model: %1 \u00b7 estimation %2, validation %3 \u00b7 stopped: %4")
                       .arg(q(r.model), q(r.estimate), q(r.validate), q(r.stop_reason)));

  hypotheses_->clear();
  for (std::size_t k = 0; k < r.rounds.size(); ++k) {
    auto* round = new QTreeWidgetItem(hypotheses_, {QString("Round %1").arg(k + 1)});
    round->setFirstColumnSpanned(true);
    for (const auto& h : r.rounds[k]) {
      auto* item = new QTreeWidgetItem(round);
      item->setText(kEffect, q(h.name));
      item->setText(kPlausible, h.plausible ? "yes" : "no");
      if (h.fitted) {
        item->setText(kWhere, q(h.where));
        item->setText(kParameters, q(reports::params_text(h.params)));
        item->setText(kGain, number(h.gain, 3));
        item->setText(kCriterion, number(h.criterion_change));
      }
      item->setText(kVerdict, q(h.verdict));
      item->setToolTip(kVerdict, q(h.verdict));
      if (h.accepted)
        for (int c = 0; c < kColumns; ++c) {
          item->setBackground(c, QColor(226, 243, 226));
          QFont f = item->font(c);
          f.setBold(true);
          item->setFont(c, f);
        }
      for (const std::string& finding : h.evidence) {
        auto* ev = new QTreeWidgetItem(item, {q(finding)});
        ev->setFirstColumnSpanned(true);
      }
    }
    round->setExpanded(true);
  }
  hypotheses_->resizeColumnToContents(kEffect);

  found_->clearContents();
  found_->setRowCount(int(r.effects.size()));
  for (int k = 0; k < int(r.effects.size()); ++k) {
    const auto& e = r.effects[std::size_t(k)];
    QStringList evidence;
    for (const std::string& s : e.evidence) evidence << q(s);
    const QString cells[5] = {q(e.name), q(e.where), q(reports::params_text(e.params)), number(e.gain, 3), evidence.join("; ")};
    for (int c = 0; c < 5; ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      item->setToolTip(c == 4 ? evidence.join("\n") : cells[c]);
      found_->setItem(k, c, item);
    }
  }
  found_->resizeColumnsToContents();
  if (!r.effects.empty()) found_->selectRow(0);

  // The three plots, replaced by the new result's.
  while (tabs_->count() > 2) {
    QWidget* w = tabs_->widget(2);
    tabs_->removeTab(2);
    delete w;
  }
  plots_.clear();
  const char* titles[3] = {"Residual spectrum", "Correlations", "Validation traces"};
  for (int k = 0; k < 3; ++k) {
    widgets::PlotView* plot = reports::discrepancy_figure(reports::DiscrepancyFigure(k), r.figures).release();
    plots_.push_back(plot);
    tabs_->addTab(plot, titles[k]);
  }
  result_ = report;
  add_model_->setEnabled(true);
  export_->setEnabled(true);
  reject_->setEnabled(!r.effects.empty() && !job_);
}

std::vector<std::string> DiscrepancyPanel::found_effects() const {
  std::vector<std::string> names;
  for (int k = 0; k < found_->rowCount(); ++k) names.push_back(found_->item(k, 0)->text().toStdString());
  return names;
}

void DiscrepancyPanel::reject_effect(int row) {
  if (row < 0 || row >= found_->rowCount()) return;
  const QString name = found_->item(row, 0)->text();
  for (int k = 0; k < effects_->count(); ++k)
    if (effects_->item(k)->text() == name) effects_->item(k)->setCheckState(Qt::Unchecked);
  check();
  if (run_->isEnabled()) Q_EMIT run_requested(task());
}

void DiscrepancyPanel::export_report(const std::string& path) const {
  require(!result_.is_null(), path, "there is no result to report yet: run the analysis first");
  const std::string ext = io::extension_of(path);
  require(ext == "html" || ext == "htm", path, "the report is an HTML page (expected a .html file name)");
  io::write_text_atomically(path, reports::discrepancy_html(result_, path));
}

void DiscrepancyPanel::add_linear_part() {
  if (result_.is_null()) return;
  try {
    const discrepancy::AugmentedModel m = discrepancy::augmented_model_from_json(result_["augmented_model"], "augmented model");
    auto model = std::make_shared<const lti::StateSpace>(reports::linear_part(m));
    Q_EMIT model_requested(model, QString("linear part of %1").arg(q(result_.value("data", std::string("data")))));
  } catch (const std::exception& error) {
    status_->setText("Cannot add the linear part: " + QString::fromUtf8(error.what()));
  }
}

void DiscrepancyPanel::export_dialog() {
  const QString path = QFileDialog::getSaveFileName(this, "Export the HTML report", "discrepancy_report.html",
                                                    "HTML page (*.html)");
  if (path.isEmpty()) return;
  try {
    export_report(path.toStdString());
    status_->setText("Wrote " + path);
  } catch (const std::exception& error) {
    status_->setText("Cannot write the report: " + QString::fromUtf8(error.what()));
  }
}

QString DiscrepancyPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }
QString DiscrepancyPanel::errors_text() const { return errors_->text(); }
QString DiscrepancyPanel::status_text() const { return status_->text(); }

}  // namespace ambstudio::gui
