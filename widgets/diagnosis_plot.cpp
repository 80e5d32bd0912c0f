#include "widgets/diagnosis_plot.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_intervalcurve.h>
#include <qwt_interval_symbol.h>
#include <qwt_scale_draw.h>
#include <qwt_symbol.h>

#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "widgets/plot_style.hpp"

namespace ambstudio::widgets {
namespace {

// The run-test plot's x axis: signal k at x = k, labelled by its name.
class SignalScaleDraw : public QwtScaleDraw {
 public:
  explicit SignalScaleDraw(QStringList names) : names_(std::move(names)) {}
  QwtText label(double v) const override {
    const double k = std::round(v);
    if (std::abs(v - k) > 1e-6 || k < 0 || k >= names_.size()) return QwtText();
    return QwtText(names_[int(k)]);
  }

 private:
  QStringList names_;
};

QwtPlot* styled_plot(QWidget* parent) {
  auto* p = new QwtPlot(parent);
  apply_plot_style(p);
  p->insertLegend(new QwtLegend, QwtPlot::RightLegend);
  return p;
}

QString yes_no(bool b) { return b ? "yes" : "no"; }

}  // namespace

DiagnosisPlot::DiagnosisPlot(QWidget* parent) : PlotView(parent), gain_(styled_plot(this)), runs_(styled_plot(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(gain_, 3);
  layout->addWidget(runs_, 2);
  gain_->setAxisTitle(QwtPlot::xBottom, "Time [s]");
  gain_->setAxisTitle(QwtPlot::yLeft, "Gain \u03c3(y)/\u03c3(u) (3.9)");
  runs_->setAxisTitle(QwtPlot::yLeft, "Runs");
  gain_interaction_ = install_interaction(gain_, {"t", "s"}, {"\u03b3", ""});
  runs_interaction_ = install_interaction(runs_, {"signal", ""}, {"runs", ""});
}

QString DiagnosisPlot::verdict_text(const ident::DataDiagnosis& d) {
  QStringList gammas;
  for (Eigen::Index i = 0; i < d.linearity.gain_measure.size(); ++i)
    gammas << QString::number(d.linearity.gain_measure(i), 'f', 3);
  QStringList why;
  for (const auto& s : d.signals)
    if (s.test.verdict != stats::StationarityVerdict::Stationary) why << QString::fromStdString(s.name);
  QStringList reasons;
  if (!why.isEmpty()) reasons << "run test rejects " + why.join(", ");
  if (!d.gain_steady) reasons << "gain not steady";
  QString stationary = yes_no(d.stationary);
  if (!reasons.isEmpty()) stationary += " (" + reasons.join("; ") + ")";
  const QString model = d.linearity.source == ident::ModelSource::Given ? "given" : "fitted";
  if (!d.linearity.measured)
    return QString("stationary: %1 \u00b7 linear: not measured (%2 model unstable)").arg(stationary, model);
  return QString("stationary: %1 \u00b7 linear: %2 (R\u00b2 %3, \u03b3 %4, %5 model)")
      .arg(stationary, yes_no(d.linear))
      .arg(d.linearity.r2_all, 0, 'f', 3)
      .arg(gammas.join(", "))
      .arg(model);
}

void DiagnosisPlot::set_diagnosis(const ident::DataDiagnosis& d) {
  for (QwtPlot* p : {gain_, runs_}) {
    p->detachItems(QwtPlotItem::Rtti_PlotCurve);
    p->detachItems(QwtPlotItem::Rtti_PlotIntervalCurve);
  }
  QwtText title(verdict_text(d));
  QFont font = title.font();
  font.setPointSize(11);  // the verdict line is long: keep it on one line at the default export width
  font.setBold(true);
  title.setFont(font);
  gain_->setTitle(title);

  // Top: the gain tracks over the window centres, and each whole-record gain dashed.
  const double window_s = double(d.window) * d.Ts;
  double t_end = 0, g_lo = 1e300, g_hi = -1e300;
  int colour = 0;
  for (const ident::GainTrack& t : d.gains) {
    const QColor c = curve_colour(colour++);
    QVector<QPointF> points;
    for (Eigen::Index k = 0; k < t.gain.size(); ++k) points.push_back(QPointF((double(k) + 0.5) * window_s, t.gain(k)));
    auto* curve = new QwtPlotCurve(QString("%1/%2 (%3)").arg(QString::fromStdString(t.output), QString::fromStdString(t.input),
                                                              t.steady ? "steady" : "not steady"));
    curve->setRenderHint(QwtPlotItem::RenderAntialiased);
    curve->setPen(QPen(c, 1.6));
    curve->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(c), QPen(c), QSize(4, 4)));
    curve->setLegendAttribute(QwtPlotCurve::LegendShowLine);
    curve->setLegendAttribute(QwtPlotCurve::LegendShowSymbol);
    curve->setSamples(points);
    curve->attach(gain_);
    const double end = double(t.gain.size()) * window_s;
    auto* whole = new QwtPlotCurve(QString("%1/%2 whole record").arg(QString::fromStdString(t.output), QString::fromStdString(t.input)));
    whole->setPen(QPen(c, 1.2, Qt::DashLine));
    whole->setLegendAttribute(QwtPlotCurve::LegendShowLine);
    whole->setSamples(QVector<QPointF>{{0.0, t.whole_record}, {end, t.whole_record}});
    whole->attach(gain_);
    t_end = std::max(t_end, end);
    g_lo = std::min({g_lo, t.gain.minCoeff(), t.whole_record});
    g_hi = std::max({g_hi, t.gain.maxCoeff(), t.whole_record});
  }
  if (t_end > 0) {
    const double m = g_hi > g_lo ? 0.08 * (g_hi - g_lo) : 0.05 * std::abs(g_hi) + 1e-12;
    gain_interaction_->set_home(QwtPlot::xBottom, 0, t_end);
    gain_interaction_->set_home(QwtPlot::yLeft, g_lo - m, g_hi + m);
  }

