#include "app/gui/result_views.hpp"

#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QLabel>
#include <QLineEdit>
#include <QTabWidget>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <map>
#include <set>

#include "app/gui/model_properties.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "fagraph/excitation_design.hpp"
#include "spectral/spectra.hpp"
#include "fagraph/graph_json.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "widgets/bode_plot.hpp"
#include "widgets/force_surface_view.hpp"
#include "widgets/frequency_amplitude_plot.hpp"
#include "widgets/identification_plots.hpp"
#include "widgets/display_units.hpp"
#include "widgets/plot_style.hpp"
#include "widgets/plot_view.hpp"
#include "widgets/time_series_plot.hpp"

namespace ambstudio::gui {
namespace {

std::vector<double> column_of(const io::TimeSeries& record, const std::string& name) {
  const Eigen::VectorXd c = record.signal(name);
  return std::vector<double>(c.data(), c.data() + c.size());
}

// One plot per unit, in the order the units first appear; signals with an unknown unit share one.
void add_unit_plots(QTabWidget* tabs, const io::TimeSeries& record, const std::set<std::string>& skip = {}) {
  QStringList taken_titles;
  for (int k = 0; k < tabs->count(); ++k) taken_titles << tabs->tabText(k);
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::string>> by_unit;
  for (std::size_t k = 0; k < record.names.size(); ++k) {
    if (skip.count(record.names[k])) continue;
    const std::string unit = record.units.empty() ? "" : record.units[k];
    if (!by_unit.count(unit)) order.push_back(unit);
    by_unit[unit].push_back(record.names[k]);
  }
  for (const std::string& unit : order) {
    const widgets::DisplayScale scale = widgets::display_scale_of(unit);
    auto* plot = new widgets::TimeSeriesPlot(scale.quantity, scale.axis_label());
    for (const std::string& name : by_unit[unit])
      plot->add_series(QString::fromStdString(name), column_of(record, name), record.sample_rate_hz, record.start_time,
                       scale.factor);
    // Named by the quantity; a second plot of one quantity (say, estimated positions) also by its signals.
    QStringList names;
    for (const std::string& name : by_unit[unit]) names << QString::fromStdString(name);
    if (names.size() > 4) names = names.mid(0, 3) << "…";
    const QString title = taken_titles.contains(scale.quantity) ? scale.quantity + ": " + names.join(", ") : scale.quantity;
    taken_titles << title;
    tabs->addTab(plot, title);
  }
}

// The plots of the current tab, top to bottom (a tab that is no plot, like the summary, has none).
std::vector<QwtPlot*> plots_in(const QWidget* page) {
  const auto* view = qobject_cast<const widgets::PlotView*>(page);
  return view ? view->plots() : std::vector<QwtPlot*>{};
}

// The verdict of a run in words, from its summary (amb::summary_to_json; app/README.md, command simulate).
QString verdict_text(const nlohmann::json& s, bool& delevitated) {
  delevitated = !s.value("levitated", true);
  const double radial_um = 1e6 * s.value("max_radial_m", 0.0);
  if (delevitated)
    return QString("Delevitated at %1 s: the rotor reached the retainer bearing (largest radial displacement %2 µm). "
                   "The loop is not stable for this excitation and these parameters.")
        .arg(s.value("delevitation_time", 0.0), 0, 'g', 4)
        .arg(radial_um, 0, 'f', 1);
  return QString("Levitated throughout: largest radial displacement %1 µm; simulated %2× faster than real time.")
      .arg(radial_um, 0, 'f', 1)
      .arg(s.value("realtime_factor", 0.0), 0, 'f', 2);
}

}  // namespace

void ResultView::export_image(const std::string& path, const widgets::FigureSize& size) const {
  widgets::export_figure(figure_plots(), path, size, figure_weights());
}

RecordView::RecordView(std::shared_ptr<const io::TimeSeries> record, QWidget* parent)
    : ResultView(parent), record_(std::move(record)), tabs_(new QTabWidget) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(tabs_);
  add_unit_plots(tabs_, *record_);
}

