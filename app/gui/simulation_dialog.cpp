#include "app/gui/simulation_dialog.hpp"

#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_scale_engine.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QTimer>
#include <limits>

#include "amb/system_parameters.hpp"
#include "app/gui/form_problems.hpp"
#include "app/gui/system_editor.hpp"
#include "core/errors.hpp"
#include "signals/excitation_spec.hpp"
#include "spectral/fft.hpp"
#include "widgets/display_units.hpp"
#include "widgets/plot_style.hpp"

namespace ambstudio::gui {
namespace {

constexpr double kDefaultDuration = 0.2;   ///< s: a first look, a few seconds of computing
constexpr double kPreviewSamples = 1 << 18;  ///< the preview shows at most this many samples (the first part)

QwtPlot* preview_plot(const QString& title, const QString& x_label, bool log_x) {
  auto* p = new QwtPlot;
  widgets::apply_plot_style(p);
  p->setTitle(title);
  p->setAxisTitle(QwtPlot::xBottom, x_label);
  if (log_x) p->setAxisScaleEngine(QwtPlot::xBottom, new QwtLogScaleEngine);
  p->setMinimumSize(260, 160);
  return p;
}

void show_curve(QwtPlot* plot, const std::vector<double>& x, const std::vector<double>& y) {
  plot->detachItems(QwtPlotItem::Rtti_PlotCurve, true);
  if (!x.empty()) {
    auto* c = new QwtPlotCurve;
    c->setPen(QPen(widgets::curve_colour(0), 1.0));
    c->setSamples(x.data(), y.data(), int(x.size()));
    c->attach(plot);
  }
  plot->replot();
}

// Excitations a first-time user can start from (injection point 1, the reference, in metres).
struct ExcitationPreset {
  const char* name;
  const char* spec;
  const char* why;
};
const ExcitationPreset kPresets[] = {
    {"Step of 20 µm", "step:amplitude=20e-6,start=0.02", "The step response of the position loop"},
    {"Sweep 5 → 200 Hz, 20 µm", "sweep:amplitude=20e-6,f0=5,f1=200",
     "A stepped sine of rising frequency (figure 3.8): where the response stops following the reference"},
    {"Multisine 5–46 Hz, 50 µm (region A)", "multisine:amplitude=50e-6,f0=5,f1=46,phases=random",
     "Random-phase multisine within the band the reference found linear at point 2 (section 5.1.1)"},
    {"Rectangular wave 10 Hz, 50 µm", "rectangular:amplitude=50e-6,frequency=10",
     "The rectangular wave that stays linear at large amplitude (section 5.1.1)"},
};

}  // namespace

SimulationDialog::SimulationDialog(QWidget* parent)
    : QDialog(parent), system_(new QComboBox), point_(new QComboBox), axis_(new QComboBox),
      duration_(new QDoubleSpinBox), rate_(new QDoubleSpinBox), seed_(new QSpinBox), excitation_(new QLineEdit),
      other_keys_(new QLineEdit), problems_(new_problem_label()), ok_(nullptr), check_timer_(new QTimer(this)),
      waveform_(preview_plot("Excitation", "Time [s]", false)),
      spectrum_(preview_plot("Amplitude spectrum", "Frequency [Hz]", true)),
      no_excitation_(new QLabel("No excitation: the loop holds the rotor at its reference.\nChoose a preset or type "
                                "a spec to see its waveform and spectrum here.")) {
  setWindowTitle("Simulate AMB");
  const amb::SimulationRequest defaults;
  for (const auto& name : amb::bundled_system_names()) system_->addItem(QString::fromStdString(name));
  system_->setCurrentText(QString::fromStdString(defaults.system));
  point_->addItems({"1 reference", "2 controller output", "3 output"});
  point_->setToolTip("Where the excitation enters the loop (figure 3.14 of the reference)");
  axis_->addItems({"y", "x", "xy"});
  duration_->setRange(0.001, 1e5), duration_->setDecimals(3), duration_->setSuffix(" s");
  rate_->setRange(1000, 1e6), rate_->setDecimals(0), rate_->setValue(defaults.rate_hz), rate_->setSuffix(" Hz");
  rate_->setToolTip("Rate of the recorded signals: 1 MHz divided by an integer");
  seed_->setRange(0, std::numeric_limits<int>::max()), seed_->setValue(static_cast<int>(defaults.seed));
  seed_->setToolTip("Seed of the sensor noise and of random excitations without a seed of their own");
  excitation_->setPlaceholderText("e.g. sweep:amplitude=50e-6,f0=5,f1=300");
  excitation_->setToolTip("An excitation spec (DESIGN.md): sweep, chirp, multisine, rectangular, square_orbit, prbs, "
                          "white, pink, spiral, step; amplitudes in SI units of the injection point");
  other_keys_->setPlaceholderText("e.g. amplifier_current_limit=4, sensor_noise=1e-7");
  // One check box per switch of the system file, with its description as tool tip.
  auto* effects = new QGroupBox("Effects");
  auto* grid = new QGridLayout(effects);
  int n = 0;
  for (const auto& info : amb::parameter_catalogue()) {
    if (!info.is_switch) continue;
    auto* box = new QCheckBox(friendly_name(info.key));
    box->setToolTip(QString::fromStdString(info.key + ": " + info.description));
    grid->addWidget(box, n / 2, n % 2);
    switches_[info.key] = box;
    connect(box, &QCheckBox::toggled, this, &SimulationDialog::schedule_check);
    ++n;
  }
  auto* form = new QFormLayout;
  form->addRow("System", system_);
  form->addRow("Duration", duration_);
  form->addRow("Recorded rate", rate_);
  auto* presets = presets_ = new QComboBox;
  presets->addItem("Presets…");
  for (const ExcitationPreset& p : kPresets) {
    presets->addItem(p.name, QString(p.spec));
    presets->setItemData(presets->count() - 1, p.why, Qt::ToolTipRole);
  }
  presets->setToolTip("Fill the excitation with a typical one");
  presets->setMaximumWidth(160);
  connect(presets, qOverload<int>(&QComboBox::activated), this, [this, presets](int index) {
    if (index > 0) excitation_->setText(presets->itemData(index).toString());
    presets->setCurrentIndex(0);
  });
  auto* excitation_row = new QHBoxLayout;
  excitation_row->addWidget(excitation_, 1);
  excitation_row->addWidget(presets);
  form->addRow("Excitation", excitation_row);
  form->addRow("Injection point", point_);
  form->addRow("Axis", axis_);
  form->addRow("Seed", seed_);
  form->addRow(effects);
  form->addRow("Other keys", other_keys_);
  no_excitation_->setWordWrap(true);
  no_excitation_->setAlignment(Qt::AlignCenter);
  auto* preview = new QVBoxLayout;
  preview->addWidget(no_excitation_);
  preview->addWidget(waveform_);
  preview->addWidget(spectrum_);
  auto* columns = new QHBoxLayout;
  columns->addLayout(form, 3);
  columns->addLayout(preview, 2);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(columns);
  layout->addWidget(problems_);
  layout->addWidget(buttons);
  setMinimumWidth(900);

  check_timer_->setSingleShot(true);
  check_timer_->setInterval(250);
  connect(check_timer_, &QTimer::timeout, this, &SimulationDialog::revalidate);
  connect(system_, &QComboBox::currentTextChanged, this, [this] {
    show_switches_of_system();
    if (!loading_) recall_settings();
    schedule_check();
  });
  for (QDoubleSpinBox* box : {duration_, rate_})
    connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &SimulationDialog::schedule_check);
  connect(seed_, qOverload<int>(&QSpinBox::valueChanged), this, &SimulationDialog::schedule_check);
  for (QComboBox* box : {point_, axis_})
    connect(box, qOverload<int>(&QComboBox::currentIndexChanged), this, &SimulationDialog::schedule_check);
  for (QLineEdit* edit : {excitation_, other_keys_})
    connect(edit, &QLineEdit::textChanged, this, &SimulationDialog::schedule_check);
  show_switches_of_system();
  recall_settings();
  revalidate();
}

