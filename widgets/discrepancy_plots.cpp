#include "widgets/discrepancy_plots.hpp"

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

// The two sides in every plot of this kind: the baseline's residual orange and dashed, the augmented model's
// blue and solid, so that "before" and "after" read the same across the three figures.
const QColor kBefore = curve_colour(1), kAfter = curve_colour(0);
constexpr double kBand99 = 2.5758;  // two-sided 99 % quantile of the normal distribution




QwtText small_title(const QString& text) {
  QwtText t(text);
  QFont f = t.font();
  f.setPointSize(10);
  f.setBold(true);
  t.setFont(f);
  return t;
}

QString name_of(const std::string& s) { return QString::fromStdString(s); }
QString percent(double fraction) { return QString::number(100 * fraction, 'f', 2) + " %"; }

QString effects_text(const DiscrepancyFigureData& d) {
  if (d.effects.empty()) return "no effect added";
  QStringList names;
  for (const std::string& e : d.effects) names << name_of(e);
  return names.join(", ");
}

// ---- spectrum ----

// 10 log10 of a PSD in display units² / Hz; zeros (an exact residual) at 300 dB under the largest value, so
// that the axis keeps a finite range.
std::vector<double> decibels(const std::vector<double>& psd, double factor) {
  double top = 0;
  for (double v : psd) top = std::max(top, v);
  const double floor = top > 0 ? top * 1e-30 : 1e-300;
  std::vector<double> db(psd.size());
  for (std::size_t k = 0; k < psd.size(); ++k) db[k] = 10 * std::log10(std::max(psd[k], floor) * factor * factor);
  return db;
}

// The PSD's value (dB) at the bin nearest to f.
double db_at(const std::vector<double>& f, const std::vector<double>& db, double hz) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < f.size(); ++k)
    if (std::abs(f[k] - hz) < std::abs(f[best] - hz)) best = k;
  return db[best];
}

struct SpectrumSide {
  std::vector<double> f, db;
};

// The positive frequencies only (a log axis has no 0 Hz).
SpectrumSide positive_part(const ResidualSideData& s, double factor, const std::string& output, const char* side) {
  require(!s.psd.empty() && s.psd.size() == s.psd_frequency_hz.size(), output + " " + side,
          "the residual's PSD is missing or its frequencies and values differ in count");
  const std::vector<double> all = decibels(s.psd, factor);
  SpectrumSide out;
  for (std::size_t k = 0; k < s.psd.size(); ++k)
    if (s.psd_frequency_hz[k] > 0) out.f.push_back(s.psd_frequency_hz[k]), out.db.push_back(all[k]);
  require(!out.f.empty(), output + " " + side, "the residual's PSD has no positive frequency");
  return out;
}

// Peaks of one side as two symbol curves (input-coherent or not, so that the legend says which is which) and
// a frequency label over each.
int mark_peaks(QwtPlot* plot, const ResidualSideData& s, const SpectrumSide& spectrum, const QColor& colour,
               const QString& side) {
  std::vector<double> fx[2], fy[2];
  for (const ResidualPeakMark& p : s.peaks) {
    if (p.frequency_hz <= 0) continue;
    const double y = db_at(spectrum.f, spectrum.db, p.frequency_hz);
    fx[p.input_coherent].push_back(p.frequency_hz), fy[p.input_coherent].push_back(y);
    auto* label = new QwtPlotMarker;
    label->setValue(p.frequency_hz, y);
    QwtText t(QString("%1 Hz").arg(p.frequency_hz, 0, 'g', 4));
    t.setColor(colour.darker(140));
    QFont f = t.font();
    f.setPointSize(8);
    t.setFont(f);
    label->setLabel(t);
    label->setLabelAlignment(Qt::AlignTop | Qt::AlignHCenter);
    label->setSpacing(8);
    label->attach(plot);
  }
  const char* names[2] = {"peak (not input-coherent: periodic disturbance)", "peak (input-coherent: resonance)"};
  const QwtSymbol::Style shapes[2] = {QwtSymbol::Diamond, QwtSymbol::Triangle};
  for (int k = 0; k < 2; ++k) {
    if (fx[k].empty()) continue;
    auto* c = curve(plot, side + " " + names[k], fx[k], fy[k], QPen(colour));
    c->setStyle(QwtPlotCurve::NoCurve);
    c->setSymbol(new QwtSymbol(shapes[k], QBrush(colour), QPen(colour.darker(150), 1), QSize(10, 10)));
    c->setLegendAttribute(QwtPlotCurve::LegendShowSymbol);
  }
  return int(fx[0].size() + fx[1].size());
}