std::vector<QwtPlot*> RecordView::figure_plots() const { return plots_in(tabs_->currentWidget()); }

void RecordView::export_data(const std::string& path) const { io::write_time_series(path, *record_); }

SimulationView::SimulationView(const ProjectEntry& simulation, QWidget* parent)
    : ResultView(parent), record_(simulation.record), banner_(new QLabel), tabs_(new QTabWidget) {
  banner_->setText(verdict_text(simulation.summary, delevitated_));
  banner_->setWordWrap(true);
  banner_->setObjectName("verdict");
  banner_->setStyleSheet(delevitated_ ? "background:#fde7e9; color:#8a0016; padding:6px; font-weight:bold"
                                      : "background:#e6f4ea; color:#0b5a22; padding:6px");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(banner_);
  layout->addWidget(tabs_);
  if (record_) {
    const io::TimeSeries& r = *record_;
    const widgets::DisplayScale length = widgets::display_scale_of(r.unit("y"));
    auto* position = new widgets::TimeSeriesPlot("Rotor position", length.axis_label());
    position->add_series("x", column_of(r, "x"), r.sample_rate_hz, r.start_time, length.factor);
    position->add_series("y", column_of(r, "y"), r.sample_rate_hz, r.start_time, length.factor);
    position->add_series("reference y", column_of(r, "ref_y"), r.sample_rate_hz, r.start_time, length.factor);
    tabs_->addTab(position, "Position");
    const widgets::DisplayScale current = widgets::display_scale_of(r.unit("i1"));
    auto* currents = new widgets::TimeSeriesPlot("Coil currents", current.axis_label());
    for (const char* c : {"i1", "i2", "i3", "i4"})
      currents->add_series(c, column_of(r, c), r.sample_rate_hz, r.start_time, current.factor);
    tabs_->addTab(currents, "Current");
    tabs_->addTab(new widgets::OrbitPlot(column_of(r, "x"), column_of(r, "y"), simulation.retainer_clearance_m), "Orbit");
    add_unit_plots(tabs_, r, {"x", "y", "ref_y", "i1", "i2", "i3", "i4"});
  }
  tabs_->addTab(json_tree(simulation.summary, "summary"), "Summary");
}

QString SimulationView::banner_text() const { return banner_->text(); }

std::vector<QwtPlot*> SimulationView::figure_plots() const { return plots_in(tabs_->currentWidget()); }

void SimulationView::export_data(const std::string& path) const {
  require(record_ != nullptr, path, "this result holds no record");
  io::write_time_series(path, *record_);
}

BodeView::BodeView(std::vector<Curve> models, QWidget* parent)
    : ResultView(parent), models_(std::move(models)), channels_(new QComboBox), plot_(new widgets::BodePlot) {
  channels_->addItem("All channels");
  std::set<QString> seen;
  for (const Curve& c : models_)
    for (const auto& out : c.model->outputs())
      for (const auto& in : c.model->inputs()) {
        const QString channel = QString::fromStdString(out.name + " \u2190 " + in.name);
        if (seen.insert(channel).second) channels_->addItem(channel);
      }
  channels_->setEnabled(channels_->count() > 2);
  channels_->setToolTip("The output \u2190 input pair to draw, matched by name across the models");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(channels_);
  layout->addWidget(plot_);
  connect(channels_, &QComboBox::currentTextChanged, this, [this] { redraw(); });
  redraw();
}

void BodeView::add_response(const QString& name, const std::vector<double>& f, const std::vector<std::complex<double>>& v) {
  responses_.push_back({name, f, v});
  redraw();
}