void SimulationDialog::set_system(const QString& source, const std::map<std::string, std::string>& overrides) {
  loading_ = true;
  if (system_->findText(source) < 0) system_->addItem(source);
  system_->setCurrentText(source);
  loading_ = false;
  recall_settings();
  QStringList others;
  for (const auto& [key, value] : overrides) {
    if (QCheckBox* box = switch_box(key)) box->setChecked(value == "true" || value == "1");
    else others << QString::fromStdString(key + "=" + value);
  }
  other_keys_->setText(others.join(", "));
  revalidate();
}

void SimulationDialog::set_excitation(const QString& spec, int point) {
  excitation_->setText(spec);
  point_->setCurrentIndex(point - 1);
  revalidate();
}

void SimulationDialog::show_switches_of_system() {
  try {
    const amb::SystemParameters p = amb::load_system(system_->currentText().toStdString());
    for (auto& [key, box] : switches_) box->setChecked(amb::switch_value(p, key));
  } catch (const InvalidInput&) {
    // a system file that does not load: revalidate() lists why
  }
}

QCheckBox* SimulationDialog::switch_box(const std::string& key) const {
  const auto it = switches_.find(key);
  return it == switches_.end() ? nullptr : it->second;
}

std::map<std::string, std::string> SimulationDialog::other_keys() const {
  std::map<std::string, std::string> keys;
  for (const QString& item : other_keys_->text().split(',', Qt::SkipEmptyParts)) {
    const QString text = item.trimmed();
    const int eq = text.indexOf('=');
    if (eq <= 0) throw InvalidInput("Other keys: \u201c" + text.toStdString() + "\u201d is not of the form key=value");
    keys[text.left(eq).trimmed().toStdString()] = text.mid(eq + 1).trimmed().toStdString();
  }
  return keys;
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
  for (const auto& [key, value] : other_keys()) r.overrides[key] = value;
  return r;
}

QString SimulationDialog::problems_text() const { return problems_->isHidden() ? QString() : problems_->text(); }

void SimulationDialog::schedule_check() { check_timer_->start(); }

