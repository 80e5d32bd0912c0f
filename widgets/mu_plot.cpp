#include "widgets/mu_plot.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_marker.h>
#include <qwt_scale_engine.h>
#include <qwt_symbol.h>
#include <qwt_text.h>

#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <utility>

#include "widgets/plot_style.hpp"

namespace ambstudio::widgets {
namespace {

QwtPlotMarker* level(QwtPlot* plot, double y, const QString& label, const QPen& pen) {
  auto* m = new QwtPlotMarker;
  m->setLineStyle(QwtPlotMarker::HLine);
  m->setYValue(y);
  m->setLinePen(pen);
  QwtText t(label);
  t.setColor(pen.color());
  m->setLabel(t);
  m->setLabelAlignment(Qt::AlignRight | Qt::AlignTop);
  m->attach(plot);
  return m;
}

// The sweep's frequency range widened by 1.5 % of its width on the log axis at each end (about 14 px of a
// 1,000 px figure), so a peak at the first or last point (DC, Nyquist) shows its whole marker.
std::pair<double, double> padded_range(double lo, double hi) {
  const double pad = std::pow(hi / lo, 0.015);
  return {lo / pad, hi * pad};
}

}  // namespace

MuPlot::MuPlot(QWidget* parent) : PlotView(parent), plot_(new QwtPlot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(plot_);
  apply_plot_style(plot_);
  plot_->setTitle("Structured singular value \u03bc");
  plot_->setAxisScaleEngine(QwtPlot::xBottom, new QwtLogScaleEngine);
  plot_->setAxisTitle(QwtPlot::xBottom, "Frequency [Hz]");
  plot_->setAxisTitle(QwtPlot::yLeft, "\u03bc");
  plot_->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  interaction_ = install_interaction(plot_, {"f", "Hz"}, {"\u03bc", ""});
}

void MuPlot::set_curves(const mu::MuCurves& c) {
  plot_->detachItems(QwtPlotItem::Rtti_PlotItem, true);
  apply_plot_style(plot_);
  // A log axis has no 0 Hz: DC is drawn at the lowest positive frequency of the sweep.
  double fpos = 0;
  for (double f : c.frequency_hz)
    if (f > 0) fpos = fpos > 0 ? std::min(fpos, f) : f;
  if (!(fpos > 0)) fpos = 1e-3;
  std::vector<double> f;
  for (double x : c.frequency_hz) f.push_back(x > 0 ? x : fpos);
  curve(plot_, "upper bound", f, c.upper, QPen(curve_colour(0), 2.0));
  curve(plot_, "lower bound", f, c.lower, QPen(curve_colour(1), 1.6, Qt::DashLine));
  if (!c.dithered_lower.empty())  // a bound of the dithered μ, not of the real one: drawn apart, dotted
    curve(plot_, QString("dithered lower bound (\u03b5 = %1)").arg(c.dither, 0, 'g', 3), f, c.dithered_lower,
          QPen(curve_colour(3), 1.4, Qt::DotLine));

  // The exact margin's level hides μ = 1's label where the two (nearly) coincide, as they should.
  const bool exact_at_one = c.exact_margin && *c.exact_margin > 0 && std::abs(1.0 / *c.exact_margin - 1.0) < 0.03;
  level(plot_, 1.0, exact_at_one ? "" : "\u03bc = 1", QPen(QColor(120, 120, 120), 1.0, Qt::DotLine));
  if (c.exact_margin && *c.exact_margin > 0)
    level(plot_, 1.0 / *c.exact_margin, QString("1 / exact margin = %1").arg(1.0 / *c.exact_margin, 0, 'g', 4),
          QPen(QColor(0, 130, 60), 1.4, Qt::DashDotLine));

  auto* peak = new QwtPlotMarker;
  peak->setValue(c.peak_frequency_hz > 0 ? c.peak_frequency_hz : fpos, c.peak_upper);
  peak->setSymbol(new QwtSymbol(QwtSymbol::Diamond, QBrush(curve_colour(0)), QPen(Qt::black), QSize(10, 10)));
  QString text = QString("peak %1 at %2\nmargin 1/\u03bc = %3")
                     .arg(c.peak_upper, 0, 'g', 4)
                     .arg(c.peak_frequency_hz > 0 ? QString::number(c.peak_frequency_hz, 'g', 4) + " Hz" : QString("DC"))
                     .arg(c.margin, 0, 'g', 4);
  if (c.exact_margin) text += QString("\nexact margin %1").arg(*c.exact_margin, 0, 'g', 4);
  QwtText label(text);
  label.setBackgroundBrush(QBrush(QColor(255, 255, 255, 220)));
  peak->setLabel(label);
  peak->setLabelAlignment(c.peak_frequency_hz > f[f.size() / 2] ? Qt::AlignLeft | Qt::AlignBottom : Qt::AlignRight | Qt::AlignBottom);
  peak->attach(plot_);

  double top = 1.0;
  for (double u : c.upper) top = std::max(top, u);
  for (double d : c.dithered_lower) top = std::max(top, d);
  plot_->setAxisScale(QwtPlot::yLeft, 0.0, 1.15 * top);
  const auto [f_lo, f_hi] = padded_range(f.front(), f.back());
  interaction_->set_home(QwtPlot::xBottom, f_lo, f_hi);
  interaction_->set_home(QwtPlot::yLeft, 0.0, 1.15 * top);
  plot_->setTitle(QString("Structured singular value \u03bc (blocks %1)").arg(QString::fromStdString(c.blocks)));
  plot_->replot();
}

}  // namespace ambstudio::widgets
