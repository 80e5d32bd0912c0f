#pragma once
// SimulationDialog: what a point-and-click user sets for one nonlinear simulation — system, duration,
// recorded rate, excitation spec, injection point and axis, every effect switch of the system file
// (checked as the chosen system has it) and any other system keys as key=value overrides.
#include <QDialog>
#include <map>
#include <string>

class QCheckBox;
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
  std::map<std::string, bool> switches;  ///< effect switches to set (key → on)
  QString other_keys;                    ///< "key=value, key=value" overrides, as --set; empty = none
  /// The overrides for amb::load_system. Throws InvalidInput for an item of other_keys without '='.
  std::map<std::string, std::string> overrides() const;
};

class SimulationDialog : public QDialog {
  Q_OBJECT
 public:
  explicit SimulationDialog(QWidget* parent = nullptr);
  SimulationRequest request() const;
  /// The check box of switch `key` (for tests), or nullptr.
  QCheckBox* switch_box(const std::string& key) const;
  QComboBox* system_box() const { return system_; }

 private:
  void show_switches_of_system();

  QComboBox *system_, *point_, *axis_;
  QDoubleSpinBox *duration_, *rate_;
  QLineEdit *excitation_, *other_keys_;
  std::map<std::string, QCheckBox*> switches_;
};

}  // namespace ambstudio::gui
