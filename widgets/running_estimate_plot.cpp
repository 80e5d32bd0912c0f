#include "widgets/running_estimate_plot.hpp"

#include <qwt_legend.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_intervalcurve.h>
#include <qwt_plot_marker.h>
#include <qwt_scale_engine.h>
#include <qwt_scale_map.h>
#include <qwt_text.h>

#include <algorithm>
#include <cmath>

#include <QVBoxLayout>

#include "widgets/plot_style.hpp"

namespace ambstudio::widgets {
namespace {

QwtPlotIntervalCurve* new_band(QwtPlot* plot) {
  auto* band = new QwtPlotIntervalCurve("95 % Clopper-Pearson");
  QColor fill = curve_colour(0);
  fill.setAlpha(60);
  band->setBrush(fill);
  band->setPen(QPen(Qt::NoPen));
  band->setStyle(QwtPlotIntervalCurve::Tube);
  band->attach(plot);
  return band;
}

QwtPlotCurve* new_estimate_curve(QwtPlot* plot) {
  auto* c = new QwtPlotCurve("estimate");
  c->setRenderHint(QwtPlotItem::RenderAntialiased);
  c->setPen(QPen(curve_colour(0), 1.6));
  c->attach(plot);
  return c;
}

QwtPlotMarker* new_stop_marker(QwtPlot* plot) {
  auto* m = new QwtPlotMarker;
  m->setLineStyle(QwtPlotMarker::VLine);
  m->setLinePen(QPen(QColor(120, 120, 120), 1.2, Qt::DashLine));
  m->setVisible(false);
  m->attach(plot);
  return m;
}

}  // namespace

RunningEstimatePlot::RunningEstimatePlot(QWidget* parent, QwtPlot::LegendPosition legend)
    : PlotView(parent), plot_(new QwtPlot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(plot_);
  apply_plot_style(plot_);
  plot_->insertLegend(new QwtLegend, legend);
  plot_->setAxisTitle(QwtPlot::xBottom, "Trials");
  band_ = new_band(plot_);
  curve_ = new_estimate_curve(plot_);
  stop_ = new_stop_marker(plot_);
  interaction_ = install_interaction(plot_, {"n", ""}, {"p", ""});
  interaction_->set_home(QwtPlot::yLeft, -0.05, 1.05);  // a probability: the whole of [0, 1], a margin
  set_form(validate::StudyForm::Lti);
}

void RunningEstimatePlot::set_form(validate::StudyForm form) {
  const bool lti = form == validate::StudyForm::Lti;
  plot_->setTitle(lti ? "Probability of instability" : "Probability of delevitation");
  plot_->setAxisTitle(QwtPlot::yLeft, lti ? "P(unstable)" : "P(delevitation)");
}

void RunningEstimatePlot::set_estimates(std::vector<validate::ProbabilityEstimate> estimates, double offset) {
  estimates_ = std::move(estimates);
  offset_ = offset;
  total_ = 0;
  stop_->setVisible(false);
  set_x_home(estimates_.empty() ? offset_ + 1 : offset_ + double(estimates_.back().trials));
  redraw();
}

void RunningEstimatePlot::start(validate::StudyForm form, std::uint64_t total) {
  set_form(form);
  estimates_.clear();
  offset_ = 0;
  total_ = total;
  stop_->setVisible(false);
  set_x_home(double(total));
  redraw();
}

void RunningEstimatePlot::append(const std::vector<validate::ProbabilityEstimate>& more) {
  if (more.empty()) return;
  estimates_.insert(estimates_.end(), more.begin(), more.end());
  redraw();
}

void RunningEstimatePlot::mark_stop(const QString& how) {
  if (estimates_.empty()) return;
  const double n = offset_ + double(estimates_.back().trials);
  stop_->setXValue(n);
  QwtText label(how + QString(" at %1 of %2 trials").arg(estimates_.back().trials).arg(total_));
  label.setColor(QColor(70, 70, 70));
  label.setBackgroundBrush(QBrush(QColor(255, 255, 255, 220)));
  stop_->setLabel(label);
  // The label on the side of the line with more room, so that it is not cut at the plot's edge: the line's
  // place across the axis as drawn (log or linear), whatever the canvas' size in pixels.
  QwtScaleMap map = plot_->canvasMap(QwtPlot::xBottom);
  map.setPaintInterval(0, 1);
  const bool left = map.transform(n) > 0.5;
  stop_->setLabelAlignment((left ? Qt::AlignLeft : Qt::AlignRight) | Qt::AlignTop);
  stop_->setVisible(true);
  plot_->replot();
}

QString RunningEstimatePlot::stop_text() const { return stop_->isVisible() ? stop_->label().text() : QString(); }

// The x home from the first trial (n = offset + 1) to `end`. Only set_estimates and start set it, so a live
// plot's appends keep the axis, and any zoom the user made while it runs. A whole study's axis is logarithmic:
// the estimate moves most over the first trials and its band narrows as 1/√n, which a linear axis of 10⁵
// trials crushes into its first pixels. A shard's is linear: its estimate restarts at its own first trial, deep
// into the study's index, where a log axis would only compress its start.
void RunningEstimatePlot::set_x_home(double end) {
  const bool log = offset_ == 0;
  const double first = offset_ + 1, last = std::max(end, log ? 2 * first : first + 1);
  if (log) plot_->setAxisScaleEngine(QwtPlot::xBottom, new QwtLogScaleEngine);
  else plot_->setAxisScaleEngine(QwtPlot::xBottom, new QwtLinearScaleEngine);
  const double ratio = std::pow(10.0, 1.0 / 12), margin = 0.03 * (last - first);  // a twelfth of a decade, 3 %
  if (log) interaction_->set_home(QwtPlot::xBottom, first / ratio, last * ratio);
  else interaction_->set_home(QwtPlot::xBottom, first - margin, last + margin);
}

void RunningEstimatePlot::redraw() {
  QVector<QPointF> p;
  QVector<QwtIntervalSample> band;
  p.reserve(int(estimates_.size()));
  band.reserve(int(estimates_.size()));
  for (const validate::ProbabilityEstimate& e : estimates_) {
    const double n = offset_ + double(e.trials);
    p.push_back(QPointF(n, e.p));
    band.push_back(QwtIntervalSample(n, e.ci95.lower, e.ci95.upper));
  }
  curve_->setSamples(p);
  band_->setSamples(band);
  plot_->replot();
  ++redraws_;
}

}  // namespace ambstudio::widgets