// ---- correlations ----

std::vector<double> lag_axis(int from, int to) {
  std::vector<double> lags;
  for (int k = from; k <= to; ++k) lags.push_back(k);
  return lags;
}

void band_lines(QwtPlot* plot, double x0, double x1, double band, const QString& name) {
  const QPen pen(QColor(90, 90, 90), 1.2, Qt::DotLine);
  curve(plot, name, {x0, x1}, {band, band}, pen);
  curve(plot, name, {x0, x1}, {-band, -band}, pen, false);
}

QString whiteness_text(const ResidualSideData& s) {
  return QString("%1 (portmanteau %2 %3 %4)")
      .arg(s.white ? "white" : "not white")
      .arg(s.portmanteau, 0, 'g', 4)
      .arg(s.white ? "\u2264" : ">")
      .arg(s.portmanteau_threshold, 0, 'g', 4);
}

QString independence_text(const InputCorrelationMark& m) {
  return QString("%1 (peak %2 at lag %3)").arg(m.significant ? "correlated" : "independent").arg(m.peak, 0, 'g', 3).arg(m.lag);
}

}  // namespace

ResidualSpectrumPlot::ResidualSpectrumPlot(const DiscrepancyFigureData& d, QWidget* parent) : PlotView(parent) {
  QVBoxLayout* layout = stack_layout(this);
  for (const DiscrepancyOutputData& o : d.outputs) {
    const DisplayScale scale = display_scale_of(o.unit);
    const SpectrumSide before = positive_part(o.before, scale.factor, o.name, "before");
    const SpectrumSide after = positive_part(o.after, scale.factor, o.name, "after");
    QwtPlot* p = add_plot(this, layout);
    p->setTitle(small_title(QString("%1: residual spectrum, NRMSE %2 \u2192 %3")
                                .arg(name_of(o.name), percent(o.baseline_nrmse), percent(o.final_nrmse))));
    p->setAxisScaleEngine(QwtPlot::xBottom, new QwtLogScaleEngine);
    p->setAxisTitle(QwtPlot::yLeft, scale.unit.isEmpty() ? QString("PSD [dB re 1/Hz]")
                                                         : QString("PSD [dB re 1 %1\u00b2/Hz]").arg(scale.unit));
    curve(p, "before: baseline model", before.f, before.db, QPen(kBefore, 1.3, Qt::DashLine));
    curve(p, "after: augmented model (" + effects_text(d) + ")", after.f, after.db, QPen(kAfter, 1.3));
    peak_marks_ += mark_peaks(p, o.before, before, kBefore, "before");
    peak_marks_ += mark_peaks(p, o.after, after, kAfter, "after");
    const double f_lo = std::min(before.f.front(), after.f.front()), f_hi = std::max(before.f.back(), after.f.back());
    double y_lo = 1e300, y_hi = -1e300;
    for (const auto* s : {&before, &after})
      for (double v : s->db) y_lo = std::min(y_lo, v), y_hi = std::max(y_hi, v);
    PlotInteraction* interaction = install_interaction(p, {"f", "Hz"}, {"", "dB"});
    interaction->set_home(QwtPlot::xBottom, f_lo, f_hi);
    // Room above the highest peak for its label.
    interaction->set_home(QwtPlot::yLeft, y_lo - 3, y_hi + 0.12 * std::max(y_hi - y_lo, 10.0));
    plots_.push_back(p);
  }
  require(!plots_.empty(), "residual spectrum", "the report has no outputs");
  plots_.back()->setAxisTitle(QwtPlot::xBottom, "Frequency [Hz]");
  link_x_axes(plots_);
  for (QwtPlot* p : plots_) p->replot();
}

