#include "widgets/frequency_amplitude_plot.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_intervalcurve.h>
#include <qwt_plot_marker.h>
#include <qwt_symbol.h>

#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <optional>

#include "widgets/plot_style.hpp"

namespace ambstudio::widgets {
namespace {

struct RegionLook {
  const char* name;
  QColor colour;
};
// Light fills from linear (green) to delevitation (red), legible in print.
const RegionLook kRegions[] = {{"A: LTI", QColor(120, 200, 120)},
                               {"B: drifting bias", QColor(240, 220, 100)},
                               {"C: slow oscillation", QColor(240, 160, 80)},
                               {"D: delevitation", QColor(220, 90, 90)}};
const char* kBoundaryNames[] = {"f_ab", "f_bc", "f_d"};

// The upper edge of each region in one row: a boundary not reached takes the next one reached, or the row's
// end frequency (the sweep saw nothing above it). Region D reaches up to `top` (the graph's highest sweep
// frequency): beyond delevitation a faster sweep only delevitates too (section 3.2.2).
std::array<double, 4> region_tops(const fagraph::BoundaryRow& r, double top) {
  const double d = r.f_d_hz.value_or(r.end_frequency_hz);
  const double bc = r.f_bc_hz.value_or(d);
  const double ab = r.f_ab_hz.value_or(bc);
  return {ab, bc, d, r.f_d_hz ? std::max(top, d) : d};
}

}  // namespace

FrequencyAmplitudePlot::FrequencyAmplitudePlot(const QString& amplitude_unit, QWidget* parent)
    : PlotView(parent), plot_(new QwtPlot(this)), scale_(amplitude_unit == "A" ? 1e3 : 1e6) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(plot_);
  apply_plot_style(plot_);
  const QString unit = amplitude_unit == "A" ? "mA" : "\u00b5m";
  plot_->setTitle("Frequency-amplitude graph");
  plot_->setAxisTitle(QwtPlot::xBottom, "Amplitude [" + unit + "]");
  plot_->setAxisTitle(QwtPlot::yLeft, "Frequency [Hz]");
  for (const RegionLook& look : kRegions) {
    auto* c = new QwtPlotIntervalCurve(look.name);
    QColor fill = look.colour;
    fill.setAlpha(110);
    c->setBrush(fill);
    c->setPen(QPen(Qt::NoPen));
    c->setStyle(QwtPlotIntervalCurve::Tube);
    c->attach(plot_);
    regions_.push_back(c);
  }
  for (int k = 0; k < 3; ++k) {
    auto* c = new QwtPlotCurve(kBoundaryNames[k]);
    c->setRenderHint(QwtPlotItem::RenderAntialiased);
    c->setPen(QPen(curve_colour(k), 1.6));
    c->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(curve_colour(k)), QPen(curve_colour(k)), QSize(6, 6)));
    c->attach(plot_);
    boundaries_.push_back(c);
  }
  plot_->insertLegend(new QwtLegend, QwtPlot::RightLegend);
  interaction_ = install_interaction(plot_, {"A", unit}, {"f", "Hz"});
}

void FrequencyAmplitudePlot::set_rows(const std::vector<fagraph::BoundaryRow>& rows) {
  std::array<QVector<QwtIntervalSample>, 4> areas;
  std::array<QVector<QPointF>, 3> lines;
  max_amplitude_ = 0;
  max_frequency_ = 0;
  for (const fagraph::BoundaryRow& r : rows) max_frequency_ = std::max(max_frequency_, r.end_frequency_hz);
  for (const fagraph::BoundaryRow& r : rows) {
    const double x = scale_ * r.amplitude;
    const std::array<double, 4> top = region_tops(r, max_frequency_);
    for (int k = 0; k < 4; ++k) areas[k].push_back(QwtIntervalSample(x, k == 0 ? 0.0 : top[k - 1], top[k]));
    const std::optional<double> b[3] = {r.f_ab_hz, r.f_bc_hz, r.f_d_hz};
    for (int k = 0; k < 3; ++k)
      if (b[k]) lines[k].push_back(QPointF(x, *b[k]));
    max_amplitude_ = std::max(max_amplitude_, x);
  }
  for (int k = 0; k < 4; ++k) regions_[k]->setSamples(areas[k]);
  for (int k = 0; k < 3; ++k) boundaries_[k]->setSamples(lines[k]);
  update_home();
}

void FrequencyAmplitudePlot::set_excitation_spectrum(const std::vector<double>& frequency_hz,
                                                     const std::vector<double>& amplitude, double peak_amplitude) {
  if (!spectrum_) {
    spectrum_ = new QwtPlotCurve("excitation spectrum");
    spectrum_->setStyle(QwtPlotCurve::Sticks);
    spectrum_->setOrientation(Qt::Horizontal);  // sticks from amplitude 0 at each frequency
    spectrum_->setBaseline(0.0);
    spectrum_->setPen(QPen(QColor(40, 40, 160), 1.0));
    spectrum_->attach(plot_);
    peak_ = new QwtPlotMarker("excitation peak");
    peak_->setLineStyle(QwtPlotMarker::VLine);
    peak_->setLinePen(QPen(QColor(40, 40, 160), 1.2, Qt::DashLine));
    peak_->attach(plot_);
  }
  QVector<QPointF> points;
  for (std::size_t k = 1; k < frequency_hz.size() && k < amplitude.size(); ++k)  // DC is a bias, not a line
    points.push_back(QPointF(scale_ * amplitude[k], frequency_hz[k]));
  spectrum_->setSamples(points);
  peak_->setXValue(scale_ * peak_amplitude);
  max_amplitude_ = std::max(max_amplitude_, scale_ * peak_amplitude);
  update_home();
}

void FrequencyAmplitudePlot::update_home() {
  if (max_amplitude_ > 0) interaction_->set_home(QwtPlot::xBottom, 0.0, 1.05 * max_amplitude_);
  if (max_frequency_ > 0) interaction_->set_home(QwtPlot::yLeft, 0.0, 1.05 * max_frequency_);
  plot_->replot();
}

}  // namespace ambstudio::widgets
