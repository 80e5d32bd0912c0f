#include "widgets/monte_carlo_plot.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_symbol.h>

#include <QVBoxLayout>
#include <algorithm>

#include "widgets/display_units.hpp"
#include "widgets/plot_style.hpp"
#include "widgets/running_estimate_plot.hpp"

namespace ambstudio::widgets {
namespace {

QwtPlot* styled_plot(QWidget* parent, const QString& title) {
  auto* p = new QwtPlot(parent);
  apply_plot_style(p);
  p->setTitle(title);
  p->insertLegend(new QwtLegend, QwtPlot::RightLegend);
  return p;
}

// A drawn parameter's axis: its name and display unit ("kd [A s/m]", "delta1"), and the SI → display factor.
struct ParameterAxis {
  QString label;
  double factor = 1;
};
ParameterAxis axis_of(const validate::DrawnParameter& p) {
  const DisplayScale d = display_scale_of(p.unit == "1" ? "" : p.unit);
  const QString name = QString::fromStdString(p.name);
  return {d.unit.isEmpty() ? name : name + " [" + d.unit + "]", d.factor};
}

// Sets the x and y home of `interaction` to the data's range with a margin.
void home_of(PlotInteraction* interaction, double x0, double x1, double y0, double y1) {
  const double mx = x1 > x0 ? 0.03 * (x1 - x0) : 1, my = y1 > y0 ? 0.05 * (y1 - y0) : 1;
  interaction->set_home(QwtPlot::xBottom, x0 - mx, x1 + mx);
  interaction->set_home(QwtPlot::yLeft, y0 - my, y1 + my);
}

}  // namespace

MonteCarloPlot::MonteCarloPlot(QWidget* parent)
    : PlotView(parent), estimate_(new RunningEstimatePlot(this)), draws_(styled_plot(this, "Drawn parameters")) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(estimate_);
  layout->addWidget(draws_);
  draws_interaction_ = install_interaction(draws_, {"x", ""}, {"y", ""});
  // A double-click or Home on the estimate resets both plots, as on the draws (PlotView::reset_view).
  connect(interaction_of(estimate_->plot()), &PlotInteraction::reset_requested, this, &PlotView::reset_view);
}

QwtPlot* MonteCarloPlot::estimate_plot() const { return estimate_->plot(); }

void MonteCarloPlot::set_result(const validate::MonteCarloResult& r) {
  draws_->detachItems(QwtPlotItem::Rtti_PlotCurve);
  const bool lti = r.study.form == validate::StudyForm::Lti;
  const QString failed = lti ? "unstable" : "delevitated", held = lti ? "stable" : "levitated";

  // Top: p̂(n) and its band. The trials' index is their place in the study; a shard's start there.
  const double offset = r.trials.empty() ? 0.0 : double(r.trials.front().index);
  estimate_->set_form(r.study.form);
  estimate_->set_estimates(validate::running_estimate(r.trials), offset);

  // Bottom: the draws by outcome.
  const bool pair = r.study.parameters.size() >= 2;
  const ParameterAxis ay = axis_of(r.study.parameters.at(pair ? 1 : 0));
  const ParameterAxis ax = pair ? axis_of(r.study.parameters[0]) : ParameterAxis{"Trial", 1};
  draws_->setAxisTitle(QwtPlot::xBottom, ax.label);
  draws_->setAxisTitle(QwtPlot::yLeft, ay.label);
  QVector<QPointF> points[2];
  for (const validate::Trial& t : r.trials)
    points[validate::counts_as_unstable(t.outcome)].push_back(
        QPointF(pair ? ax.factor * t.draw[0] : double(t.index), ay.factor * t.draw[pair ? 1 : 0]));
  const QColor colours[2] = {QColor(40, 110, 200), QColor(210, 50, 40)};
  const QString names[2] = {held, failed};
  for (int k = 0; k < 2; ++k) {
    auto* c = new QwtPlotCurve(names[k] + " (" + QString::number(points[k].size()) + ")");
    c->setStyle(QwtPlotCurve::NoCurve);
    c->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(colours[k]), QPen(colours[k].darker(130)), QSize(5, 5)));
    c->setSamples(points[k]);
    c->setLegendAttribute(QwtPlotCurve::LegendShowSymbol);
    c->attach(draws_);
    counts_[std::size_t(k)] = points[k].size();
  }
  const auto& py = r.study.parameters.at(pair ? 1 : 0);
  const double x0 = pair ? ax.factor * r.study.parameters[0].low : offset;
  const double x1 = pair ? ax.factor * r.study.parameters[0].high : (r.trials.empty() ? offset + 1 : double(r.trials.back().index));
  home_of(draws_interaction_, x0, x1, ay.factor * py.low, ay.factor * py.high);
  draws_->replot();
}

}  // namespace ambstudio::widgets
