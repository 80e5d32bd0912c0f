#pragma once
// MonteCarloPanel (Analysis → Monte Carlo…): what `ambstudio-cli montecarlo` is given, in either form — LTI: a
// project model M whose first channels are the uncertainty channels, its real blocks and the scale of the
// drawn δ; nonlinear: a project system (with its parameter edits), the parameters varied ("K_D=±50%", the
// --vary text) and the simulated time per trial; and the trials and the seed. Checked as the user types (the
// blocks against the model, the variations with validate::parse_variations); Run hands the task to the
// window, which runs the study as a job whose progress carries the running estimate and its interval
// (engine/validate, reference section 4.5 and table 5.1).
#include <QWidget>

#include "app/gui/analysis_tasks.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace ambstudio::gui {

class ProjectModel;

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
  QString problems_text() const;

 Q_SIGNALS:
  void run_requested(const MonteCarloTask& task);

 private:
  void list_entries();
  ProjectModel* project_;
  QComboBox *form_, *model_, *system_;
  QLineEdit *blocks_, *vary_;
  QDoubleSpinBox *scale_, *duration_;
  QSpinBox *trials_, *seed_;
  QLabel* problems_;
  QPushButton* run_;
};

}  // namespace ambstudio::gui
