#include "widgets/identification_plots.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_scale_engine.h>
#include <qwt_symbol.h>
#include <qwt_text.h>

#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "widgets/display_units.hpp"
#include "widgets/plot_style.hpp"

namespace ambstudio::widgets {
namespace {




QwtSymbol* dot(const QColor& colour, int size) {
  return new QwtSymbol(QwtSymbol::Ellipse, QBrush(colour), QPen(colour), QSize(size, size));
}

// A vertical line at x with a label at its top.
void vertical_marker(QwtPlot* plot, double x, const QString& label, const QPen& pen, Qt::Alignment alignment) {
  auto* m = new QwtPlotMarker;
  m->setLineStyle(QwtPlotMarker::VLine);
  m->setXValue(x);
  m->setLinePen(pen);
  QwtText t(label);
  t.setColor(pen.color());
  t.setBackgroundBrush(QBrush(QColor(255, 255, 255, 220)));
  m->setLabel(t);
  m->setLabelAlignment(alignment);
  m->attach(plot);
}

// ±band as two dashed lines over [x0, x1], one legend entry.
void band_lines(QwtPlot* plot, double x0, double x1, double band) {
  const QPen pen(QColor(90, 90, 90), 1.2, Qt::DashLine);
  curve(plot, "99 % band", {x0, x1}, {band, band}, pen);
  curve(plot, "−99 % band", {x0, x1}, {-band, -band}, pen, false);
}

QString name_of(const std::vector<std::string>& names, std::size_t k) { return QString::fromStdString(names[k]); }

QString percent(double value) { return QString::number(value, 'f', 2) + " %"; }

}  // namespace

SingularValuePlot::SingularValuePlot(const ident::IdentificationDiagnostics& d, QWidget* parent)
    : PlotView(parent), plot_(add_plot(this, stack_layout(this))) {
  const Eigen::Index count = d.singular_values.size();
  require(count > 0, "singular values", "the model has none (ARX): no subspace order choice to show");
  // A log axis shows no zero: exact data's rounding-level values are drawn at 1e-16 of the largest.
  const double top = d.singular_values.maxCoeff(), floor = 1e-16 * top;
  std::vector<double> kept_x, kept_y, rest_x, rest_y;
  double lowest = top;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double v = std::max(d.singular_values(k), floor);
    lowest = std::min(lowest, v);
    (k < d.order ? kept_x : rest_x).push_back(double(k + 1));
    (k < d.order ? kept_y : rest_y).push_back(v);
  }
  plot_->setAxisScaleEngine(QwtPlot::yLeft, new QwtLogScaleEngine);
  plot_->setAxisTitle(QwtPlot::xBottom, "Index n");
  plot_->setAxisTitle(QwtPlot::yLeft, "Singular value \u03c3\u2099");
  for (auto [x, y, name, colour] : {std::make_tuple(&kept_x, &kept_y, QString("retained (order %1)").arg(d.order), curve_colour(0)),
                                    std::make_tuple(&rest_x, &rest_y, QString("discarded"), QColor(150, 150, 150))}) {
    if (x->empty()) continue;
    auto* c = curve(plot_, name, *x, *y, QPen(colour, 1.5));
    c->setStyle(QwtPlotCurve::Sticks);
    c->setBaseline(lowest / 3);
    c->setSymbol(dot(colour, 8));
    c->setLegendAttribute(QwtPlotCurve::LegendShowSymbol);
  }
  const QPen chosen(QColor(200, 40, 40), 1.4, Qt::DashLine);
  vertical_marker(plot_, d.order + 0.5, QString("order %1%2").arg(d.order).arg(d.order_proposed ? " (largest gap)" : ""), chosen,
                  Qt::AlignRight | Qt::AlignTop);
  if (d.proposed_order > 0 && d.proposed_order != d.order)
    vertical_marker(plot_, d.proposed_order + 0.5, QString("largest gap: %1").arg(d.proposed_order),
                    QPen(QColor(0, 120, 60), 1.4, Qt::DotLine), Qt::AlignRight | Qt::AlignBottom);
  const QString how = d.order_proposed                 ? QString("proposed by the largest gap")
                      : d.proposed_order == d.order ? QString("chosen, as the largest gap proposes")
                                                    : QString("chosen; the largest gap proposes %1").arg(d.proposed_order);
  plot_->setTitle(QString("Singular values (%1): order %2 %3").arg(QString::fromStdString(d.method)).arg(d.order).arg(how));
  const double x_hi = double(count) + 0.5;
  plot_->setAxisScale(QwtPlot::xBottom, 0.5, x_hi, count <= 24 ? 1.0 : 0.0);
  plot_->setAxisMaxMinor(QwtPlot::xBottom, 0);
  PlotInteraction* interaction = install_interaction(plot_, {"n", ""}, {"\u03c3", ""});
  interaction->set_home(QwtPlot::xBottom, 0.5, x_hi);
  interaction->set_home(QwtPlot::yLeft, lowest / 3, top * 3);
  plot_->setAxisScale(QwtPlot::yLeft, lowest / 3, top * 3);
  plot_->replot();
}

