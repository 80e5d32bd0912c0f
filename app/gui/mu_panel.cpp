#include "app/gui/mu_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>

#include "app/gui/form_problems.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"
#include "io/model_file.hpp"

namespace ambstudio::gui {
namespace {

constexpr int kAppendixC = -1, kModelFile = -2;

// A frequency field: empty is the default (0), else a number above 0.
double frequency_of(const QLineEdit* edit, const char* field) {
  const QString text = edit->text().trimmed();
  if (text.isEmpty()) return 0;
  bool ok = false;
  const double f = text.toDouble(&ok);
  require(ok && f > 0, field, "\u201c" + text.toStdString() + "\u201d is not a frequency above 0 Hz");
  return f;
}

}  // namespace

MuPanel::MuPanel(ProjectModel* project, QWidget* parent)
    : QWidget(parent), project_(project), source_(new QComboBox), controller_(new QComboBox), file_(new QLineEdit),
      blocks_(new QLineEdit("r1")), fmin_(new QLineEdit), fmax_(new QLineEdit), browse_(new QPushButton("\u2026")),
      grid_(new QSpinBox), refine_(new QCheckBox("Search between grid points")), dither_(new QDoubleSpinBox),
      problems_(new_problem_label()), run_(new QPushButton("Run")) {
  source_->setToolTip("The uncertain loop: the reference's appendix C study, a model file or a model of the project "
                      "(its first inputs and outputs are the uncertainty channels)");
  file_->setPlaceholderText("state-space model file (.json)");
  blocks_->setToolTip("Block structure in the order of the uncertainty channels: rK real, cK complex repeated K times, "
                      "fMxN full complex (r1,r1,f2x2)");
  controller_->setToolTip("A generalized plant closed with this controller on its last channels (lower LFT)");
  grid_->setRange(2, 1000000), grid_->setValue(1000);
  grid_->setToolTip("Log-spaced grid frequencies (the reference uses 1,000)");
  for (QLineEdit* e : {fmin_, fmax_}) e->setPlaceholderText("default");
  fmin_->setToolTip("Lowest grid frequency [Hz] (default 1 mHz; appendix C 0.1 mHz)");
  fmax_->setToolTip("Highest grid frequency [Hz] (default 1 kHz; clipped to Nyquist for a discrete model)");
  refine_->setChecked(true);
  refine_->setToolTip("Find real-μ spikes and the peak between grid points");
  dither_->setRange(0, 1), dither_->setDecimals(3), dither_->setSingleStep(0.01);
  dither_->setSpecialValueText("off");
  dither_->setToolTip("Complex dithering ε of the real blocks (section 5.2.1; the reference's 5 % complex part is "
                      "0.05): each real δ also gets a complex part εγ. The dithered lower bound is reported apart "
                      "(it bounds the dithered μ, not the real one) and only seeds the real search; 0: off");
  run_->setToolTip("Run the μ sweep as a job: the bounds, the margin and the exact margin open in a view");
  auto* file = new QHBoxLayout;
  file->addWidget(file_, 1);
  file->addWidget(browse_);
  auto* form = new QFormLayout(this);
  form->addRow("Source", source_);
  form->addRow("Model file", file);
  form->addRow("Blocks", blocks_);
  form->addRow("Controller", controller_);
  form->addRow("Grid points", grid_);
  form->addRow("Lowest frequency [Hz]", fmin_);
  form->addRow("Highest frequency [Hz]", fmax_);
  form->addRow(refine_);
  form->addRow("Dither", dither_);
  form->addRow(problems_);
  form->addRow(run_);
  connect(browse_, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Model file", {}, "Models (*.json);;All files (*)");
    if (!path.isEmpty()) file_->setText(path);
  });
  for (QLineEdit* e : {file_, blocks_, fmin_, fmax_}) connect(e, &QLineEdit::textChanged, this, &MuPanel::check);
  for (QComboBox* c : {source_, controller_})
    connect(c, qOverload<int>(&QComboBox::currentIndexChanged), this, &MuPanel::check);
  connect(dither_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &MuPanel::check);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(task()); });
  connect(project_, &QStandardItemModel::rowsInserted, this, &MuPanel::list_models);
  connect(project_, &QStandardItemModel::rowsRemoved, this, &MuPanel::list_models);
  connect(project_, &ProjectModel::entry_changed, this, &MuPanel::list_models);
  list_models();
}

