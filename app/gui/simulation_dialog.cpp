#include "app/gui/simulation_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLineEdit>

namespace ambstudio::gui {

SimulationDialog::SimulationDialog(QWidget* parent)
    : QDialog(parent), system_(new QComboBox), point_(new QComboBox), axis_(new QComboBox),
      duration_(new QDoubleSpinBox), rate_(new QDoubleSpinBox), excitation_(new QLineEdit) {
  setWindowTitle("Simulate AMB");
  system_->addItems({"sensed", "self_sensing"});
  point_->addItems({"1 reference", "2 controller output", "3 output"});
  axis_->addItems({"y", "x", "xy"});
  duration_->setRange(0.001, 100), duration_->setDecimals(3), duration_->setValue(0.2), duration_->setSuffix(" s");
  rate_->setRange(1000, 1e6), rate_->setDecimals(0), rate_->setValue(10000), rate_->setSuffix(" Hz");
  excitation_->setPlaceholderText("e.g. sweep:amplitude=50e-6,f0=5,f1=300");
  auto* form = new QFormLayout(this);
  form->addRow("System", system_);
  form->addRow("Duration", duration_);
  form->addRow("Recorded rate", rate_);
  form->addRow("Excitation", excitation_);
  form->addRow("Injection point", point_);
  form->addRow("Axis", axis_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
}

SimulationRequest SimulationDialog::request() const {
  return {system_->currentText(), duration_->value(), rate_->value(), excitation_->text().trimmed(),
          point_->currentIndex() + 1, axis_->currentText()};
}

}  // namespace ambstudio::gui
