#include "app/gui/weights_panel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>

#include "app/gui/form_problems.hpp"

namespace ambstudio::gui {

WeightsPanel::WeightsPanel(QWidget* parent)
    : QWidget(parent), etfe_(new QLineEdit), browse_(new QPushButton("\u2026")), method_(new QComboBox),
      tolerance_(new QDoubleSpinBox), peaks_(new QSpinBox), max_order_(new QSpinBox), problems_(new_problem_label()),
      run_(new QPushButton("Run")), retune_(new QTimer(this)) {
  const uncertainty::WeightFitOptions defaults;
  etfe_->setPlaceholderText("ETFE file (.csv or .mat)");
  etfe_->setToolTip("Columns frequency_hz and magnitude (linear), or frequency_hz, re and im");
  method_->addItems({"both", "lowest-order", "thesis"});
  method_->setToolTip("lowest-order: the fewest poles within the tolerance; thesis: section 4.4.3's Bode-asymptote "
                      "algorithm; both: the two weights against each other");
  tolerance_->setRange(0.1, 40), tolerance_->setDecimals(2), tolerance_->setSingleStep(0.5);
  tolerance_->setValue(defaults.tol_db), tolerance_->setSuffix(" dB");
  tolerance_->setToolTip("thesis: the ± thresholds of step 3(c); lowest-order: the largest over-bound above the upper "
                         "envelope. Changing it re-fits the last result");
  peaks_->setRange(1, 1000), peaks_->setValue(defaults.peaks);
  peaks_->setToolTip("Log-spaced intervals of the peak envelope (the reference's twelve)");
  max_order_->setRange(1, 20), max_order_->setValue(defaults.max_order);
  max_order_->setToolTip("lowest-order: the most poles tried");
  run_->setToolTip("Fit as a job: the ETFE, its peak curve and the weights open in a view");
  retune_->setSingleShot(true);
  retune_->setInterval(250);
  auto* file = new QHBoxLayout;
  file->addWidget(etfe_, 1);
  file->addWidget(browse_);
  auto* form = new QFormLayout(this);
  form->addRow("ETFE", file);
  form->addRow("Method", method_);
  form->addRow("Tolerance", tolerance_);
  form->addRow("Peak intervals", peaks_);
  form->addRow("Highest order", max_order_);
  form->addRow(problems_);
  form->addRow(run_);
  connect(browse_, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "ETFE", {}, "ETFE (*.csv *.mat);;All files (*)");
    if (!path.isEmpty()) etfe_->setText(path);
  });
  connect(etfe_, &QLineEdit::textChanged, this, &WeightsPanel::read_etfe);
  connect(method_, qOverload<int>(&QComboBox::currentIndexChanged), this, &WeightsPanel::check);
  connect(tolerance_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { retune_->start(); });
  for (QSpinBox* s : {peaks_, max_order_})
    connect(s, qOverload<int>(&QSpinBox::valueChanged), this, [this] { retune_->start(); });
  connect(retune_, &QTimer::timeout, this, [this] {
    if (run_->isEnabled()) Q_EMIT retune_requested(task());
  });
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(task()); });
  read_etfe();
}

// The file is read once when named (a 1,000-sample ETFE in a few ms), not at every fit.
void WeightsPanel::read_etfe() {
  data_.reset();
  etfe_problem_.clear();
  const std::string path = etfe_->text().trimmed().toStdString();
  if (path.empty()) etfe_problem_ = "ETFE: choose an ETFE file";
  else
    try {
      data_ = std::make_shared<const uncertainty::MagnitudeData>(uncertainty::read_magnitude_data(path));
    } catch (const std::exception& e) {
      etfe_problem_ = "ETFE: " + QString::fromUtf8(e.what());
    }
  check();
}

WeightsTask WeightsPanel::task() const {
  WeightsTask t;
  t.etfe = etfe_->text().trimmed().toStdString();
  t.data = data_;
  const QString m = method_->currentText();
  if (m != "lowest-order") t.methods.push_back(uncertainty::WeightFitMethod::Thesis);
  if (m != "thesis") t.methods.push_back(uncertainty::WeightFitMethod::LowestOrder);
  t.options.tol_db = tolerance_->value();
  t.options.peaks = peaks_->value();
  t.options.max_order = max_order_->value();
  return t;
}

// The ETFE must read (uncertainty::check_magnitude_data); the spin boxes hold only valid options.
void WeightsPanel::check() {
  show_problem(problems_, etfe_problem_);
  mark_field(etfe_, !etfe_problem_.isEmpty());
  run_->setEnabled(etfe_problem_.isEmpty());
}

QString WeightsPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

}  // namespace ambstudio::gui
