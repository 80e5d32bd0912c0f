#pragma once
// DiscrepancyPanel (Analysis → Residual → effect…): what `ambstudio-cli discrepancy` is given — a data set of
// the project (an imported one or a simulation's record), its inputs and outputs, a model of the project (or
// none: a linear model is fitted on the estimation part), the split (a share, or sample ranges), the effects
// of the library to consider and how many may be added. Run hands the task to the window, which runs it as a
// job (engine/discrepancy, app/common/discrepancy_task.hpp); the dock shows the job's progress with a Cancel
// button and then the result: the errors before and after, the effects found, every hypothesis of every
// round with its evidence and verdict, and the residual spectrum, correlations and validation traces.
// "Accept or reject each" works through the library: rejecting an effect found unticks it and runs again
// without it. The augmented model's linear part (reports::linear_part) can join Models, and the report can be
// exported as a self-contained HTML page.
// The model may also be a simulator system of the project (the bundled ones are there from the start): then
// the simulator variant runs (pipeline::simulator_discrepancy; the record a simulation's, its two excitation
// channels the inputs, at the injection point chosen), the library lists the simulator's effect keys, and the
// result shows the errors, the hypotheses and the effects (no figures, linear part or page: it has no LTI core).
#include <QWidget>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/common/discrepancy_task.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QTableWidget;
class QTreeWidget;

namespace ambstudio::widgets {
class PlotView;
}

namespace ambstudio::gui {

class ProjectModel;

class DiscrepancyPanel : public QWidget {
  Q_OBJECT
 public:
  explicit DiscrepancyPanel(ProjectModel* project, QWidget* parent = nullptr);

  /// The task of the form; InvalidInput naming the field when there is no data or a range does not read.
  reports::DiscrepancyTask task() const;
  void check();
  /// Shows a finished report (format ambstudio.discrepancy/1) under the form. Throws InvalidInput.
  void show_result(const nlohmann::json& report);
  /// The window tells which job runs the form's task, how far it is and how it ended (`how`: failed or
  /// cancelled with the reason; empty for a success, which has shown its result through show_result).
  void job_started(int id);
  void job_progress(int id, double fraction, const QString& message);
  void job_ended(int id, const QString& how);
  int job() const { return job_; }

  /// Writes the last result as an HTML page (reports::discrepancy_html), atomically. Throws InvalidInput
  /// (no result yet, an unwritable path).
  void export_report(const std::string& path) const;
  /// Unticks the effect found in row `row` of the effects table and asks for a run without it.
  void reject_effect(int row);
  /// The names of the effects found by the last result, in order.
  std::vector<std::string> found_effects() const;
  /// The effects ticked in the library list.
  std::vector<std::string> chosen_effects() const;

  QComboBox* data_box() const { return data_; }
  QComboBox* model_box() const { return model_; }
  QLineEdit* inputs_edit() const { return inputs_; }
  QLineEdit* outputs_edit() const { return outputs_; }
  QDoubleSpinBox* fraction_box() const { return fraction_; }
  QLineEdit* estimate_edit() const { return estimate_; }
  QLineEdit* validate_edit() const { return validate_; }
  QListWidget* effects_list() const { return effects_; }
  QSpinBox* max_effects_box() const { return max_effects_; }
  QSpinBox* point_box() const { return point_; }
  QCheckBox* initial_state_box() const { return initial_state_; }
  /// True when the chosen model is a simulator system.
  bool system_chosen() const;
  QPushButton* run_button() const { return run_; }
  QPushButton* cancel_button() const { return cancel_; }
  QPushButton* reject_button() const { return reject_; }
  QPushButton* add_model_button() const { return add_model_; }
  QPushButton* export_button() const { return export_; }
  QTreeWidget* hypotheses_tree() const { return hypotheses_; }
  QTableWidget* effects_table() const { return found_; }
  QTabWidget* result_tabs() const { return tabs_; }
  QProgressBar* progress_bar() const { return progress_; }
  QString problems_text() const;
  QString errors_text() const;
  QString status_text() const;
  const nlohmann::json& result() const { return result_; }

 Q_SIGNALS:
  void run_requested(const reports::DiscrepancyTask& task);
  void cancel_requested(int job);
  /// The linear part of the last result's augmented model, to join Models under `name`.
  void model_requested(std::shared_ptr<const lti::StateSpace> model, const QString& name);

 private:
  void list_entries();
  void take_roles();
  void model_changed();
  void show_simulator_result(const nlohmann::json& report);
  void add_linear_part();
  void export_dialog();
  ProjectModel* project_;
  QComboBox *data_, *model_;
  QLineEdit *inputs_, *outputs_, *estimate_, *validate_;
  QDoubleSpinBox* fraction_;
  QSpinBox *order_, *max_effects_, *point_;
  QCheckBox* initial_state_;
  bool listing_simulator_effects_ = false;
  QListWidget* effects_;
  QLabel *problems_, *status_, *errors_;
  QPushButton *run_, *cancel_, *reject_, *add_model_, *export_;
  QProgressBar* progress_;
  QTreeWidget* hypotheses_;
  QTableWidget* found_;
  QTabWidget* tabs_;
  std::vector<widgets::PlotView*> plots_;
  nlohmann::json result_;
  int job_ = 0;
};

}  // namespace ambstudio::gui
