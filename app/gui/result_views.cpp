#include "app/gui/result_views.hpp"

#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include <QComboBox>
#include <QLabel>
#include <QTabWidget>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <map>
#include <set>

#include "app/gui/model_properties.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "widgets/bode_plot.hpp"
#include "widgets/force_surface_view.hpp"
#include "widgets/display_units.hpp"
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

QWidget* summary_tree(const nlohmann::json& summary) {
  auto* tree = new QTreeWidget;
  tree->setColumnCount(2);
  tree->setHeaderLabels({"summary", "value"});
  fill_json_tree(tree, summary);
  tree->resizeColumnToContents(0);
  return tree;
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
  tabs_->addTab(summary_tree(simulation.summary), "Summary");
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

void BodeView::redraw() {
  plot_->clear();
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
  const auto magnitude = plot_->magnitude_plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
  const auto phase = plot_->phase_plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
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

}  // namespace ambstudio::gui
