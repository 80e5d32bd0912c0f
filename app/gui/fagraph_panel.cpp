#include "app/gui/fagraph_panel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>

#include "app/gui/form_problems.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"

namespace ambstudio::gui {
namespace {

// Display units per SI unit of the amplitudes at each injection point (µm, mA). Dividing by it keeps typed
// values exact in SI (20 µm is 20e-6 m to the last bit).
double display_per_si(int point) { return point == 2 ? 1e3 : 1e6; }

}  // namespace

FagraphPanel::FagraphPanel(ProjectModel* project, QWidget* parent)
    : QWidget(parent), project_(project), system_(new QComboBox), point_(new QComboBox), axis_(new QComboBox),
      amplitudes_(new QLineEdit("20, 40, 60, 100, 140")), fmax_(new QDoubleSpinBox), zeta_(new QLineEdit),
      wave_(new QSpinBox), unit_(new QLabel("µm")), problems_(new_problem_label()), run_(new QPushButton("Run")) {
  const fagraph::GraphOptions defaults;
  point_->addItems({"1 reference", "2 controller output"});
  point_->setToolTip("Where the sweeps enter the loop (figure 3.14)");
  axis_->addItems({"y", "x", "xy"});
  axis_->setToolTip("The swept axis; the regions are detected on the measured y (section 3.2.3, step 2)");
  amplitudes_->setToolTip("The sweeps' peak amplitudes, comma separated");
  fmax_->setRange(1, 1e5), fmax_->setDecimals(0), fmax_->setSuffix(" Hz"), fmax_->setValue(600);
  fmax_->setToolTip("The highest sweep frequency of the first wave (step 7 lowers it for later ones)");
  zeta_->setText(QString::number(defaults.detection.zeta_m, 'g', 6));
  zeta_->setToolTip("ζ of step 6: the change of the short-time average's gradient that starts region B [m]");
  wave_->setRange(1, 1000), wave_->setValue(defaults.wave_size);
  wave_->setToolTip("Sweeps run together in waves of this many; each wave ends at the lowest delevitation "
                    "frequency so far (step 7). 1 = the reference's one-by-one algorithm");
  run_->setToolTip("Run the sweeps as a job: the graph fills in row by row");
  auto* amplitudes = new QHBoxLayout;
  amplitudes->addWidget(amplitudes_, 1);
  amplitudes->addWidget(unit_);
  auto* form = new QFormLayout(this);
  form->addRow("System", system_);
  form->addRow("Injection point", point_);
  form->addRow("Axis", axis_);
  form->addRow("Amplitudes", amplitudes);
  form->addRow("Highest frequency", fmax_);
  form->addRow("\u03b6", zeta_);
  form->addRow("Wave size", wave_);
  form->addRow(problems_);
  form->addRow(run_);
  connect(point_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int index) {
    unit_->setText(index == 1 ? "mA" : "µm");
    check();
  });
  for (QLineEdit* e : {amplitudes_, zeta_}) connect(e, &QLineEdit::textChanged, this, &FagraphPanel::check);
  connect(run_, &QPushButton::clicked, this, [this] { Q_EMIT run_requested(system_id(), options()); });
  connect(project_, &QStandardItemModel::rowsInserted, this, &FagraphPanel::list_systems);
  connect(project_, &QStandardItemModel::rowsRemoved, this, &FagraphPanel::list_systems);
  connect(project_, &ProjectModel::entry_changed, this, &FagraphPanel::list_systems);
  list_systems();
}

// The project's systems by name; the choice is kept where it still exists.
void FagraphPanel::list_systems() {
  const int chosen = system_id();
  system_->clear();
  for (int id : project_->ids(EntryKind::System)) {
    system_->addItem(project_->entry(id)->name, id);
    if (id == chosen) system_->setCurrentIndex(system_->count() - 1);
  }
  check();
}

int FagraphPanel::system_id() const { return system_->currentData().toInt(); }

fagraph::GraphOptions FagraphPanel::options() const {
  fagraph::GraphOptions o;
  const int point = point_->currentIndex() + 1;
  int index = 0;
  for (const QString& item : amplitudes_->text().split(',', Qt::SkipEmptyParts)) {
    bool ok = false;
    const double a = item.trimmed().toDouble(&ok);
    require(ok, "Amplitudes", "item " + std::to_string(index + 1) + ", \u201c" + item.trimmed().toStdString() +
                                  "\u201d, is not a number");
    o.amplitudes.push_back(a / display_per_si(point));
    ++index;
  }
  o.point = static_cast<amb::InjectionPoint>(point);
  o.axis = axis_->currentText() == "x" ? amb::InjectionAxis::X
           : axis_->currentText() == "y" ? amb::InjectionAxis::Y
                                         : amb::InjectionAxis::XY;
  o.sweep.f_max_hz = fmax_->value();
  bool zeta_ok = false;
  o.detection.zeta_m = zeta_->text().trimmed().toDouble(&zeta_ok);
  require(zeta_ok && o.detection.zeta_m > 0, "\u03b6", "\u201c" + zeta_->text().toStdString() + "\u201d is not a number above 0");
  o.wave_size = wave_->value();
  return o;
}

// What can be told before a run: a system, and amplitudes that read, positive and distinct (the engine checks
// the rest before its first sweep, and a failure shows in the jobs panel).
void FagraphPanel::check() {
  QString problem;
  try {
    const fagraph::GraphOptions o = options();
    if (system_id() == 0) problem = "Add a system to the project first";
    else if (o.amplitudes.empty()) problem = "Amplitudes: give at least one";
    for (std::size_t k = 0; k < o.amplitudes.size() && problem.isEmpty(); ++k) {
      if (!(o.amplitudes[k] > 0)) problem = QString("Amplitudes: item %1 must be above 0").arg(k + 1);
      for (std::size_t j = 0; j < k && problem.isEmpty(); ++j)
        if (o.amplitudes[j] == o.amplitudes[k]) problem = QString("Amplitudes: item %1 repeats item %2").arg(k + 1).arg(j + 1);
    }
  } catch (const InvalidInput& e) {
    problem = QString::fromStdString(e.what());
  }
  show_problem(problems_, problem);
  mark_field(amplitudes_, problem.startsWith("Amplitudes"));
  mark_field(zeta_, problem.startsWith("\u03b6"));
  run_->setEnabled(problem.isEmpty());
}

QString FagraphPanel::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

}  // namespace ambstudio::gui