ComparePlot::ComparePlot(const ident::IdentificationDiagnostics& d, QWidget* parent) : PlotView(parent) {
  QVBoxLayout* layout = stack_layout(this);
  const std::vector<double> t(d.time.data(), d.time.data() + d.time.size());
  const QString model = d.horizon == 0 ? QString("model (simulation)") : QString("model (%1-step prediction)").arg(d.horizon);
  for (std::size_t i = 0; i < d.outputs.size(); ++i) {
    QwtPlot* p = add_plot(this, layout, i == 0);  // the same two curves in every plot: one legend, at the top
    const DisplayScale scale = display_scale_of(i < d.output_units.size() ? d.output_units[i] : "");
    const QString name = name_of(d.outputs, i);
    p->setTitle(QString("%1: fit %2 (x0 estimated), %3 (x0 = 0), R\u00b2 %4 %")
                    .arg(name, percent(d.fit_percent(Eigen::Index(i))), percent(d.fit_percent_zero_state(Eigen::Index(i))))
                    .arg(100 * d.r2(Eigen::Index(i)), 0, 'g', 5));
    p->setAxisTitle(QwtPlot::yLeft, scale.unit.isEmpty() ? name : name + " [" + scale.unit + "]");
    std::vector<double> measured(t.size()), simulated(t.size());
    for (std::size_t k = 0; k < t.size(); ++k)
      measured[k] = scale.factor * d.measured(Eigen::Index(k), Eigen::Index(i)),
      simulated[k] = scale.factor * d.model(Eigen::Index(k), Eigen::Index(i));
    // Measured wide and light under the model, so that both show where they coincide.
    curve(p, "measured", t, measured, QPen(QColor(170, 170, 170), 3.0));
    curve(p, model, t, simulated, QPen(curve_colour(0), 1.2));
    PlotInteraction* interaction = install_interaction(p, {"t", "s"}, {name, scale.unit});
    if (t.size() > 1) {  // every plot over the whole validation time, aligned
      interaction->set_home(QwtPlot::xBottom, t.front(), t.back());
      p->setAxisScale(QwtPlot::xBottom, t.front(), t.back());
    }
    plots_.push_back(p);
  }
  if (!plots_.empty()) plots_.back()->setAxisTitle(QwtPlot::xBottom, "Time [s]");
  link_x_axes(plots_);
  for (QwtPlot* p : plots_) p->replot();
}

ResidualPlot::ResidualPlot(const ident::IdentificationDiagnostics& d, QWidget* parent)
    : PlotView(parent), auto_(nullptr), cross_(nullptr) {
  QVBoxLayout* layout = stack_layout(this);
  auto_ = add_plot(this, layout);
  cross_ = add_plot(this, layout);
  const int M = d.max_lag;
  const Eigen::Index samples = d.time.size();
  auto_->setTitle(QString("Residual autocorrelation, %1 samples, 99 % band \u00b1%2")
                      .arg(samples)
                      .arg(d.band, 0, 'g', 3));
  cross_->setTitle("Residual\u2013input cross-correlation (residual at t + \u03c4, input at t)");
  for (QwtPlot* p : {auto_, cross_}) {
    p->setAxisTitle(QwtPlot::xBottom, "Lag \u03c4 [samples]");
    p->setAxisTitle(QwtPlot::yLeft, "Correlation");
  }
  double extent = 1.5 * d.band;  // symmetric y range: the band and every correlation drawn
  std::vector<double> lags;
  for (int k = 1; k <= M; ++k) lags.push_back(k);
  for (std::size_t i = 0; i < d.autocorrelation.size(); ++i) {
    const Eigen::VectorXd& r = d.autocorrelation[i];
    std::vector<double> v(r.data() + 1, r.data() + r.size());
    for (double x : v) extent = std::max(extent, 1.1 * std::abs(x));
    auto* c = curve(auto_, name_of(d.outputs, i) + (d.white[i] ? ": white" : ": not white"), lags, v,
                    QPen(curve_colour(int(i)), 1.2));
    c->setSymbol(dot(curve_colour(int(i)), 5));
  }
  band_lines(auto_, 0.5, M + 0.5, d.band);
  auto_->setAxisScale(QwtPlot::xBottom, 0.5, M + 0.5);
  auto_->setAxisScale(QwtPlot::yLeft, -extent, extent);

  double cross_extent = 1.5 * d.band;
  std::vector<double> both;
  for (int k = -M; k <= M; ++k) both.push_back(k);
  int index = 0;
  for (std::size_t i = 0; i < d.cross_correlation.size(); ++i)
    for (std::size_t j = 0; j < d.cross_correlation[i].size(); ++j, ++index) {
      const Eigen::VectorXd& r = d.cross_correlation[i][j];
      const std::vector<double> v(r.data(), r.data() + r.size());
      for (double x : v) cross_extent = std::max(cross_extent, 1.1 * std::abs(x));
      auto* c = curve(cross_, name_of(d.outputs, i) + " \u2190 " + name_of(d.inputs, j) +
                                  (d.independent[i][j] ? ": independent" : ": correlated"),
                      both, v, QPen(curve_colour(index), 1.2));
      c->setSymbol(dot(curve_colour(index), 4));
    }
  pairs_ = index;
  layout->setStretch(0, plot_weights()[0]);
  layout->setStretch(1, plot_weights()[1]);
  band_lines(cross_, -M - 0.5, M + 0.5, d.band);
  cross_->setAxisScale(QwtPlot::xBottom, -M - 0.5, M + 0.5);
  cross_->setAxisScale(QwtPlot::yLeft, -cross_extent, cross_extent);
  PlotInteraction* a = install_interaction(auto_, {"\u03c4", ""}, {"r", ""});
  a->set_home(QwtPlot::xBottom, 0.5, M + 0.5);
  a->set_home(QwtPlot::yLeft, -extent, extent);
  PlotInteraction* c = install_interaction(cross_, {"\u03c4", ""}, {"r", ""});
  c->set_home(QwtPlot::xBottom, -M - 0.5, M + 0.5);
  c->set_home(QwtPlot::yLeft, -cross_extent, cross_extent);
  auto_->replot();
  cross_->replot();
}

}  // namespace ambstudio::widgets
