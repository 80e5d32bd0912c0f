#include "app/gui/diagnosis_panel.hpp"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>

#include "app/gui/data_choice.hpp"
#include "app/gui/form_problems.hpp"
#include "app/gui/identify_panel.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"
#include "widgets/diagnosis_plot.hpp"

namespace ambstudio::gui {

DiagnosisPanel::DiagnosisPanel(ProjectModel* project, QWidget* parent)
    : QWidget(parent), project_(project), data_(new QComboBox), model_(new QComboBox), inputs_(new QLineEdit),
      outputs_(new QLineEdit), segments_(new QSpinBox), window_(new QSpinBox), problems_(new_problem_label()),
      verdict_(new QLabel), run_(new QPushButton("Run")), plot_(new widgets::DiagnosisPlot) {
  data_->setToolTip("A data set of the project, or a simulation's record");
  inputs_->setToolTip("Input signals, comma separated (the data set's inputs by default)");
  outputs_->setToolTip("Output signals, comma separated");
  model_->setToolTip("The LTI model whose simulated output gives R\u00b2 (3.7) and the gain measure (3.8); "
                     "none: an N4SID model is fitted to the first half and measured on the second");
  segments_->setRange(4, 100000), segments_->setSingleStep(2), segments_->setValue(60);
  segments_->setToolTip("Run-test segments (even; the reference uses 60 of about 1000 samples each)");
  window_->setRange(0, 100000000);
  window_->setSpecialValueText("segment");
  window_->setToolTip("Samples per window of the windowed gain (3.9); default: the run test's segment length");
  verdict_->setWordWrap(true);
  verdict_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* form = new QFormLayout;
  form->addRow("Data", data_);
  form->addRow("Inputs", inputs_);
  form->addRow("Outputs", outputs_);
  form->addRow("Model", model_);
  form->addRow("Segments", segments_);
  form->addRow("Gain window", window_);
  form->addRow(problems_);
  form->addRow(run_);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(verdict_);
  layout->addWidget(plot_, 1);
  plot_->hide();  // until a result arrives
  connect(data_, qOverload<int>(&QComboBox::currentIndexChanged), this, &DiagnosisPanel::take_roles);
  for (QLineEdit* e : {inputs_, outputs_}) connect(e, &QLineEdit::textChanged, this, &DiagnosisPanel::check);
  for (QSpinBox* b : {segments_, window_}) connect(b, qOverload<int>(&QSpinBox::valueChanged), this, &DiagnosisPanel::check);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(task()); });
  connect(project_, &QStandardItemModel::rowsInserted, this, &DiagnosisPanel::list_entries);
  connect(project_, &QStandardItemModel::rowsRemoved, this, &DiagnosisPanel::list_entries);
  connect(project_, &ProjectModel::entry_changed, this, &DiagnosisPanel::list_entries);
  list_entries();
}

// Data sets then simulations, and the project's models after "none"; the choices are kept where they exist.
void DiagnosisPanel::list_entries() {
  if (list_data_and_models(*project_, data_, model_, "none: fit one (N4SID)")) take_roles();
  check();
}

void DiagnosisPanel::take_roles() {
  show_default_roles(project_->entry(data_->currentData().toInt()), inputs_, outputs_);
  check();
}

DiagnosisTask DiagnosisPanel::task() const {
  const ProjectEntry* e = project_->entry(data_->currentData().toInt());
  require(e && e->record, "Data", "import a data set or run a simulation first");
  DiagnosisTask t;
  t.record = e->record;
  t.data_name = e->name.toStdString();
  t.inputs = signal_list(inputs_->text());
  t.outputs = signal_list(outputs_->text());
  if (const ProjectEntry* m = project_->entry(model_->currentData().toInt()); m && m->model) {
    t.model = m->model;
    t.model_name = m->name.toStdString();
  }
  t.options.run_test.segments = segments_->value();
  t.options.window = window_->value();
  return t;
}

// What can be told before a run: data, signals it has, an even segment count and enough samples for it and
// for the window; the engine checks the rest (NaN, constant signals, the model's sizes) and a refusal shows
// in the jobs panel.
void DiagnosisPanel::check() {
  const ProjectEntry* e = project_->entry(data_->currentData().toInt());
  const std::vector<std::string> in = signal_list(inputs_->text()), out = signal_list(outputs_->text());
  QString problem = signal_choice_problem(e, in, out);
  const long long samples = e && e->record ? e->record->samples() : 0;
  if (problem.isEmpty() && segments_->value() % 2 != 0) problem = "Segments: the run test needs an even number";
  if (problem.isEmpty() && samples / segments_->value() < 8)
    problem = QString("Segments: %1 samples give fewer than 8 per segment").arg(samples);
  if (problem.isEmpty() && window_->value() > 0 && (window_->value() < 8 || samples / window_->value() < 4))
    problem = QString("Gain window: %1 samples need windows of 8 to %2 samples").arg(samples).arg(samples / 4);
  show_problem(problems_, problem);
  mark_field(inputs_, problem.startsWith("Inputs"));
  mark_field(outputs_, problem.startsWith("Outputs"));
  mark_field(segments_, problem.startsWith("Segments"));
  mark_field(window_, problem.startsWith("Gain window"));
  run_->setEnabled(problem.isEmpty());
}

void DiagnosisPanel::show_result(const nlohmann::json& result) {
  const ident::DataDiagnosis d = ident::diagnosis_from_json(result, "diagnosis");
  plot_->set_diagnosis(d);
  plot_->show();
  verdict_->setText(widgets::DiagnosisPlot::verdict_text(d));
}

QString DiagnosisPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }
QString DiagnosisPanel::verdict_text() const { return verdict_->text(); }

}  // namespace ambstudio::gui