// Measured responses first, as markers, so that the models' lines are drawn over them.
void BodeView::redraw() {
  plot_->clear();
  for (const Response& r : responses_) plot_->add_response(r.name, r.frequencies_hz, r.values, true);
  // One frequency grid for every model (so the exported columns line up): the union of their ranges.
  double fmin = 1e300, fmax = 0;
  for (const Curve& c : models_) {
    const auto [lo, hi] = widgets::default_frequency_range(*c.model);
    fmin = std::min(fmin, lo), fmax = std::max(fmax, hi);
  }
  const QString chosen = channels_->currentIndex() > 0 ? channels_->currentText() : QString();
  for (const Curve& c : models_) {
    if (chosen.isEmpty()) {
      plot_->add_model(c.name, *c.model, fmin, fmax);
      continue;
    }
    const QStringList pair = chosen.split(" \u2190 ");
    const lti::StateSpace& m = *c.model;
    for (int i = 0; i < m.num_outputs(); ++i)
      for (int j = 0; j < m.num_inputs(); ++j)
        if (QString::fromStdString(m.outputs()[i].name) == pair[0] && QString::fromStdString(m.inputs()[j].name) == pair[1])
          plot_->add_model(c.name + ": " + chosen, m.select({i}, {j}), fmin, fmax);
  }
}

std::vector<QwtPlot*> BodeView::figure_plots() const { return plot_->plots(); }

std::vector<int> BodeView::figure_weights() const { return plot_->plot_weights(); }

void BodeView::export_data(const std::string& path) const {
  require(io::extension_of(path) == "csv", path, "a frequency response is exported as .csv");
  // The models' curves, on one grid; measured responses (drawn first, on grids of their own) are not part of it.
  const auto magnitude = plot_->magnitude_plot()->itemList(QwtPlotItem::Rtti_PlotCurve).mid(int(responses_.size()));
  const auto phase = plot_->phase_plot()->itemList(QwtPlotItem::Rtti_PlotCurve).mid(int(responses_.size()));
  require(!magnitude.isEmpty() && magnitude.size() == phase.size(), path, "no curve to export");
  std::string text = "frequency_hz";
  for (QwtPlotItem* item : magnitude) {
    const std::string name = item->title().text().replace("\"", "\"\"").toStdString();  // CSV quoting
    text += ",\"" + name + " magnitude [dB]\",\"" + name + " phase [deg]\"";
  }
  text += "\n";
  const auto* first = static_cast<QwtPlotCurve*>(magnitude[0]);
  for (std::size_t k = 0; k < first->dataSize(); ++k) {
    text += io::format_lossless(first->sample(int(k)).x());
    for (int c = 0; c < magnitude.size(); ++c)
      text += "," + io::format_lossless(static_cast<QwtPlotCurve*>(magnitude[c])->sample(int(k)).y()) + "," +
              io::format_lossless(static_cast<QwtPlotCurve*>(phase[c])->sample(int(k)).y());
    text += "\n";
  }
  io::write_text_atomically(path, text);
}

ForceSurfaceResult::ForceSurfaceResult(amb::ForceSurface surface, QWidget* parent)
    : ResultView(parent), view_(new widgets::ForceSurfaceView(std::move(surface))) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* hint = new QLabel(QString::fromStdString("Drag to turn. " + view_->surface().method));
  hint->setWordWrap(true);
  layout->addWidget(hint);
  layout->addWidget(view_);
}

void ForceSurfaceResult::export_image(const std::string& path, const widgets::FigureSize& size) const {
  widgets::export_force_surface(view_->surface(), view_->angles(), path, size);
}

void ForceSurfaceResult::export_data(const std::string& path) const {
  require(io::extension_of(path) == "csv", path, "a force surface is exported as .csv");
  const amb::ForceSurface& f = view_->surface();
  std::string text = "position_m,current_A,force_N\n";
  for (Eigen::Index p = 0; p < f.position.size(); ++p)
    for (Eigen::Index c = 0; c < f.current.size(); ++c)
      text += io::format_lossless(f.position(p)) + "," + io::format_lossless(f.current(c)) + "," +
              io::format_lossless(f.force(p, c)) + "\n";
  io::write_text_atomically(path, text);
}

