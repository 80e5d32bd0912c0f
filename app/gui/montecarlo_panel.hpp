#pragma once
// MonteCarloPanel (Analysis → Monte Carlo…): what `ambstudio-cli montecarlo` is given, in either form — LTI: a
// project model M whose first channels are the uncertainty channels, its real blocks and the scale of the
// drawn δ; nonlinear: a project system (with its parameter edits), the parameters varied ("K_D=±50%", the
// --vary text) and the simulated time per trial; and the trials and the seed. Checked as the user types (the
// blocks against the model, the variations with validate::parse_variations); Run hands the task to the
// window, which runs the study as a job whose progress carries the running estimate and its interval
// (engine/validate, reference section 4.5 and table 5.1). The dock follows that job: a progress bar, its
// Cancel, the running estimate as text and as a live plot (widgets::RunningEstimatePlot: p̂ over the trials
// done with its 95 % Clopper–Pearson band, redrawn at most 10 times a second), which ends at the study's
// value, or, cancelled or failed, at the last estimate with a line saying where it stopped.
#include <QPointer>
#include <QWidget>
#include <memory>
#include <mutex>
#include <vector>

#include "app/gui/analysis_tasks.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;

namespace ambstudio::widgets {
class RunningEstimatePlot;
}

namespace ambstudio::gui {

class JobRunner;
class ProjectModel;

/// Where a Monte Carlo job's running estimates wait for its dock: added on the job's thread, taken on the GUI
/// thread. A mailbox rather than a queued call per estimate: a fast study posts no event per estimate, the
/// dock takes them at its own pace, and a job outliving the dock touches no widget.
class RunningEstimates {
 public:
  void add(const validate::ProbabilityEstimate& e);
  /// Those added since the last take, in order.
  std::vector<validate::ProbabilityEstimate> take();

 private:
  std::mutex mutex_;
  std::vector<validate::ProbabilityEstimate> pending_;
};

class MonteCarloPanel : public QWidget {
  Q_OBJECT
 public:
  explicit MonteCarloPanel(ProjectModel* project, QWidget* parent = nullptr);

  /// The task as set; InvalidInput naming the field for blocks or variations that do not parse.
  MonteCarloTask task() const;
  void check();
  /// "LTI (model)" or "Nonlinear (system)".
  QComboBox* form_box() const { return form_; }
  QComboBox* model_box() const { return model_; }
  QLineEdit* blocks_edit() const { return blocks_; }
  QDoubleSpinBox* scale_box() const { return scale_; }
  QComboBox* system_box() const { return system_; }
  QLineEdit* vary_edit() const { return vary_; }
  QDoubleSpinBox* duration_box() const { return duration_; }
  QSpinBox* trials_box() const { return trials_; }
  QSpinBox* seed_box() const { return seed_; }
  QPushButton* run_button() const { return run_; }
  QPushButton* cancel_button() const { return cancel_; }
  QProgressBar* progress_bar() const { return progress_; }
  widgets::RunningEstimatePlot* live_plot() const { return live_; }
  QString problems_text() const;
  /// "Running: 1200 of 4000 trials, 363 unstable\np = 0.303, 95 % [0.277, 0.329]", then the same with
  /// "Finished" or "Cancelled", or "Failed: why".
  QString status_text() const;

  /// The window tells the dock which job of `runner` runs its task and where that job's running estimates
  /// (the whole study's, gui::run_montecarlo's `running`) arrive; the dock follows it until it ends: the
  /// progress bar, Cancel (the runner's cancel of that job), the status line and the live plot.
  void follow_job(JobRunner* runner, int id, const MonteCarloTask& task, std::shared_ptr<RunningEstimates> estimates);
  /// The job followed, 0 when none runs (Run is disabled while one does).
  int job() const { return job_; }

 Q_SIGNALS:
  void run_requested(const MonteCarloTask& task);

 private:
  void list_entries();
  void take_estimates();
  void job_progress(int id, double fraction);
  void job_ended(int id, const QString& how);
  QString estimate_status(const QString& state) const;
  ProjectModel* project_;
  QComboBox *form_, *model_, *system_;
  QLineEdit *blocks_, *vary_;
  QDoubleSpinBox *scale_, *duration_;
  QSpinBox *trials_, *seed_;
  QLabel *problems_, *status_;
  QPushButton *run_, *cancel_;
  QProgressBar* progress_;
  widgets::RunningEstimatePlot* live_;
  QTimer* live_timer_;
  QPointer<JobRunner> runner_;  ///< the window's, which outlives the dock; guarded all the same
  int job_ = 0;
  std::uint64_t job_trials_ = 0;
  bool job_lti_ = true;
  std::shared_ptr<RunningEstimates> estimates_;
};

}  // namespace ambstudio::gui