ResidualCorrelationPlot::ResidualCorrelationPlot(const DiscrepancyFigureData& d, QWidget* parent) : PlotView(parent) {
  QVBoxLayout* layout = stack_layout(this);
  for (const DiscrepancyOutputData& o : d.outputs) {
    const std::string out = o.name;
    const std::size_t auto_size = o.before.autocorrelation.size();
    require(auto_size >= 2 && o.after.autocorrelation.size() == auto_size, out,
            "the autocorrelations before and after must have the same lags 0 … M, M ≥ 1");
    const int M = int(auto_size) - 1;
    for (const ResidualSideData* s : {&o.before, &o.after}) {
      require(s->cross_correlation.size() == d.inputs.size() && s->inputs.size() == d.inputs.size(), out,
              "expected one cross-correlation per input");
      for (const auto& c : s->cross_correlation)
        require(c.size() == std::size_t(2 * M + 1), out, "a cross-correlation does not have the lags −M … M");
      require(s->samples > 0, out, "the residual's sample count must be positive");
    }
    const double band_before = kBand99 / std::sqrt(double(o.before.samples));
    const double band_after = kBand99 / std::sqrt(double(o.after.samples));
    band_ = band_before;

    QwtPlot* a = add_plot(this, layout);
    a->setTitle(small_title(QString("%1: residual autocorrelation, %2 samples").arg(name_of(out)).arg(o.before.samples)));
    double extent = 1.5 * std::max(band_before, band_after);
    const std::vector<double> lags = lag_axis(1, M);
    const std::pair<const ResidualSideData*, bool> sides[2] = {{&o.before, true}, {&o.after, false}};
    for (const auto& [s, before] : sides) {
      const std::vector<double> v(s->autocorrelation.begin() + 1, s->autocorrelation.end());
      for (double x : v) extent = std::max(extent, 1.1 * std::abs(x));
      const QColor c = before ? kBefore : kAfter;
      auto* line = curve(a, QString("%1: %2").arg(before ? "before" : "after", whiteness_text(*s)), lags, v,
                         QPen(c, 1.2, before ? Qt::DashLine : Qt::SolidLine));
      line->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(c), QPen(c), QSize(4, 4)));
    }
    const QString band_name = QString("99 % band \u00b1%1").arg(band_before, 0, 'g', 3);
    band_lines(a, 0.5, M + 0.5, band_before, band_name);
    if (std::abs(band_after - band_before) > 1e-12 * band_before)
      band_lines(a, 0.5, M + 0.5, band_after, QString("99 % band after \u00b1%1").arg(band_after, 0, 'g', 3));
    a->setAxisTitle(QwtPlot::yLeft, "Correlation");
    PlotInteraction* ia = install_interaction(a, {"\u03c4", ""}, {"r", ""});
    ia->set_home(QwtPlot::xBottom, 0.5, M + 0.5);
    ia->set_home(QwtPlot::yLeft, -extent, extent);
    plots_.push_back(a);

    QwtPlot* x = add_plot(this, layout);
    x->setTitle(small_title(QString("%1: residual\u2013input cross-correlation (residual at t + \u03c4, input at t)").arg(name_of(out))));
    double cross_extent = 1.5 * std::max(band_before, band_after);
    const std::vector<double> both = lag_axis(-M, M);
    for (std::size_t j = 0; j < d.inputs.size(); ++j)
      for (const auto& [s, before] : sides) {
        const std::vector<double>& v = s->cross_correlation[j];
        for (double r : v) cross_extent = std::max(cross_extent, 1.1 * std::abs(r));
        // One input: the sides' colours; several: a colour per input, the side by the line style.
        const QColor c = d.inputs.size() == 1 ? (before ? kBefore : kAfter) : curve_colour(int(j));
        auto* line = curve(x, QString("%1 \u2190 %2: %3").arg(before ? "before" : "after", name_of(d.inputs[j]), independence_text(s->inputs[j])),
                           both, v, QPen(c, 1.2, before ? Qt::DashLine : Qt::SolidLine));
        line->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(c), QPen(c), QSize(3, 3)));
      }
    band_lines(x, -M - 0.5, M + 0.5, band_before, band_name);
    x->setAxisTitle(QwtPlot::yLeft, "Correlation");
    PlotInteraction* ix = install_interaction(x, {"\u03c4", ""}, {"r", ""});
    ix->set_home(QwtPlot::xBottom, -M - 0.5, M + 0.5);
    ix->set_home(QwtPlot::yLeft, -cross_extent, cross_extent);
    plots_.push_back(x);
  }
  require(!plots_.empty(), "residual correlations", "the report has no outputs");
  for (QwtPlot* p : plots_) p->setAxisTitle(QwtPlot::xBottom, "Lag \u03c4 [samples]");
  for (QwtPlot* p : plots_) p->replot();
}

