#pragma once
// AmbChainPanel (Analysis → AMB subsystem chain…): what `ambstudio-cli identify-amb` is given — the system
// (a bundled name or a system file), the estimation experiment at point 2 (square orbit and multisine
// amplitudes, duration), the validation duration and the structures of the amplifier and DCM models. Run
// hands the task to the window, which runs the chain as a job (engine/pipeline, reference sections 3.4, 5.1)
// and adds the subsystem models, their closed loop and the three validation records to the project; with PID
// gains to vary, also the uncertain loop and its μ study (section 5.2); with a subsystem under dynamic
// uncertainty, its mismatch ETFEs against both fitters' weights, the weighted loop and its μ study (sections
// 4.4.2, 5.3, 5.4); on request, the position-information check of figure 3.15.
#include <QWidget>

#include "pipeline/subsystem_identification.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace ambstudio::gui {

struct AmbChainTask {
  std::string system = "self_sensing";
  std::string vary;  ///< PID gains varied on the identified loop ("K_D=±80%"; section 5.2); empty = none
  std::string dynamic;  ///< subsystem under additive dynamic uncertainty ("plant", "amplifier", "self_sensing"); empty = none
  bool position_check = false;  ///< also the position-information check of figure 3.15
  pipeline::AmbIdentificationOptions options;
};

class AmbChainPanel : public QWidget {
  Q_OBJECT
 public:
  explicit AmbChainPanel(QWidget* parent = nullptr);

  AmbChainTask task() const;
  void check();
  QComboBox* system_box() const { return system_; }
  QComboBox* dcm_inputs_box() const { return dcm_inputs_; }
  QLineEdit* vary_edit() const { return vary_; }
  QComboBox* dynamic_box() const { return dynamic_; }
  QCheckBox* position_check_box() const { return position_check_; }
  QDoubleSpinBox* duration_box() const { return duration_; }
  QDoubleSpinBox* validation_duration_box() const { return validation_duration_; }
  QDoubleSpinBox* selection_tolerance_box() const { return selection_tolerance_; }
  QPushButton* run_button() const { return run_; }
  QString problems_text() const;

 Q_SIGNALS:
  void run_requested(const AmbChainTask& task);

 private:
  QComboBox *system_, *amplifier_inputs_, *dcm_inputs_, *dynamic_;
  QDoubleSpinBox *square_, *multisine_, *duration_, *validation_duration_, *selection_tolerance_;
  QLineEdit* vary_;
  QCheckBox* position_check_;
  QLabel* problems_;
  QPushButton* run_;
};

}  // namespace ambstudio::gui
