#pragma once
// SimulationDialog: what a point-and-click user sets for one nonlinear simulation — system, duration,
// recorded rate, excitation spec, injection point and axis.
#include <QDialog>

class QComboBox;
class QDoubleSpinBox;
class QLineEdit;

namespace ambstudio::gui {

struct SimulationRequest {
  QString system = "sensed";
  double duration = 0.2;
  double rate_hz = 10000;
  QString excitation;  ///< DESIGN.md spec, empty = none
  int point = 1;
  QString axis = "y";
};

class SimulationDialog : public QDialog {
  Q_OBJECT
 public:
  explicit SimulationDialog(QWidget* parent = nullptr);
  SimulationRequest request() const;

 private:
  QComboBox *system_, *point_, *axis_;
  QDoubleSpinBox *duration_, *rate_;
  QLineEdit* excitation_;
};

}  // namespace ambstudio::gui