// The study, a file, then the project's models by name (also as controllers); choices kept where they exist.
void MuPanel::list_models() {
  const int source = source_->currentData().isValid() ? source_->currentData().toInt() : kAppendixC;
  const int controller = controller_->currentData().toInt();
  const QSignalBlocker a(source_), b(controller_);
  source_->clear();
  controller_->clear();
  source_->addItem("Appendix C study", kAppendixC);
  source_->addItem("Model file", kModelFile);
  controller_->addItem("(none)", 0);
  for (int id : project_->ids(EntryKind::Model)) {
    source_->addItem(project_->entry(id)->name, id);
    controller_->addItem(project_->entry(id)->name, id);
  }
  source_->setCurrentIndex(std::max(0, source_->findData(source)));
  controller_->setCurrentIndex(std::max(0, controller_->findData(controller)));
  check();
}

MuTask MuPanel::task() const {
  MuTask t;
  const int source = source_->currentData().toInt();
  t.appendix_c = source == kAppendixC;
  t.blocks = blocks_->text().toStdString();
  t.grid = grid_->value();
  t.refine = refine_->isChecked();
  t.dither = dither_->value();
  t.fmin_hz = frequency_of(fmin_, "Lowest frequency");
  t.fmax_hz = frequency_of(fmax_, "Highest frequency");
  require(t.fmin_hz == 0 || t.fmax_hz == 0 || t.fmin_hz < t.fmax_hz, "Highest frequency", "must lie above the lowest");
  if (t.appendix_c) return t;
  if (source == kModelFile) {
    const std::string path = file_->text().trimmed().toStdString();
    require(!path.empty(), "Model file", "choose the N11 system's model file");
    try {
      t.model = std::make_shared<lti::StateSpace>(io::read_model(path));
    } catch (const std::exception& e) {
      throw InvalidInput(std::string("Model file: ") + e.what());
    }
    t.source = QFileInfo(file_->text().trimmed()).fileName().toStdString();
  } else if (const ProjectEntry* e = project_->entry(source); e && e->model) {
    t.model = e->model;
    t.source = e->name.toStdString();
  }
  if (const ProjectEntry* c = project_->entry(controller_->currentData().toInt()); c && c->model) t.controller = c->model;
  return t;
}

// What can be told before a run: the fields read, the model reads and the blocks parse and fit it (closed
// with the controller); the sweep's own refusals (an unstable nominal loop) show in the jobs panel.
void MuPanel::check() {
  const bool appendix_c = source_->currentData().toInt() == kAppendixC;
  const bool file = source_->currentData().toInt() == kModelFile;
  for (QWidget* w : {static_cast<QWidget*>(blocks_), static_cast<QWidget*>(controller_)}) w->setEnabled(!appendix_c);
  file_->setEnabled(file);
  browse_->setEnabled(file);
  QString problem;
  try {
    const MuTask t = task();
    if (!t.appendix_c) {
      try {
        const MuProblem p = mu_problem(t);
        require(t.dither == 0 || p.blocks.has_real_blocks(), "Dither",
                "the structure " + p.blocks.text() + " has no real block to dither");
      } catch (const InvalidInput& e) {
        problem = QString::fromUtf8(e.what());
        if (!problem.startsWith("Model") && !problem.startsWith("Dither")) problem = "Blocks: " + problem;
      } catch (const std::exception& e) {  // the plant and controller do not close (lti::lft_lower)
        problem = QString("Controller: %1").arg(QString::fromUtf8(e.what()));
      }
    }
  } catch (const std::exception& e) {
    problem = QString::fromUtf8(e.what());
  }
  show_problem(problems_, problem);
  mark_field(file_, problem.startsWith("Model file"));
  mark_field(blocks_, problem.startsWith("Blocks"));
  mark_field(fmin_, problem.startsWith("Lowest"));
  mark_field(fmax_, problem.startsWith("Highest"));
  mark_field(dither_, problem.startsWith("Dither"));
  run_->setEnabled(problem.isEmpty());
}

QString MuPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

}  // namespace ambstudio::gui
