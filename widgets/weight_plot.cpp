#include "widgets/weight_plot.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_scale_engine.h>
#include <qwt_symbol.h>

#include <QVBoxLayout>
#include <algorithm>

#include "widgets/plot_style.hpp"

namespace ambstudio::widgets {

WeightPlot::WeightPlot(QWidget* parent) : PlotView(parent), plot_(new QwtPlot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(plot_);
  apply_plot_style(plot_);
  plot_->setTitle("Uncertainty weight");
  plot_->setAxisScaleEngine(QwtPlot::xBottom, new QwtLogScaleEngine);
  plot_->setAxisTitle(QwtPlot::xBottom, "Frequency [Hz]");
  plot_->setAxisTitle(QwtPlot::yLeft, "Magnitude [dB]");
  plot_->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  interaction_ = install_interaction(plot_, {"f", "Hz"}, {"", "dB"});
}

void WeightPlot::add_curve(const QString& name, const std::vector<double>& f, const std::vector<double>& db, Style style) {
  auto* c = new QwtPlotCurve(name);
  c->setRenderHint(QwtPlotItem::RenderAntialiased);
  if (style == Style::Measured) {
    const QColor grey(110, 110, 110);
    c->setStyle(QwtPlotCurve::NoCurve);
    c->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(grey), QPen(grey), QSize(3, 3)));
  } else if (style == Style::Envelope) {
    c->setPen(QPen(QColor(150, 150, 150), 1.2));
  } else {
    c->setPen(QPen(curve_colour(colours_++), 2.0, style == Style::Scaled ? Qt::DashLine : Qt::SolidLine));
  }
  c->setSamples(f.data(), db.data(), static_cast<int>(f.size()));
  c->attach(plot_);
  ++curves_;
  if (!f.empty()) {
    fmin_ = std::min(fmin_, f.front()), fmax_ = std::max(fmax_, f.back());
    interaction_->set_home(QwtPlot::xBottom, fmin_, fmax_);
  }
  plot_->replot();
}

}  // namespace ambstudio::widgets
