#include "app/gui/identify_panel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <algorithm>

#include "app/gui/data_choice.hpp"
#include "app/gui/form_problems.hpp"
#include "app/gui/project_model.hpp"

namespace ambstudio::gui {

std::vector<std::string> signal_list(const QString& text) {
  std::vector<std::string> names;
  for (const QString& item : text.split(',', Qt::SkipEmptyParts))
    if (!item.trimmed().isEmpty()) names.push_back(item.trimmed().toStdString());
  return names;
}

IdentifyPanel::IdentifyPanel(ProjectModel* project, QWidget* parent)
    : QWidget(parent), project_(project), data_(new QComboBox), method_(new QComboBox), focus_(new QComboBox),
      inputs_(new QLineEdit), outputs_(new QLineEdit), order_(new QSpinBox), fraction_(new QDoubleSpinBox),
      problems_(new_problem_label()), run_(new QPushButton("Run")) {
  data_->setToolTip("A data set of the project, or a simulation's record");
  inputs_->setToolTip("Input signals, comma separated (the data set's inputs by default)");
  outputs_->setToolTip("Output signals, comma separated");
  method_->addItems({"n4sid", "moesp", "pem", "arx"});
  method_->setToolTip("Subspace (N4SID, MOESP), prediction-error refinement of N4SID (PEM), or least-squares ARX");
  order_->setRange(0, 200);
  order_->setSpecialValueText("auto");
  order_->setToolTip("States of the model; auto: proposed at the largest gap of the singular values");
  focus_->addItems({"prediction", "simulation"});
  focus_->setToolTip("PEM: one-step prediction error (may return an unstable plant, section 3.4) or the "
                     "simulation error (a stable model)");
  fraction_->setRange(0.05, 0.95), fraction_->setDecimals(2), fraction_->setSingleStep(0.05), fraction_->setValue(0.7);
  fraction_->setToolTip("The first part of the record estimates, the rest validates (fit % as (3.7))");
  auto* form = new QFormLayout(this);
  form->addRow("Data", data_);
  form->addRow("Inputs", inputs_);
  form->addRow("Outputs", outputs_);
  form->addRow("Method", method_);
  form->addRow("Order", order_);
  form->addRow("PEM focus", focus_);
  form->addRow("Estimation share", fraction_);
  form->addRow(problems_);
  form->addRow(run_);
  connect(data_, qOverload<int>(&QComboBox::currentIndexChanged), this, &IdentifyPanel::take_roles);
  for (QLineEdit* e : {inputs_, outputs_}) connect(e, &QLineEdit::textChanged, this, &IdentifyPanel::check);
  connect(method_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this] { focus_->setEnabled(method_->currentText() == "pem"); });
  focus_->setEnabled(false);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(task()); });
  connect(project_, &QStandardItemModel::rowsInserted, this, &IdentifyPanel::list_data);
  connect(project_, &QStandardItemModel::rowsRemoved, this, &IdentifyPanel::list_data);
  connect(project_, &ProjectModel::entry_changed, this, &IdentifyPanel::list_data);
  list_data();
}

// Data sets, then simulations (their records), by name; the choice is kept where it still exists.
void IdentifyPanel::list_data() {
  if (list_data_and_models(*project_, data_)) take_roles();
  check();
}

// The chosen data's roles: a data set's as imported; a simulation's loop inputs and positions.
void IdentifyPanel::take_roles() {
  show_default_roles(project_->entry(data_->currentData().toInt()), inputs_, outputs_);
  check();
}

IdentificationTask IdentifyPanel::task() const {
  IdentificationTask t;
  t.data_id = data_->currentData().toInt();
  t.inputs = signal_list(inputs_->text());
  t.outputs = signal_list(outputs_->text());
  t.estimation_fraction = fraction_->value();
  t.request.method = ident::method_from_string(method_->currentText().toStdString());
  t.request.order = order_->value();
  t.request.focus = focus_->currentText() == "simulation" ? ident::PemFocus::Simulation : ident::PemFocus::Prediction;
  return t;
}

// What can be told before a run: data chosen, signals it has, at least one of each; the engine checks the
// rest (excitation, orders) and a refusal shows in the jobs panel.
void IdentifyPanel::check() {
  const ProjectEntry* e = project_->entry(data_->currentData().toInt());
  const IdentificationTask t = task();
  QString problem = signal_choice_problem(e, t.inputs, t.outputs);
  show_problem(problems_, problem);
  mark_field(inputs_, problem.startsWith("Inputs"));
  mark_field(outputs_, problem.startsWith("Outputs"));
  run_->setEnabled(problem.isEmpty());
}

QString IdentifyPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

}  // namespace ambstudio::gui
