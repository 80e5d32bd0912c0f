#include "app/gui/montecarlo_panel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>

#include "app/gui/form_problems.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"
#include "validate/parameter_variation.hpp"

namespace ambstudio::gui {

MonteCarloPanel::MonteCarloPanel(ProjectModel* project, QWidget* parent)
    : QWidget(parent), project_(project), form_(new QComboBox), model_(new QComboBox), system_(new QComboBox),
      blocks_(new QLineEdit("r1")), vary_(new QLineEdit("K_D=\u00b150%")), scale_(new QDoubleSpinBox),
      duration_(new QDoubleSpinBox), trials_(new QSpinBox), seed_(new QSpinBox), problems_(new_problem_label()),
      run_(new QPushButton("Run")) {
  form_->addItems({"LTI (model)", "Nonlinear (system)"});
  form_->setToolTip("LTI: probability of instability of F_u(M, \u0394); nonlinear: probability of delevitation in "
                    "the simulator");
  model_->setToolTip("M: its first inputs and outputs are the uncertainty channels (w = \u0394 z)");
  blocks_->setToolTip("Real blocks of \u0394 on M's first channels, e.g. r1,r2");
  scale_->setRange(1e-6, 1e6), scale_->setDecimals(4), scale_->setValue(1);
  scale_->setToolTip("Each \u03b4 drawn uniformly in [\u2212scale, scale]");
  system_->setToolTip("A project system, with its parameter edits");
  vary_->setToolTip("Parameters drawn uniformly in nominal\u00b7(1 \u00b1 P): KEY=\u00b1P%,\u2026 (K_P, K_I, K_D "
                    "name kp, ki, kd)");
  duration_->setRange(0.001, 1000), duration_->setDecimals(3), duration_->setValue(1), duration_->setSuffix(" s");
  duration_->setToolTip("Simulated time per trial");
  trials_->setRange(1, int(validate::kMaxTrials)), trials_->setValue(100);
  seed_->setRange(0, 2147483647), seed_->setValue(1);
  seed_->setToolTip("Trial i draws from a seed derived from (seed, i): the same seed gives the same study");
  run_->setToolTip("Run the study as a job: its progress shows the running estimate and its interval; cancel it in "
                   "the Jobs panel");
  auto* form = new QFormLayout(this);
  form->addRow("Form", form_);
  form->addRow("Model", model_);
  form->addRow("Blocks", blocks_);
  form->addRow("Scale", scale_);
  form->addRow("System", system_);
  form->addRow("Vary", vary_);
  form->addRow("Duration", duration_);
  form->addRow("Trials", trials_);
  form->addRow("Seed", seed_);
  form->addRow(problems_);
  form->addRow(run_);
  for (QLineEdit* e : {blocks_, vary_}) connect(e, &QLineEdit::textChanged, this, &MonteCarloPanel::check);
  for (QComboBox* c : {form_, model_, system_})
    connect(c, qOverload<int>(&QComboBox::currentIndexChanged), this, &MonteCarloPanel::check);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(task()); });
  connect(project_, &QStandardItemModel::rowsInserted, this, &MonteCarloPanel::list_entries);
  connect(project_, &QStandardItemModel::rowsRemoved, this, &MonteCarloPanel::list_entries);
  connect(project_, &ProjectModel::entry_changed, this, &MonteCarloPanel::list_entries);
  list_entries();
}

// The project's models and systems by name; the choices are kept where they still exist.
void MonteCarloPanel::list_entries() {
  for (auto [box, kind] : {std::pair{model_, EntryKind::Model}, std::pair{system_, EntryKind::System}}) {
    const int chosen = box->currentData().toInt();
    const QSignalBlocker block(box);
    box->clear();
    for (int id : project_->ids(kind)) {
      box->addItem(project_->entry(id)->name, id);
      if (id == chosen) box->setCurrentIndex(box->count() - 1);
    }
  }
  check();
}

MonteCarloTask MonteCarloPanel::task() const {
  MonteCarloTask t;
  t.lti = form_->currentIndex() == 0;
  t.trials = trials_->value();
  t.seed = std::uint64_t(seed_->value());
  if (t.lti) {
    const ProjectEntry* m = project_->entry(model_->currentData().toInt());
    require(m && m->model, "Model", "open or identify a model first");
    t.lti_study.model = *m->model;
    t.lti_study.model_file = (m->source.isEmpty() ? m->name : m->source).toStdString();
    try {
      t.lti_study.blocks = mu::BlockStructure::parse(blocks_->text().toStdString());
    } catch (const InvalidInput& e) {
      throw InvalidInput(std::string("Blocks: ") + e.what());
    }
    t.lti_study.scale = scale_->value();
  } else {
    const ProjectEntry* s = project_->entry(system_->currentData().toInt());
    require(s != nullptr, "System", "add a system to the project first");
    t.nonlinear.trial.system = s->source.toStdString();
    t.nonlinear.trial.overrides = s->overrides;
    t.nonlinear.trial.duration_s = duration_->value();
    t.nonlinear.trial.seed = t.seed;
    try {
      t.nonlinear.vary = validate::parse_variations(vary_->text().toStdString());
    } catch (const InvalidInput& e) {
      throw InvalidInput(std::string("Vary: ") + e.what());
    }
  }
  return t;
}

// What can be told before a run: LTI — a model, real blocks that fit its first channels; nonlinear — a
// system and variations that parse. The engine checks the rest and a refusal shows in the jobs panel.
void MonteCarloPanel::check() {
  const bool lti = form_->currentIndex() == 0;
  for (QWidget* w : std::initializer_list<QWidget*>{model_, blocks_, scale_}) w->setEnabled(lti);
  for (QWidget* w : std::initializer_list<QWidget*>{system_, vary_, duration_}) w->setEnabled(!lti);
  QString problem;
  try {
    const MonteCarloTask t = task();
    if (t.lti) {
      const mu::BlockStructure& b = t.lti_study.blocks;
      if (!b.all_real()) problem = "Blocks: the Monte Carlo draws real parameters; use real blocks rK only";
      else if (b.delta_outputs() > t.lti_study.model.num_inputs() || b.delta_inputs() > t.lti_study.model.num_outputs())
        problem = QString("Blocks: %1 close the first %2 inputs and %3 outputs of the model; it has %4 inputs and %5 outputs")
                      .arg(QString::fromStdString(b.text()))
                      .arg(b.delta_outputs())
                      .arg(b.delta_inputs())
                      .arg(t.lti_study.model.num_inputs())
                      .arg(t.lti_study.model.num_outputs());
    }
  } catch (const InvalidInput& e) {
    problem = QString::fromUtf8(e.what());
  }
  show_problem(problems_, problem);
  mark_field(blocks_, problem.startsWith("Blocks"));
  mark_field(vary_, problem.startsWith("Vary"));
  run_->setEnabled(problem.isEmpty());
}

QString MonteCarloPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

}  // namespace ambstudio::gui
