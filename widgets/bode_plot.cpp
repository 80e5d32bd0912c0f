#include "widgets/bode_plot.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_scale_draw.h>
#include <qwt_scale_engine.h>
#include <qwt_symbol.h>

#include <QVBoxLayout>
#include <cmath>

#include "lti/analysis.hpp"
#include "lti/frequency_response.hpp"
#include "widgets/plot_style.hpp"

namespace ambstudio::widgets {
namespace {

QwtPlot* make_axis_plot(const QString& ylabel, bool frequency_title, QWidget* parent) {
  auto* p = new QwtPlot(parent);
  apply_plot_style(p);
  p->setAxisScaleEngine(QwtPlot::xBottom, new QwtLogScaleEngine);
  p->setAxisTitle(QwtPlot::yLeft, ylabel);
  if (frequency_title) p->setAxisTitle(QwtPlot::xBottom, "Frequency [Hz]");
  // Same left-axis width in both plots, so that their frequency axes line up.
  p->axisScaleDraw(QwtPlot::yLeft)->setMinimumExtent(56);
  return p;
}

// Phase in degrees, unwrapped so that a curve never jumps by 360°.
std::vector<double> unwrapped_phase_deg(const std::vector<std::complex<double>>& v) {
  std::vector<double> ph(v.size());
  double offset = 0, prev = 0;
  for (size_t k = 0; k < v.size(); ++k) {
    double p = std::arg(v[k]) * 180.0 / M_PI;
    if (k > 0) {
      while (p + offset - prev > 180) offset -= 360;
      while (p + offset - prev < -180) offset += 360;
    }
    ph[k] = p + offset;
    prev = ph[k];
  }
  return ph;
}

}  // namespace

std::pair<double, double> default_frequency_range(const lti::StateSpace& model) {
  double lo = 1e300, hi = 0;
  auto consider = [&](std::complex<double> p) {
    const double w = model.is_discrete() ? std::abs(std::log(p)) / model.Ts() : std::abs(p);
    if (w > 1e-12 && std::isfinite(w)) lo = std::min(lo, w), hi = std::max(hi, w);
  };
  for (auto p : lti::poles(model)) consider(p);
  for (auto z : lti::transmission_zeros(model)) consider(z);
  if (hi == 0) lo = hi = 2 * M_PI;
  double fmin = lo / (2 * M_PI) / 10, fmax = hi / (2 * M_PI) * 10;
  if (model.is_discrete()) fmax = std::min(fmax, 0.5 / model.Ts()), fmin = std::min(fmin, fmax / 1e3);
  return {fmin, fmax};
}

BodePlot::BodePlot(QWidget* parent) : PlotView(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  magnitude_ = make_axis_plot("Magnitude [dB]", false, this);
  phase_ = make_axis_plot("Phase [deg]", true, this);
  magnitude_->setTitle("Bode diagram");
  // Legend above the magnitude plot (not beside it) keeps both canvases equally wide.
  magnitude_->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  layout->addWidget(magnitude_, kMagnitudeWeight);
  layout->addWidget(phase_, kPhaseWeight);
  PlotInteraction* magnitude = install_interaction(magnitude_, {"f", "Hz"}, {"", "dB"});
  install_interaction(phase_, {"f", "Hz"}, {"", QString::fromUtf8("\u00b0")});
  link_x_axes({magnitude_, phase_});
  // The phase plot has no legend: its curves follow their magnitude curve's entry.
  connect(magnitude, &PlotInteraction::item_toggled, this, [this](QwtPlotItem* item, bool visible) {
    const auto it = phase_of_.find(item);
    if (it == phase_of_.end()) return;
    it->second->setVisible(visible);
    phase_->replot();
  });
}

void BodePlot::add_curve(const QString& name, const std::vector<double>& f, const std::vector<std::complex<double>>& v,
                         bool markers) {
  std::vector<double> db(v.size());
  for (size_t k = 0; k < v.size(); ++k) db[k] = 20.0 * std::log10(std::max(std::abs(v[k]), 1e-300));
  const auto ph = unwrapped_phase_deg(v);
  const QColor colour = curve_colour(curves_);
  QwtPlotCurve* pair[2];
  for (int which = 0; which < 2; ++which) {
    auto* c = new QwtPlotCurve(name);
    c->setRenderHint(QwtPlotItem::RenderAntialiased);
    c->setPen(QPen(colour, 1.5));
    if (markers) {
      c->setStyle(QwtPlotCurve::NoCurve);
      c->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(colour), QPen(colour), QSize(4, 4)));
    }
    c->setSamples(f.data(), which == 0 ? db.data() : ph.data(), static_cast<int>(f.size()));
    c->setItemAttribute(QwtPlotItem::Legend, which == 0);
    c->attach(which == 0 ? magnitude_ : phase_);
    pair[which] = c;
  }
  phase_of_[pair[0]] = pair[1];
  ++curves_;
  if (!f.empty()) {
    fmin_ = std::min(fmin_, f.front()), fmax_ = std::max(fmax_, f.back());
    for (QwtPlot* p : plots()) interaction_of(p)->set_home(QwtPlot::xBottom, fmin_, fmax_);
  }
  magnitude_->replot();
  phase_->replot();
}

void BodePlot::add_model(const QString& name, const lti::StateSpace& model, double fmin, double fmax, int points) {
  if (model.is_discrete()) fmax = std::min(fmax, 0.5 / model.Ts() * 0.999);
  const auto f = lti::logspace_hz(fmin, fmax, points);
  const auto r = lti::frequency_response(model, f);
  const bool mimo = model.num_inputs() > 1 || model.num_outputs() > 1;
  for (int i = 0; i < model.num_outputs(); ++i)
    for (int j = 0; j < model.num_inputs(); ++j) {
      std::vector<std::complex<double>> v(f.size());
      for (size_t k = 0; k < f.size(); ++k) v[k] = r.values[k](i, j);
      const QString label = mimo ? QString("%1: %2 \u2190 %3")
                                       .arg(name, QString::fromStdString(model.outputs()[i].name),
                                            QString::fromStdString(model.inputs()[j].name))
                                 : name;
      add_curve(label, f, v, false);
    }
}

void BodePlot::add_response(const QString& name, const std::vector<double>& f,
                            const std::vector<std::complex<double>>& v, bool markers) {
  add_curve(name, f, v, markers);
}

void BodePlot::clear() {
  for (QwtPlot* p : {magnitude_, phase_}) {
    p->detachItems(QwtPlotItem::Rtti_PlotCurve, true);
    p->replot();
  }
  phase_of_.clear();
  curves_ = 0;
  fmin_ = 1e300, fmax_ = 0;
  for (QwtPlot* p : plots()) interaction_of(p)->clear_home(QwtPlot::xBottom);
}

}  // namespace ambstudio::widgets
