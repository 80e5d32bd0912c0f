#pragma once
// SimulationDialog: what a point-and-click user sets for one nonlinear simulation — system, duration,
// recorded rate, excitation spec, injection point and axis, seed, every effect switch of the system file
// (checked as the chosen system has it) and any other system keys as key=value overrides. It fills the
// engine's amb::SimulationRequest, the same type the CLI's simulate command fills, and checks it on OK:
// problems are listed in the dialog, which stays open.
#include <QDialog>
#include <map>
#include <string>

#include "amb/simulation_request.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace ambstudio::gui {

class SimulationDialog : public QDialog {
  Q_OBJECT
 public:
  explicit SimulationDialog(QWidget* parent = nullptr);
  /// The request as set. Throws InvalidInput for an item of the other keys without '='.
  amb::SimulationRequest request() const;
  /// The check box of switch `key` (for tests), or nullptr.
  QCheckBox* switch_box(const std::string& key) const;
  QComboBox* system_box() const { return system_; }
  QComboBox* point_box() const { return point_; }
  QComboBox* axis_box() const { return axis_; }
  QDoubleSpinBox* duration_box() const { return duration_; }
  QDoubleSpinBox* rate_box() const { return rate_; }
  QSpinBox* seed_box() const { return seed_; }
  QLineEdit* excitation_edit() const { return excitation_; }
  QLineEdit* other_keys_edit() const { return other_keys_; }
  /// The problems shown after OK (empty when there were none).
  QString problems_text() const;

  void accept() override;

 private:
  void show_switches_of_system();

  QComboBox *system_, *point_, *axis_;
  QDoubleSpinBox *duration_, *rate_;
  QSpinBox* seed_;
  QLineEdit *excitation_, *other_keys_;
  QLabel* problems_;
  std::map<std::string, QCheckBox*> switches_;
};

}  // namespace ambstudio::gui
