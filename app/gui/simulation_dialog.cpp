#include "app/gui/simulation_dialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QSpinBox>
#include <limits>

#include "amb/system_parameters.hpp"
#include "core/errors.hpp"

namespace ambstudio::gui {

SimulationDialog::SimulationDialog(QWidget* parent)
    : QDialog(parent), system_(new QComboBox), point_(new QComboBox), axis_(new QComboBox),
      duration_(new QDoubleSpinBox), rate_(new QDoubleSpinBox), seed_(new QSpinBox), excitation_(new QLineEdit),
      other_keys_(new QLineEdit), problems_(new QLabel) {
  setWindowTitle("Simulate AMB");
  const amb::SimulationRequest defaults;
  for (const auto& name : amb::bundled_system_names()) system_->addItem(QString::fromStdString(name));
  system_->setCurrentText(QString::fromStdString(defaults.system));
  point_->addItems({"1 reference", "2 controller output", "3 output"});
  axis_->addItems({"y", "x", "xy"});
  duration_->setRange(0.001, 100), duration_->setDecimals(3), duration_->setValue(0.2), duration_->setSuffix(" s");
  rate_->setRange(1000, 1e6), rate_->setDecimals(0), rate_->setValue(defaults.rate_hz), rate_->setSuffix(" Hz");
  seed_->setRange(0, std::numeric_limits<int>::max()), seed_->setValue(static_cast<int>(defaults.seed));
  seed_->setToolTip("Seed of the sensor noise and of random excitations without a seed of their own");
  problems_->setWordWrap(true);
  problems_->setStyleSheet("color: #b00020");
  problems_->hide();
  excitation_->setPlaceholderText("e.g. sweep:amplitude=50e-6,f0=5,f1=300");
  other_keys_->setPlaceholderText("e.g. amplifier_current_limit=4, sensor_noise=1e-7");
  // One check box per switch of the system file, with its description as tool tip.
  auto* effects = new QGroupBox("Effects");
  auto* grid = new QGridLayout(effects);
  int n = 0;
  for (const auto& info : amb::parameter_catalogue()) {
    if (!info.is_switch) continue;
    auto* box = new QCheckBox(QString::fromStdString(info.key));
    box->setToolTip(QString::fromStdString(info.description));
    grid->addWidget(box, n / 2, n % 2);
    switches_[info.key] = box;
    ++n;
  }
  auto* form = new QFormLayout(this);
  form->addRow("System", system_);
  form->addRow("Duration", duration_);
  form->addRow("Recorded rate", rate_);
  form->addRow("Excitation", excitation_);
  form->addRow("Injection point", point_);
  form->addRow("Axis", axis_);
  form->addRow("Seed", seed_);
  form->addRow(effects);
  form->addRow("Other keys", other_keys_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(problems_);
  form->addRow(buttons);
  connect(system_, &QComboBox::currentTextChanged, this, [this] { show_switches_of_system(); });
  show_switches_of_system();
}

void SimulationDialog::show_switches_of_system() {
  const amb::SystemParameters p = amb::load_system(system_->currentText().toStdString());
  for (auto& [key, box] : switches_) box->setChecked(amb::switch_value(p, key));
}

QCheckBox* SimulationDialog::switch_box(const std::string& key) const {
  const auto it = switches_.find(key);
  return it == switches_.end() ? nullptr : it->second;
}

amb::SimulationRequest SimulationDialog::request() const {
  amb::SimulationRequest r;
  r.system = system_->currentText().toStdString();
  r.duration_s = duration_->value();
  r.rate_hz = rate_->value();
  r.excitation = excitation_->text().trimmed().toStdString();
  r.point = point_->currentIndex() + 1;
  r.axis = axis_->currentText().toStdString();
  r.seed = static_cast<std::uint64_t>(seed_->value());
  r.record_in_memory = true;  // the window plots the whole record
  for (const auto& [key, box] : switches_) r.overrides[key] = box->isChecked() ? "true" : "false";
  for (const QString& item : other_keys_->text().split(',', Qt::SkipEmptyParts)) {
    const auto [key, value] = amb::parse_override(item.trimmed().toStdString());
    r.overrides[key] = value;
  }
  return r;
}

QString SimulationDialog::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

// OK runs only a request that can run; otherwise the problems are shown here, in the dialog.
void SimulationDialog::accept() {
  std::string error;
  try {
    request().is_valid(&error);
  } catch (const InvalidInput& e) {
    error = e.what();
  }
  problems_->setText(QString::fromStdString(error));
  problems_->setVisible(!error.empty());
  if (error.empty()) QDialog::accept();
}

}  // namespace ambstudio::gui