void SimulationDialog::revalidate() {
  check_timer_->stop();
  std::vector<std::string> problems;
  try {
    problems = request().problems();
  } catch (const InvalidInput& e) {
    problems = {e.what()};
  }
  QStringList lines;
  for (const auto& p : problems) lines << QString::fromStdString(p);
  show_problem(problems_, lines.join('\n'));
  ok_->setEnabled(problems.empty());
  mark(problems);
  update_preview();
}

// The fields a problem names, by the field words the request's messages start with.
void SimulationDialog::mark(const std::vector<std::string>& problems) {
  const std::vector<std::pair<const char*, QWidget*>> fields = {
      {"excitation", excitation_}, {"duration", duration_}, {"resources", duration_}, {"rate", rate_},
      {"axis", axis_},             {"point", point_},       {"Other keys", other_keys_}, {"key '", other_keys_},
      {"system", system_}};
  for (const auto& [word, widget] : fields) mark_field(widget, false);
  for (const std::string& p : problems)
    for (const auto& [word, widget] : fields)
      if (p.find(word) != std::string::npos) {
        mark_field(widget, true);
        if (std::string(word) == "resources") mark_field(rate_, true);
        break;
      }
}

std::vector<QWidget*> SimulationDialog::marked_fields() const {
  std::vector<QWidget*> out;
  for (QWidget* w : std::initializer_list<QWidget*>{system_, duration_, rate_, excitation_, point_, axis_, other_keys_})
    if (!w->styleSheet().isEmpty()) out.push_back(w);
  return out;
}

// Waveform and one-sided amplitude spectrum (2|X_k|/N) of the first channel, over the first
// kPreviewSamples samples at most.
void SimulationDialog::update_preview() {
  std::vector<double> t, v, f, a;
  const std::string spec = excitation_->text().trimmed().toStdString();
  if (!spec.empty()) {
    try {
      const double rate = rate_->value();
      const double duration = std::min(duration_->value(), kPreviewSamples / rate);
      waveform_->setTitle(duration < duration_->value() ? QString("Excitation (the first %1 s)").arg(duration, 0, 'g', 3)
                                                        : QString("Excitation"));
      const signals::Excitation e = signals::excitation_from_spec(spec, {duration, rate}, std::uint64_t(seed_->value()));
      // In the unit of the injection point: a position at 1 and 3, a current command at 2.
      const widgets::DisplayScale unit = widgets::display_scale_of(point_->currentIndex() == 1 ? "A" : "m");
      waveform_->setAxisTitle(QwtPlot::yLeft, unit.axis_label());
      spectrum_->setAxisTitle(QwtPlot::yLeft, "Amplitude [" + unit.unit + "]");
      const Eigen::VectorXd x = unit.factor * e.values.col(0);
      const Eigen::Index n = x.size();
      for (Eigen::Index k = 0; k < n; ++k) t.push_back(double(k) / e.sample_rate_hz), v.push_back(x(k));
      const Eigen::VectorXcd bins = spectral::fft_real(x);
      for (Eigen::Index k = 1; k < bins.size(); ++k)
        f.push_back(double(k) * e.sample_rate_hz / double(n)), a.push_back(2 * std::abs(bins(k)) / double(n));
    } catch (const InvalidInput&) {
      t.clear(), v.clear(), f.clear(), a.clear();  // the problem is listed by revalidate()
    }
  }
  show_curve(waveform_, t, v);
  show_curve(spectrum_, f, a);
  waveform_->setVisible(!t.empty());
  spectrum_->setVisible(!t.empty());
  no_excitation_->setVisible(t.empty());
}

void SimulationDialog::remember_settings() const {
  QSettings settings;
  settings.beginGroup("simulation/" + system_->currentText());
  settings.setValue("duration", duration_->value());
  settings.setValue("rate", rate_->value());
  settings.setValue("excitation", excitation_->text());
  settings.setValue("point", point_->currentIndex());
  settings.setValue("axis", axis_->currentText());
  settings.setValue("seed", seed_->value());
  settings.setValue("other_keys", other_keys_->text());
}

// The settings last used with this system, or the defaults for one not used yet.
void SimulationDialog::recall_settings() {
  QSettings settings;
  settings.beginGroup("simulation/" + system_->currentText());
  const amb::SimulationRequest defaults;
  duration_->setValue(settings.value("duration", kDefaultDuration).toDouble());
  rate_->setValue(settings.value("rate", defaults.rate_hz).toDouble());
  excitation_->setText(settings.value("excitation").toString());
  point_->setCurrentIndex(settings.value("point", defaults.point - 1).toInt());
  axis_->setCurrentText(settings.value("axis", QString::fromStdString(defaults.axis)).toString());
  seed_->setValue(settings.value("seed", int(defaults.seed)).toInt());
  other_keys_->setText(settings.value("other_keys").toString());
}

// OK runs only a request that can run; otherwise the problems are shown here, in the dialog.
void SimulationDialog::accept() {
  revalidate();
  if (!problems_->isHidden()) return;
  remember_settings();
  QDialog::accept();
}

}  // namespace ambstudio::gui
