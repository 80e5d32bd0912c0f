#include "app/gui/identify_amb_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>

#include "amb/system_parameters.hpp"
#include "app/gui/form_problems.hpp"
#include "pipeline/controller_uncertainty.hpp"
#include "validate/parameter_variation.hpp"

namespace ambstudio::gui {
namespace {

QDoubleSpinBox* spin(double lo, double hi, double value, const QString& suffix, int decimals, const QString& tip) {
  auto* s = new QDoubleSpinBox;
  s->setRange(lo, hi), s->setDecimals(decimals), s->setValue(value), s->setSuffix(suffix), s->setToolTip(tip);
  return s;
}

}  // namespace

AmbChainPanel::AmbChainPanel(QWidget* parent)
    : QWidget(parent), system_(new QComboBox), amplifier_inputs_(new QComboBox), dcm_inputs_(new QComboBox),
      dynamic_(new QComboBox), vary_(new QLineEdit), position_check_(new QCheckBox("Position-information check (figure 3.15)")), problems_(new_problem_label()), run_(new QPushButton("Run")) {
  const pipeline::AmbIdentificationOptions d;
  system_->setEditable(true);
  for (const auto& name : amb::bundled_system_names()) system_->addItem(QString::fromStdString(name));
  system_->setCurrentText("self_sensing");
  system_->setToolTip("A bundled system or the path of a system file; its controller must be the PID");
  square_ = spin(0.001, 100, d.square_amplitude_a, " A", 3, "Square orbit at point 2 (the controller output), section 5.1.1");
  multisine_ = spin(0, 100, d.multisine_amplitude_a, " A", 3, "Random-phase multisine, 5–46 Hz, added on x and y (0 = none)");
  duration_ = spin(0.05, 100, d.estimation_duration_s, " s", 2, "The estimation experiment");
  validation_duration_ = spin(0.05, 100, d.validation_duration_s, " s", 2, "Each of the three validation experiments");
  selection_tolerance_ = spin(0, 100, d.selection_tolerance_percent, " %", 4,
                              "Candidate combinations whose estimation R² lies within this many points of the best count as "
                              "tied; the one with the fewest states is kept (0: the highest R²)");
  amplifier_inputs_->addItems({"u_x, u_y, x, y", "u_x, u_y"});
  amplifier_inputs_->setToolTip("Self-sensing: the amplifier model's implicit position inputs (section 3.4)");
  dcm_inputs_->addItems({"i1, y", "i1"});
  dcm_inputs_->setToolTip("Self-sensing: the DCM model reads i1 and the position (simulation focus), or i1 alone as in the "
                          "reference (prediction focus; it learns an unstable copy of the plant)");
  vary_->setPlaceholderText("e.g. K_D=±80% (optional)");
  vary_->setToolTip("PID gains varied on the identified loop (section 5.2): μ, margin and exact margin, and the uncertain loop "
                    "for the Monte Carlo dock");
  dynamic_->addItems({"none", "plant", "amplifier", "self_sensing"});
  dynamic_->setToolTip("Additive dynamic uncertainty in one subsystem (sections 4.4.2, 5.3, 5.4): a 100 µm, 5–26 Hz multisine on "
                       "each axis, the mismatch ETFE of every channel against both fitters' weights, the weighted loop and its μ "
                       "with the weight scale factor");
  position_check_->setToolTip("An amplifier model identified at 250 kHz: its and the simulator's coil currents demodulated at the "
                              "switching frequency and regressed on the position along each coil's axis (section 3.4)");
  run_->setToolTip("Run the chain as a job: the models, their closed loop and the validation records join the project");
  auto* form = new QFormLayout(this);
  form->addRow("System", system_);
  form->addRow("Square orbit", square_);
  form->addRow("Multisine", multisine_);
  form->addRow("Estimation", duration_);
  form->addRow("Validation", validation_duration_);
  form->addRow("R² tie within", selection_tolerance_);
  form->addRow("Amplifier inputs", amplifier_inputs_);
  form->addRow("DCM inputs", dcm_inputs_);
  form->addRow("Vary", vary_);
  form->addRow("Dynamic uncertainty", dynamic_);
  form->addRow(position_check_);
  form->addRow(problems_);
  form->addRow(run_);
  connect(system_, &QComboBox::currentTextChanged, this, &AmbChainPanel::check);
  connect(vary_, &QLineEdit::textChanged, this, &AmbChainPanel::check);
  connect(dynamic_, &QComboBox::currentTextChanged, this, &AmbChainPanel::check);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(task()); });
  check();
}

AmbChainTask AmbChainPanel::task() const {
  AmbChainTask t;
  t.system = system_->currentText().trimmed().toStdString();
  t.vary = vary_->text().trimmed().toStdString();
  if (dynamic_->currentIndex() > 0) t.dynamic = dynamic_->currentText().toStdString();
  t.position_check = position_check_->isChecked();
  pipeline::AmbIdentificationOptions& o = t.options;
  o.square_amplitude_a = square_->value();
  o.multisine_amplitude_a = multisine_->value();
  o.estimation_duration_s = duration_->value();
  o.validation_duration_s = validation_duration_->value();
  o.selection_tolerance_percent = selection_tolerance_->value();
  o.amplifier_position_inputs = amplifier_inputs_->currentIndex() == 0;
  o.self_sensing_position_input = dcm_inputs_->currentIndex() == 0;
  if (!o.self_sensing_position_input) o.self_sensing.focus = ident::PemFocus::Prediction;  // section 5.1.2
  return t;
}

// The system must load and use the PID, a sensed bearing has no amplifier or DCM model to make uncertain, and
// the varied gains must be its gains; the spin boxes hold only valid values.
void AmbChainPanel::check() {
  QString problem;
  QWidget* field = system_;
  try {
    const AmbChainTask t = task();
    const amb::SystemParameters p = amb::load_system(t.system);
    if (p.controller != "pid") problem = "System: the chain closes the loop with the PID; this system uses " + QString::fromStdString(p.controller);
    else if (!p.dcm_self_sensing && !t.dynamic.empty() && t.dynamic != "plant") {
      field = dynamic_;
      problem = "Dynamic uncertainty: a sensed bearing's chain has one model, the plant (its amplifiers included)";
    } else if (!t.vary.empty()) {
      field = vary_;
      try {
        pipeline::check_pid_variations(validate::parse_variations(t.vary), pipeline::PidGains::of(p));
      } catch (const std::exception& e) {
        problem = "Vary: " + QString::fromUtf8(e.what());
      }
    }
  } catch (const std::exception& e) {
    problem = "System: " + QString::fromUtf8(e.what());
  }
  show_problem(problems_, problem);
  mark_field(system_, !problem.isEmpty() && field == system_);
  mark_field(vary_, !problem.isEmpty() && field == vary_);
  mark_field(dynamic_, !problem.isEmpty() && field == dynamic_);
  run_->setEnabled(problem.isEmpty());
}

QString AmbChainPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

}  // namespace ambstudio::gui
