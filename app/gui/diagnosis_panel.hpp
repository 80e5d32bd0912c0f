#pragma once
// DiagnosisPanel (Analysis → Is this data LTI?…): what `ambstudio-cli diagnose` is given — a data set of the
// project (an imported one or a simulation's record, as IdentifyPanel), its inputs and outputs, an optional
// model of the project for R² (3.7) and the gain measure (3.8) (none: one is fitted to the first half), and
// the run test's segments and the window of (3.9). Run hands the task to the window, which runs it as a job
// with progress and cancel; the last result's verdicts and plot (widgets::DiagnosisPlot) show below the form
// (reference section 3.1, engine/ident/data_diagnosis.hpp).
#include <QWidget>
#include <nlohmann/json.hpp>

#include "app/gui/analysis_tasks.hpp"

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace ambstudio::widgets {
class DiagnosisPlot;
}

namespace ambstudio::gui {

class ProjectModel;

class DiagnosisPanel : public QWidget {
  Q_OBJECT
 public:
  explicit DiagnosisPanel(ProjectModel* project, QWidget* parent = nullptr);

  /// The task of the form; InvalidInput naming the field when there is no data.
  DiagnosisTask task() const;
  void check();
  /// Shows a finished diagnosis (ident::diagnosis_to_json) under the form.
  void show_result(const nlohmann::json& result);

  QComboBox* data_box() const { return data_; }
  QComboBox* model_box() const { return model_; }
  QLineEdit* inputs_edit() const { return inputs_; }
  QLineEdit* outputs_edit() const { return outputs_; }
  QSpinBox* segments_box() const { return segments_; }
  QSpinBox* window_box() const { return window_; }
  QPushButton* run_button() const { return run_; }
  QString problems_text() const;
  QString verdict_text() const;
  widgets::DiagnosisPlot* plot() const { return plot_; }

 Q_SIGNALS:
  void run_requested(const DiagnosisTask& task);

 private:
  void list_entries();
  void take_roles();
  ProjectModel* project_;
  QComboBox *data_, *model_;
  QLineEdit *inputs_, *outputs_;
  QSpinBox *segments_, *window_;
  QLabel *problems_, *verdict_;
  QPushButton* run_;
  widgets::DiagnosisPlot* plot_;
};

}  // namespace ambstudio::gui