namespace {

// The fit measures of the diagnostics, one row per output.
QTableWidget* fit_table_of(const ident::IdentificationDiagnostics& d) {
  auto* t = new QTableWidget(int(d.fit_percent.size()), 5);
  t->setHorizontalHeaderLabels({"Output", "Fit % (x0 estimated)", "Fit % (x0 = 0)", "R² (3.6)", "Residuals"});
  t->verticalHeader()->hide();
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  for (int i = 0; i < t->rowCount(); ++i) {
    bool independent = true;
    for (bool b : d.independent[std::size_t(i)]) independent = independent && b;
    const QStringList cells = {QString::fromStdString(d.outputs[std::size_t(i)]), QString::number(d.fit_percent(i), 'f', 2),
                               QString::number(d.fit_percent_zero_state(i), 'f', 2), QString::number(d.r2(i), 'f', 4),
                               QString(d.white[std::size_t(i)] ? "white" : "not white") +
                                   (independent ? ", independent of the inputs" : ", correlated with an input")};
    for (int c = 0; c < 5; ++c) t->setItem(i, c, new QTableWidgetItem(cells[c]));
  }
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  return t;
}

// The model's frequency response against the ETFE of the validation data, for the first input → output pair.
QWidget* bode_against_etfe(const IdentificationOutcome& o, const std::shared_ptr<const lti::StateSpace>& model) {
  auto* view = new BodeView({{"model", model}});
  try {
    const spectral::CrossSpectrum e =
        spectral::etfe(o.validation.u.col(0), o.validation.y.col(0), 1.0 / o.validation.Ts, {1e-3, 4});
    std::vector<double> f;
    std::vector<std::complex<double>> v;
    for (Eigen::Index k = 0; k < e.frequencies_hz.size(); ++k)
      if (e.frequencies_hz(k) > 0) f.push_back(e.frequencies_hz(k)), v.push_back(e.values(k));
    view->add_response("ETFE (first input → first output)", f, v);
  } catch (const InvalidInput&) {
    // too few excited bins: the model alone
  }
  return view;
}

QString hz_text(const std::optional<double>& f) { return f ? QString::number(*f, 'f', 1) : QString("—"); }

// The verdict of section 3.2.3's two criteria for ζ, from the rows alone.
QString consistency_text(const std::vector<fagraph::BoundaryRow>& rows, bool& ok) {
  const fagraph::Consistency c = fagraph::check_consistency(rows);
  ok = c.consistent;
  if (c.consistent)
    return QString("Consistent: in every row f_ab ≤ f_bc ≤ f_d, and no boundary rises with amplitude (section 3.2.3).");
  QStringList issues;
  for (const auto& issue : c.issues) issues << QString::fromStdString(issue.message);
  return QString("Not consistent (%1): %2").arg(c.issues.size()).arg(issues.join("; "));
}

}  // namespace

IdentificationView::IdentificationView(const ProjectEntry& model, QWidget* parent)
    : ResultView(parent), outcome_(model.identification), tabs_(new QTabWidget), fit_(fit_table_of(outcome_->diagnostics)) {
  const ident::IdentificationResult& r = outcome_->result;
  auto* banner = new QLabel(QString("%1, order %2, %3. %4").arg(QString::fromStdString(r.method)).arg(r.order)
                                .arg(r.stable ? "stable" : "unstable (validated by 1-step prediction)")
                                .arg(QString::fromStdString(r.description)));
  banner->setWordWrap(true);
  banner->setStyleSheet("padding:6px");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(banner);
  layout->addWidget(tabs_);
  tabs_->addTab(fit_, "Fit");
  // The plots `ambstudio-cli figure` draws from the same diagnostics (widgets/identification_plots.hpp).
  const ident::IdentificationDiagnostics& d = outcome_->diagnostics;
  if (d.singular_values.size() > 0) tabs_->addTab(new widgets::SingularValuePlot(d), "Singular values");
  tabs_->addTab(new widgets::ComparePlot(d), "Compare");
  tabs_->addTab(new widgets::ResidualPlot(d), "Residuals");
  tabs_->addTab(bode_against_etfe(*outcome_, model.model), "Bode");
}

