#include "widgets/time_series_plot.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include <QVBoxLayout>
#include <cmath>

#include "widgets/plot_style.hpp"

namespace ambstudio::widgets {
namespace {

QwtPlot* embed_plot(QWidget* owner) {
  auto* layout = new QVBoxLayout(owner);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* p = new QwtPlot(owner);
  apply_plot_style(p);
  layout->addWidget(p);
  return p;
}

// The unit of an axis label "Quantity [unit]", or none.
QString unit_of_label(const QString& label) {
  const int open = label.lastIndexOf('['), close = label.lastIndexOf(']');
  return open >= 0 && close > open ? label.mid(open + 1, close - open - 1) : QString();
}

QwtPlotCurve* make_curve(const QString& name, int index) {
  auto* c = new QwtPlotCurve(name);
  c->setRenderHint(QwtPlotItem::RenderAntialiased);
  c->setPen(QPen(curve_colour(index), 1.2));
  return c;
}

}  // namespace

TimeSeriesPlot::TimeSeriesPlot(const QString& title, const QString& y_label, QWidget* parent)
    : PlotView(parent), plot_(embed_plot(this)) {
  plot_->setTitle(title);
  plot_->setAxisTitle(QwtPlot::xBottom, "Time [s]");
  plot_->setAxisTitle(QwtPlot::yLeft, y_label);
  plot_->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  install_interaction(plot_, {"t", "s"}, {"", unit_of_label(y_label)});
}

void TimeSeriesPlot::add_series(const QString& name, const std::vector<double>& values, double rate_hz, double t0,
                                double scale) {
  std::vector<double> t(values.size()), v(values.size());
  for (size_t k = 0; k < values.size(); ++k) t[k] = t0 + double(k) / rate_hz, v[k] = scale * values[k];
  auto* c = make_curve(name, curves_++);
  c->setSamples(t.data(), v.data(), static_cast<int>(t.size()));
  c->attach(plot_);
  plot_->replot();
}

OrbitPlot::OrbitPlot(const std::vector<double>& x, const std::vector<double>& y, double retainer_radius, QWidget* parent)
    : PlotView(parent), plot_(embed_plot(this)) {
  plot_->setTitle("Rotor orbit");
  plot_->setAxisTitle(QwtPlot::xBottom, "x [\u00b5m]");
  plot_->setAxisTitle(QwtPlot::yLeft, "y [\u00b5m]");
  plot_->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  PlotInteraction* interaction = install_interaction(plot_, {"x", "\u00b5m"}, {"y", "\u00b5m"});
  const double r = retainer_radius * 1e6;
  std::vector<double> cx(361), cy(361);
  for (int k = 0; k <= 360; ++k) cx[k] = r * std::cos(k * M_PI / 180), cy[k] = r * std::sin(k * M_PI / 180);
  auto* circle = make_curve("retainer bearing", 6);
  circle->setPen(QPen(Qt::gray, 1.0, Qt::DashLine));
  circle->setSamples(cx.data(), cy.data(), 361);
  circle->attach(plot_);
  std::vector<double> ux(x.size()), uy(y.size());
  for (size_t k = 0; k < x.size(); ++k) ux[k] = 1e6 * x[k], uy[k] = 1e6 * y[k];
  auto* orbit = make_curve("orbit", 0);
  orbit->setSamples(ux.data(), uy.data(), static_cast<int>(ux.size()));
  orbit->attach(plot_);
  const double lim = 1.1 * r;
  interaction->set_home(QwtPlot::xBottom, -lim, lim);
  interaction->set_home(QwtPlot::yLeft, -lim, lim);
  interaction->set_equal_aspect(true);
}

}  // namespace ambstudio::widgets