  // Bottom: runs per signal and moment against the acceptance interval.
  QStringList names;
  for (const auto& s : d.signals) names << QString::fromStdString(s.name) + (s.test.verdict == stats::StationarityVerdict::Stationary ? "" : " \u2717");
  runs_->setAxisScaleDraw(QwtPlot::xBottom, new SignalScaleDraw(names));
  runs_->setAxisMaxMinor(QwtPlot::xBottom, 0);
  QwtText runs_title(QString("Run test: %1 segments of %2 samples, \u03b1 = %3 %")
                         .arg(d.run_test.segments)
                         .arg(d.segment_samples)
                         .arg(100 * d.run_test.significance, 0, 'g', 3));
  runs_title.setFont(font);
  runs_->setTitle(runs_title);
  const QwtSymbol::Style shapes[4] = {QwtSymbol::Ellipse, QwtSymbol::Rect, QwtSymbol::Triangle, QwtSymbol::Diamond};
  QVector<QwtIntervalSample> bars;
  QVector<QPointF> per_moment[4], rejected;
  int top = 4;
  for (int s = 0; s < int(d.signals.size()); ++s)
    for (int m = 0; m < 4; ++m) {
      const stats::RunTestResult& r = d.signals[std::size_t(s)].test.tests[std::size_t(m)];
      const double x = s + (m - 1.5) * 0.16;
      per_moment[m].push_back(QPointF(x, r.count.runs));
      if (!r.stationary) rejected.push_back(QPointF(x, r.count.runs));
      if (r.interval.upper > 0) bars.push_back(QwtIntervalSample(x, r.interval.lower, r.interval.upper));
      top = std::max({top, r.count.runs, r.interval.upper});
    }
  auto* interval = new QwtPlotIntervalCurve(QString("acceptance interval"));
  interval->setStyle(QwtPlotIntervalCurve::NoCurve);
  auto* bar = new QwtIntervalSymbol(QwtIntervalSymbol::Bar);
  bar->setWidth(8);
  bar->setPen(QPen(QColor(150, 150, 150), 2));
  interval->setSymbol(bar);
  interval->setSamples(bars);
  interval->attach(runs_);
  for (int m = 0; m < 4; ++m) {
    const QColor c = curve_colour(m);
    auto* curve = new QwtPlotCurve(QString::fromUtf8(ident::moment_name(m + 1, d.run_test.kind)));
    curve->setStyle(QwtPlotCurve::NoCurve);
    curve->setSymbol(new QwtSymbol(shapes[m], QBrush(c), QPen(c.darker(130)), QSize(8, 8)));
    curve->setLegendAttribute(QwtPlotCurve::LegendShowSymbol);
    curve->setSamples(per_moment[m]);
    curve->attach(runs_);
  }
  auto* bad = new QwtPlotCurve(QString("rejected (%1)").arg(rejected.size()));
  bad->setStyle(QwtPlotCurve::NoCurve);
  bad->setSymbol(new QwtSymbol(QwtSymbol::XCross, QBrush(), QPen(QColor(210, 40, 40), 2), QSize(12, 12)));
  bad->setLegendAttribute(QwtPlotCurve::LegendShowSymbol);
  bad->setSamples(rejected);
  bad->attach(runs_);
  rejected_ = rejected.size();
  runs_interaction_->set_home(QwtPlot::xBottom, -0.5, double(d.signals.size()) - 0.5);
  runs_interaction_->set_home(QwtPlot::yLeft, 0, 1.1 * top);
  gain_->replot();
  runs_->replot();
}

}  // namespace ambstudio::widgets