std::vector<QwtPlot*> IdentificationView::figure_plots() const {
  if (auto* bode = qobject_cast<const BodeView*>(tabs_->currentWidget())) return bode->figure_plots();
  return plots_in(tabs_->currentWidget());
}

void IdentificationView::export_data(const std::string& path) const {
  if (io::extension_of(path) == "json") return ident::write_diagnostics(path, outcome_->diagnostics);
  io::TimeSeries ts;
  const auto& v = outcome_->validation;
  for (Eigen::Index i = 0; i < v.y.cols(); ++i) {
    const std::string name = i < Eigen::Index(v.output_names.size()) ? v.output_names[i] : "y" + std::to_string(i + 1);
    ts.names.push_back(name + "_measured");
    ts.names.push_back(name + "_model");
  }
  ts.values.resize(v.y.rows(), 2 * v.y.cols());
  for (Eigen::Index i = 0; i < v.y.cols(); ++i)
    ts.values.col(2 * i) = v.y.col(i), ts.values.col(2 * i + 1) = outcome_->result.validation.y_model.col(i);
  ts.sample_rate_hz = 1.0 / v.Ts;
  ts.start_time = outcome_->diagnostics.time(0);
  io::write_time_series(path, ts);
}

GraphView::GraphView(int point, QWidget* parent)
    : ResultView(parent), point_(point), banner_(new QLabel("Running: rows appear as their sweeps finish")),
      plot_(new widgets::FrequencyAmplitudePlot(point == 2 ? "A" : "m")), table_(new QTableWidget),
      design_amplitude_(new QDoubleSpinBox), design_(new QLabel), spec_(new QLineEdit) {
  spec_->setReadOnly(true);
  spec_->setPlaceholderText("the designed excitation spec");
  banner_->setWordWrap(true);
  banner_->setStyleSheet("padding:6px");
  const bool current = point == 2;
  table_->setColumnCount(4);
  table_->setHorizontalHeaderLabels({current ? "Amplitude [mA]" : "Amplitude [µm]", "f_ab [Hz]", "f_bc [Hz]", "f_d [Hz]"});
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  design_amplitude_->setRange(0.001, 1e6), design_amplitude_->setDecimals(3);
  design_amplitude_->setSuffix(current ? " mA" : " µm");
  design_amplitude_->setValue(current ? 500 : 50);
  auto* design = new QPushButton("Design excitation");
  design->setToolTip("A random-phase multisine whose lines stay in region A at this amplitude (section 5.1.1)");
  auto* simulate = new QPushButton("Simulate with it…");
  simulate->setEnabled(false);
  design_->setWordWrap(true);
  connect(design, &QPushButton::clicked, this, [this, simulate] {
    simulate->setEnabled(!design_excitation(design_amplitude_->value() / plot_->amplitude_scale()).isEmpty());
  });
  connect(simulate, &QPushButton::clicked, this, [this] { Q_EMIT simulate_with(designed_spec_, point_); });
  auto* amplitude_row = new QHBoxLayout;
  amplitude_row->addWidget(new QLabel("Design at amplitude"));
  amplitude_row->addWidget(design_amplitude_, 1);
  auto* design_row = new QHBoxLayout;
  design_row->addWidget(design);
  design_row->addWidget(simulate);
  auto* side = new QWidget;
  side->setMaximumWidth(460);
  auto* side_layout = new QVBoxLayout(side);
  side_layout->setContentsMargins(0, 0, 0, 0);
  side_layout->addWidget(table_, 1);
  side_layout->addLayout(amplitude_row);
  side_layout->addLayout(design_row);
  side_layout->addWidget(design_);
  side_layout->addWidget(spec_);
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(plot_);
  split->addWidget(side);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  banner_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Maximum);  // a line or two, not half the view
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(banner_);
  layout->addWidget(split, 1);
}

GraphView* GraphView::of_graph(const nlohmann::json& graph) {
  const fagraph::GraphFileRows file = fagraph::graph_rows_from_json(graph, "graph");
  auto* view = new GraphView(file.point);
  view->set_rows(file.rows, true);
  return view;
}

