#pragma once
// IdentifyPanel (Analysis → Identification…): what `ambstudio-cli identify` is given — a data set of the
// project (an imported one, or a simulation's record), its inputs and outputs (the data set's roles by
// default), the method (N4SID, MOESP, PEM, ARX), the order (0: proposed from the singular values), PEM's focus
// and the estimation share of the record (the rest validates). Checked as the user types; Run hands the
// engine's request to the window, which runs it as a job (engine/ident, reference sections 3.3–3.7).
#include <QWidget>
#include <string>
#include <vector>

#include "ident/identify.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace ambstudio::gui {

class ProjectModel;

/// An identification as the GUI asks for it: the engine's request and the data it runs on.
struct IdentificationTask {
  int data_id = 0;  ///< a DataSet or Simulation entry with a record
  std::vector<std::string> inputs, outputs;
  double estimation_fraction = 0.7;
  ident::IdentificationRequest request;
};

class IdentifyPanel : public QWidget {
  Q_OBJECT
 public:
  explicit IdentifyPanel(ProjectModel* project, QWidget* parent = nullptr);

  IdentificationTask task() const;
  void check();
  QComboBox* data_box() const { return data_; }
  QLineEdit* inputs_edit() const { return inputs_; }
  QLineEdit* outputs_edit() const { return outputs_; }
  QComboBox* method_box() const { return method_; }
  QSpinBox* order_box() const { return order_; }
  QPushButton* run_button() const { return run_; }
  QString problems_text() const;

 Q_SIGNALS:
  void run_requested(const IdentificationTask& task);

 private:
  void list_data();
  void take_roles();
  ProjectModel* project_;
  QComboBox *data_, *method_, *focus_;
  QLineEdit *inputs_, *outputs_;
  QSpinBox* order_;
  QDoubleSpinBox* fraction_;
  QLabel* problems_;
  QPushButton* run_;
};

/// The names in a comma-separated list, trimmed, empty items dropped.
std::vector<std::string> signal_list(const QString& text);

}  // namespace ambstudio::gui
