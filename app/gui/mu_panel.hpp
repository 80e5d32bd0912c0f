#pragma once
// MuPanel (Analysis → μ analysis…): what `ambstudio-cli mu` is given — the bundled study of appendix C, or an
// N11 system (a project model, or a model file) with its block structure, optionally a generalized plant
// closed with a controller (a project model) on its last channels; the grid (log-spaced points, the lowest and
// highest frequency), whether to refine between grid points and the complex dithering of the real blocks
// (`mu --dither`, section 5.2.1). The blocks are checked against the model as
// the user types (mu::BlockStructure::parse and require_fits); Run hands the task to the window, which runs
// the sweep as a job (engine/mu, reference appendix C and chapter 5).
#include <QWidget>

#include "app/gui/analysis_tasks.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace ambstudio::gui {

class ProjectModel;

class MuPanel : public QWidget {
  Q_OBJECT
 public:
  explicit MuPanel(ProjectModel* project, QWidget* parent = nullptr);

  /// The task as set; InvalidInput naming the field for one that cannot be formed (a model file that does
  /// not read, a frequency that is not a number).
  MuTask task() const;
  void check();
  /// "Appendix C study", "Model file", then the project's models.
  QComboBox* source_box() const { return source_; }
  QLineEdit* file_edit() const { return file_; }
  QLineEdit* blocks_edit() const { return blocks_; }
  QComboBox* controller_box() const { return controller_; }
  QSpinBox* grid_box() const { return grid_; }
  QLineEdit* fmin_edit() const { return fmin_; }
  QLineEdit* fmax_edit() const { return fmax_; }
  QCheckBox* refine_box() const { return refine_; }
  QDoubleSpinBox* dither_box() const { return dither_; }
  QPushButton* run_button() const { return run_; }
  QString problems_text() const;

 Q_SIGNALS:
  void run_requested(const MuTask& task);

 private:
  void list_models();
  ProjectModel* project_;
  QComboBox *source_, *controller_;
  QLineEdit *file_, *blocks_, *fmin_, *fmax_;
  QPushButton* browse_;
  QSpinBox* grid_;
  QCheckBox* refine_;
  QDoubleSpinBox* dither_;
  QLabel* problems_;
  QPushButton* run_;
};

}  // namespace ambstudio::gui