void GraphView::set_rows(const std::vector<fagraph::BoundaryRow>& rows, bool done) {
  rows_ = rows;
  plot_->set_rows(rows);
  table_->setRowCount(int(rows.size()));
  for (int r = 0; r < int(rows.size()); ++r) {
    const auto& row = rows[r];
    const QStringList cells = {QString::number(row.amplitude * plot_->amplitude_scale(), 'g', 4), hz_text(row.f_ab_hz),
                               hz_text(row.f_bc_hz), hz_text(row.f_d_hz)};
    for (int c = 0; c < 4; ++c) table_->setItem(r, c, new QTableWidgetItem(cells[c]));
  }
  if (!done) return;
  bool ok = false;
  banner_->setText(consistency_text(rows, ok));
  banner_->setStyleSheet(ok ? "background:#e6f4ea; color:#0b5a22; padding:6px"
                            : "background:#fff4e5; color:#7a4b00; padding:6px");
}

void GraphView::set_status(const QString& text) {
  banner_->setText(text);
  banner_->setStyleSheet("background:#fde7e9; color:#8a0016; padding:6px; font-weight:bold");
}

QString GraphView::banner_text() const { return banner_->text(); }
QString GraphView::design_text() const { return design_->text(); }

std::vector<QwtPlot*> GraphView::figure_plots() const { return plot_->plots(); }

void GraphView::export_data(const std::string& path) const {
  require(io::extension_of(path) == "csv", path, "a frequency-amplitude graph is exported as .csv (or as JSON by the CLI)");
  auto cell = [](const std::optional<double>& f) { return f ? io::format_lossless(*f) : std::string(); };
  std::string text = std::string(point_ == 2 ? "amplitude_A" : "amplitude_m") + ",f_ab_hz,f_bc_hz,f_d_hz,end_frequency_hz\n";
  for (const auto& row : rows_)
    text += io::format_lossless(row.amplitude) + "," + cell(row.f_ab_hz) + "," + cell(row.f_bc_hz) + "," +
            cell(row.f_d_hz) + "," + io::format_lossless(row.end_frequency_hz) + "\n";
  io::write_text_atomically(path, text);
}

QString GraphView::design_excitation(double amplitude) {
  designed_spec_.clear();
  try {
    fagraph::ExcitationDesignOptions options;
    options.amplitude = amplitude;
    const fagraph::ExcitationDesign d = fagraph::design_excitation(rows_, options);
    const auto& m = d.multisine;
    designed_spec_ = QString::fromStdString("multisine:amplitude=" + io::format_lossless(amplitude) + ",f0=" +
                                            io::format_lossless(d.band_low_hz) + ",f1=" + io::format_lossless(d.band_high_hz) +
                                            ",duration=" + io::format_lossless(options.duration_s) + ",seed=1,phases=random");
    design_->setText(QString("Multisine %1–%2 Hz (judged by the row of %3), crest factor %4; its power in region A "
                             "%5 %, B %6 %, C %7 %, D %8 %.")
                         .arg(d.band_low_hz, 0, 'g', 3)
                         .arg(d.band_high_hz, 0, 'g', 3)
                         .arg(d.row.amplitude * plot_->amplitude_scale(), 0, 'g', 4)
                         .arg(m.excitation.crest_factor, 0, 'f', 2)
                         .arg(100 * m.evaluation.share_a, 0, 'f', 1)
                         .arg(100 * m.evaluation.share_b, 0, 'f', 1)
                         .arg(100 * m.evaluation.share_c, 0, 'f', 1)
                         .arg(100 * m.evaluation.share_d, 0, 'f', 1));
    spec_->setText(designed_spec_);
  } catch (const InvalidInput& e) {
    design_->setText(QString("No design: ") + QString::fromStdString(e.what()));
    spec_->clear();
  }
  return designed_spec_;
}

}  // namespace ambstudio::gui
