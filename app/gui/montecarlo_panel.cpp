#include "app/gui/montecarlo_panel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <utility>

#include "app/gui/form_problems.hpp"
#include "app/gui/job_runner.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "validate/parameter_variation.hpp"
#include "widgets/running_estimate_plot.hpp"

namespace ambstudio::gui {

void RunningEstimates::add(const validate::ProbabilityEstimate& e) {
  const std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(e);
}

std::vector<validate::ProbabilityEstimate> RunningEstimates::take() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(pending_, {});
}

namespace {

// The live plot takes the arrived estimates every 100 ms: at most 10 redraws a second however fast the
// trials run (a redraw of a few thousand points costs milliseconds; the engine reports about a hundred times
// a part).
constexpr int kLiveIntervalMs = 100;

}  // namespace

MonteCarloPanel::MonteCarloPanel(ProjectModel* project, QWidget* parent)
    : QWidget(parent), project_(project), form_(new QComboBox), model_(new QComboBox), system_(new QComboBox),
      blocks_(new QLineEdit("r1")), vary_(new QLineEdit("K_D=\u00b150%")), scale_(new QDoubleSpinBox),
      duration_(new QDoubleSpinBox), trials_(new QSpinBox), seed_(new QSpinBox), problems_(new_problem_label()),
      status_(new QLabel), run_(new QPushButton("Run")), cancel_(new QPushButton("Cancel")),
      progress_(new QProgressBar), live_(new widgets::RunningEstimatePlot(nullptr, QwtPlot::BottomLegend)),
      live_timer_(new QTimer(this)) {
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
  run_->setToolTip("Run the study as a job: the plot below shows the running estimate and its interval as "
                   "trials finish");
  cancel_->setToolTip("Stop the running study (at its next trial); the plot keeps the estimate where it stopped");
  cancel_->setEnabled(false);
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  progress_->setTextVisible(false);
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  live_->setMinimumSize(300, 260);
  live_timer_->setInterval(kLiveIntervalMs);
  connect(live_timer_, &QTimer::timeout, this, &MonteCarloPanel::take_estimates);
  auto* outer = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  outer->addLayout(form);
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
  auto* run_row = new QHBoxLayout;
  run_row->addWidget(run_);
  run_row->addWidget(cancel_);
  run_row->addWidget(progress_, 1);
  outer->addLayout(run_row);
  outer->addWidget(status_);
  outer->addWidget(live_, 1);
  for (QLineEdit* e : {blocks_, vary_}) connect(e, &QLineEdit::textChanged, this, &MonteCarloPanel::check);
  for (QComboBox* c : {form_, model_, system_})
    connect(c, qOverload<int>(&QComboBox::currentIndexChanged), this, &MonteCarloPanel::check);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(task()); });
  connect(cancel_, &QPushButton::clicked, this, [this] {
    if (runner_ && job_) runner_->cancel(job_);
  });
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
  run_->setEnabled(problem.isEmpty() && !job_);
}

QString MonteCarloPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

QString MonteCarloPanel::status_text() const { return status_->text(); }

void MonteCarloPanel::follow_job(JobRunner* runner, int id, const MonteCarloTask& task,
                                 std::shared_ptr<RunningEstimates> estimates) {
  if (runner != runner_) {  // once per runner: the slots below pick the followed job's signals
    if (runner_) disconnect(runner_.data(), nullptr, this, nullptr);
    runner_ = runner;
    connect(runner, &JobRunner::progress, this, [this](int job, double f, const QString&) { job_progress(job, f); });
    connect(runner, &JobRunner::finished, this, [this](int job, const QString&) { job_ended(job, {}); });
    connect(runner, &JobRunner::cancelled, this, [this](int job) { job_ended(job, "Cancelled"); });
    connect(runner, &JobRunner::failed, this, [this](int job, const QString& e) { job_ended(job, "Failed: " + e); });
  }
  job_ = id;
  job_trials_ = std::uint64_t(task.trials);
  job_lti_ = task.lti;
  estimates_ = std::move(estimates);
  live_->start(task.lti ? validate::StudyForm::Lti : validate::StudyForm::Nonlinear, job_trials_);
  progress_->setValue(0);
  cancel_->setEnabled(true);
  status_->setText(QString("Running: 0 of %1 trials").arg(job_trials_));
  live_timer_->start();
  check();
}

// The estimates arrived since the last look go to the plot in one redraw; the status line follows the last.
void MonteCarloPanel::take_estimates() {
  if (!estimates_) return;
  const std::vector<validate::ProbabilityEstimate> arrived = estimates_->take();
  if (arrived.empty()) return;
  live_->append(arrived);
  status_->setText(estimate_status("Running"));
}

// "State: n of N trials, k unstable" over "p = 0.3, 95 % [0.067, 0.65]" for the plot's last estimate (two
// lines: a narrow dock would break the interval apart).
QString MonteCarloPanel::estimate_status(const QString& state) const {
  const auto& all = live_->estimates();
  if (all.empty()) return QString("%1: 0 of %2 trials").arg(state).arg(job_trials_);
  const validate::ProbabilityEstimate& e = all.back();
  return QString("%1: %2 of %3 trials, %4 %5\np = %6, 95 % [%7, %8]")
      .arg(state)
      .arg(e.trials)
      .arg(job_trials_)
      .arg(e.unstable)
      .arg(job_lti_ ? "unstable" : "delevitated")
      .arg(QString::fromStdString(format_number(e.p, 3)), QString::fromStdString(format_number(e.ci95.lower, 3)),
           QString::fromStdString(format_number(e.ci95.upper, 3)));
}

void MonteCarloPanel::job_progress(int id, double fraction) {
  if (id == job_) progress_->setValue(int(1000 * std::clamp(fraction, 0.0, 1.0)));
}

// How the job ended (`how` empty: finished). Its last estimates were added before it ended, on its thread, so
// the take here has them all: the plot ends at the study's value, or at the last estimate before a stop.
void MonteCarloPanel::job_ended(int id, const QString& how) {
  if (id != job_) return;
  live_timer_->stop();
  take_estimates();
  if (how.isEmpty()) {
    progress_->setValue(1000);
    status_->setText(estimate_status("Finished"));
  } else {
    live_->mark_stop(how.section(':', 0, 0).toLower());
    status_->setText(how.startsWith("Failed") ? how : estimate_status(how));
  }
  job_ = 0;
  estimates_.reset();
  cancel_->setEnabled(false);
  check();
}

}  // namespace ambstudio::gui