DiscrepancyTracePlot::DiscrepancyTracePlot(const DiscrepancyFigureData& d, QWidget* parent) : PlotView(parent) {
  QVBoxLayout* layout = stack_layout(this);
  for (const DiscrepancyOutputData& o : d.outputs) {
    const std::size_t n = o.measured.size();
    require(n >= 2 && o.baseline.size() == n && o.final.size() == n, o.name,
            "the measured, baseline and final traces must have the same length (at least 2 samples)");
    const DisplayScale scale = display_scale_of(o.unit);
    const std::size_t skip = std::min<std::size_t>(std::size_t(std::max(0L, d.skipped_start_up)), n - 1);
    // The detail: kDetail samples about the largest baseline error of the scored part, where the difference
    // the effects make shows sample by sample (a whole part of 10⁴ samples is a solid band).
    constexpr std::size_t kDetail = 300;
    std::size_t worst = skip;
    for (std::size_t k = skip; k < n; ++k)
      if (std::abs(o.measured[k] - o.baseline[k]) > std::abs(o.measured[worst] - o.baseline[worst])) worst = k;
    const std::size_t width = std::min(kDetail, n - skip);
    const std::size_t from = std::clamp(worst >= width / 2 ? worst - width / 2 : 0, skip, n - width);
    const QString name = name_of(o.name);
    const QString axis = scale.unit.isEmpty() ? name : name + " [" + scale.unit + "]";
    for (const bool detail : {false, true}) {
      const std::size_t first = detail ? from : 0, count = detail ? width : n;
      std::vector<double> t(count), measured(count), baseline(count), final(count);
      for (std::size_t k = 0; k < count; ++k) {
        t[k] = double(first + k) * d.Ts;
        measured[k] = scale.factor * o.measured[first + k];
        baseline[k] = scale.factor * o.baseline[first + k];
        final[k] = scale.factor * o.final[first + k];
      }
      QwtPlot* p = add_plot(this, layout);
      p->setTitle(small_title(detail ? QString("%1: detail about the largest baseline error, t = %2 \u2026 %3 s")
                                           .arg(name)
                                           .arg(t.front(), 0, 'g', 5)
                                           .arg(t.back(), 0, 'g', 5)
                                     : QString("%1 on the validation part: NRMSE %2 (baseline) \u2192 %3 (final)")
                                           .arg(name, percent(o.baseline_nrmse), percent(o.final_nrmse))));
      p->setAxisTitle(QwtPlot::yLeft, axis);
      // Measured wide and light under the models, so that all three show where they coincide.
      curve(p, "measured", t, measured, QPen(QColor(170, 170, 170), 3.0), !detail);
      curve(p, "baseline model", t, baseline, QPen(kBefore, 1.1), !detail);
      curve(p, QString("final model (%1)").arg(effects_text(d)), t, final, QPen(kAfter, 1.1), !detail);
      if (!detail && skip > 0) {
        auto* m = new QwtPlotMarker;
        m->setLineStyle(QwtPlotMarker::VLine);
        m->setXValue(double(skip) * d.Ts);
        m->setLinePen(QPen(QColor(120, 120, 120), 1.0, Qt::DashDotLine));
        QwtText label("\u2190 start-up, not scored");
        label.setColor(QColor(90, 90, 90));
        label.setBackgroundBrush(QBrush(QColor(255, 255, 255, 220)));
        m->setLabel(label);
        m->setLabelAlignment(Qt::AlignRight | Qt::AlignTop);
        m->attach(p);
      }
      PlotInteraction* interaction = install_interaction(p, {"t", "s"}, {name, scale.unit});
      interaction->set_home(QwtPlot::xBottom, t.front(), t.back());
      p->setAxisTitle(QwtPlot::xBottom, "Time from the validation part's first sample [s]");
      plots_.push_back(p);
    }
  }
  require(!plots_.empty(), "validation traces", "the report has no outputs");
  for (QwtPlot* p : plots_) p->replot();
}

}  // namespace ambstudio::widgets
