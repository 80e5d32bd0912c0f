#include "app/gui/analysis_views.hpp"

#include <QLabel>
#include <QTabWidget>
#include <QVBoxLayout>

#include "app/common/discrepancy_page.hpp"
#include "app/gui/analysis_tasks.hpp"
#include "discrepancy/discrepancy_analysis.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "mu/mu_json.hpp"
#include "uncertainty/peak_envelope.hpp"
#include "validate/monte_carlo_json.hpp"
#include "ident/data_diagnosis.hpp"
#include "widgets/diagnosis_plot.hpp"
#include "widgets/monte_carlo_plot.hpp"
#include "widgets/mu_plot.hpp"
#include "widgets/weight_plot.hpp"

namespace ambstudio::gui {
namespace {

using nlohmann::json;

std::string format_of(const json& j) { return j.is_object() ? j.value("format", "") : ""; }

std::vector<double> std_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

QString number(double v, int digits = 4) { return QString::number(v, 'g', digits); }

QString mu_text(const json& r) {
  const mu::MuCurves c = mu::read_mu_curves(r, "μ result");
  QString t = QString("%1 ≤ μ ≤ %2 at %3 Hz (blocks %4); margin 1/μ = %5")
                  .arg(number(r.value("mu_lower_peak", 0.0)), number(c.peak_upper), number(c.peak_frequency_hz),
                       QString::fromStdString(c.blocks), c.margin > 0 ? number(c.margin) : QString("∞"));
  t += c.exact_margin ? QString("; exact real-parameter margin %1 (pole on the boundary at %2 Hz)")
                            .arg(number(*c.exact_margin), number(r.value("exact_crossing_frequency_hz", 0.0)))
                      : QString("; exact margin not computed (more than two or non-real blocks)");
  if (r.contains("dither"))  // a bound of the dithered μ, which may exceed the real μ's upper bound
    t += QString("\nDithered by %1 (real δ → δ + εγ, γ complex; a bound of that μ, not of the real one): "
                 "μ_dithered ≥ %2 at %3 Hz")
             .arg(number(r["dither"].get<double>()), number(r.value("mu_dithered_lower_peak", 0.0)),
                  number(r.value("dithered_lower_peak_frequency_hz", 0.0)));
  const json& v = r.value("verification", json::object());
  t += QString("\nWorst perturbation at %1 Hz puts a pole %2.")
           .arg(number(v.value("frequency_hz", 0.0)))
           .arg(v.value("verified", false) ? "on the stability boundary (verified)" : "off the boundary (not verified)");
  if (r.contains("margin_text")) t += "\n" + QString::fromStdString(r["margin_text"].get<std::string>());
  for (const json& w : r.value("warnings", json::array()))
    if (w.is_string()) t += "\nWarning: " + QString::fromStdString(w.get<std::string>());
  return t;
}

QString weights_text(const WeightStudy& s) {
  QStringList lines;
  lines << QString("%1: %2 samples, %3 peak intervals, tolerance %4 dB")
               .arg(QString::fromStdString(s.etfe.empty() ? std::string("ETFE") : s.etfe))
               .arg(s.data.frequency_hz.size())
               .arg(s.peaks)
               .arg(number(s.tol_db));
  for (const auto& f : s.fits)
    lines << QString("%1: %2 zeros, %3 poles; worst under-bound %4 dB, over-bound %5 dB (tolerance %6)")
                 .arg(QString::fromStdString(f.method))
                 .arg(f.order_num)
                 .arg(f.order_den)
                 .arg(number(f.max_under_db, 3), number(f.max_over_db, 3), f.within_tolerance ? "met" : "not met");
  return lines.join("\n");
}

QString fit_name(const WeightStudy::Fit& f) {
  return QString("%1: %2 zeros, %3 poles").arg(QString::fromStdString(f.method)).arg(f.order_num).arg(f.order_den);
}

}  // namespace

AnalysisView::AnalysisView(QWidget* parent) : ResultView(parent), text_(new QLabel), layout_(new QVBoxLayout(this)) {
  text_->setWordWrap(true);
  text_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  text_->setStyleSheet("padding:6px");
  text_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Maximum);
  layout_->setContentsMargins(0, 0, 0, 0);
  layout_->addWidget(text_);
}

QString AnalysisView::text() const { return text_->text(); }

AnalysisView* AnalysisView::of(const json& result, const std::string& where) {
  check_analysis_result(result, where);
  const std::string format = format_of(result);
  if (format == kWeightStudyFormat) return new WeightsView(result);
  if (format == validate::kMonteCarloFormat) return new MonteCarloView(result);
  if (format == ident::kDiagnosisFormat) return new DiagnosisView(result);
  if (format == discrepancy::kReportFormat) return new DiscrepancyView(result);
  return new MuView(result);
}

// ---- MuView ----

MuView::MuView(const json& result, QWidget* parent) : AnalysisView(parent), plot_(new widgets::MuPlot) {
  layout_->addWidget(plot_, 1);
  set_result(result);
}

void MuView::set_result(const json& result) {
  plot_->set_curves(mu::read_mu_curves(result, "μ result"));
  text_->setText(mu_text(result));
  result_ = result;
}

std::vector<QwtPlot*> MuView::figure_plots() const { return plot_->plots(); }

void MuView::export_data(const std::string& path) const {
  require(io::extension_of(path) == "csv", path, "μ bounds are exported as .csv (the JSON with Export entry)");
  const mu::MuCurves c = mu::read_mu_curves(result_, path);
  std::string text = "frequency_hz,mu_upper,mu_lower\n";
  for (std::size_t k = 0; k < c.frequency_hz.size(); ++k)
    text += io::format_lossless(c.frequency_hz[k]) + "," + io::format_lossless(c.upper[k]) + "," +
            io::format_lossless(c.lower[k]) + "\n";
  io::write_text_atomically(path, text);
}

// ---- WeightsView ----

WeightsView::WeightsView(const json& result, QWidget* parent) : AnalysisView(parent) { set_result(result); }

// A new plot each time (a WeightPlot only adds curves): the ETFE, its peak curve, then each fitter's weight.
void WeightsView::set_result(const json& result) {
  const WeightStudy s = read_weight_study(result, "weights result");
  auto* plot = new widgets::WeightPlot;
  const std::vector<double> f = std_vector(s.data.frequency_hz);
  plot->add_curve("ETFE", f, std_vector(uncertainty::magnitude_db(s.data)), widgets::WeightPlot::Style::Measured);
  plot->add_curve("peak curve", f, std_vector(uncertainty::peak_envelope(s.data, s.peaks).db),
                  widgets::WeightPlot::Style::Envelope);
  const Eigen::VectorXd& hz = s.data.frequency_hz;
  const std::vector<double> grid = [&] {
    std::vector<double> g(400);
    const double lo = std::log10(hz(0)), hi = std::log10(hz(hz.size() - 1));
    for (std::size_t k = 0; k < g.size(); ++k) g[k] = std::pow(10.0, lo + (hi - lo) * double(k) / double(g.size() - 1));
    return g;
  }();
  const Eigen::VectorXd grid_hz = Eigen::Map<const Eigen::VectorXd>(grid.data(), Eigen::Index(grid.size()));
  for (const auto& fit : s.fits)
    plot->add_curve(fit_name(fit), grid, std_vector(uncertainty::weight_magnitude_db(fit.weight, grid_hz)),
                    widgets::WeightPlot::Style::Weight);
  if (plot_) layout_->replaceWidget(plot_, plot), delete plot_;
  else layout_->addWidget(plot, 1);
  plot_ = plot;
  text_->setText(weights_text(s));
  result_ = result;
}

std::vector<QwtPlot*> WeightsView::figure_plots() const { return plot_->plots(); }

void WeightsView::export_data(const std::string& path) const {
  require(io::extension_of(path) == "csv", path, "weights are exported as .csv");
  const WeightStudy s = read_weight_study(result_, path);
  const Eigen::VectorXd etfe = uncertainty::magnitude_db(s.data);
  const Eigen::VectorXd peak = uncertainty::peak_envelope(s.data, s.peaks).db;
  std::vector<Eigen::VectorXd> weights;
  std::string text = "frequency_hz,etfe_db,peak_curve_db";
  for (const auto& fit : s.fits) {
    text += ",\"" + fit.method + " [dB]\"";
    weights.push_back(uncertainty::weight_magnitude_db(fit.weight, s.data.frequency_hz));
  }
  text += "\n";
  for (Eigen::Index k = 0; k < s.data.frequency_hz.size(); ++k) {
    text += io::format_lossless(s.data.frequency_hz(k)) + "," + io::format_lossless(etfe(k)) + "," + io::format_lossless(peak(k));
    for (const auto& w : weights) text += "," + io::format_lossless(w(k));
    text += "\n";
  }
  io::write_text_atomically(path, text);
}

// ---- MonteCarloView ----

MonteCarloView::MonteCarloView(const json& result, QWidget* parent)
    : AnalysisView(parent), plot_(new widgets::MonteCarloPlot) {
  layout_->addWidget(plot_, 1);
  set_result(result);
}

void MonteCarloView::set_result(const json& result) {
  const validate::MonteCarloResult r = validate::result_from_json(result, "Monte Carlo result");
  plot_->set_result(r);
  const bool lti = r.study.form == validate::StudyForm::Lti;
  text_->setText(QString("Probability of %1 %2 (seed %3)")
                     .arg(lti ? "instability" : "delevitation", QString::fromStdString(estimate_text(r.estimate)))
                     .arg(r.study.seed));
  result_ = result;
}

std::vector<QwtPlot*> MonteCarloView::figure_plots() const { return plot_->plots(); }

void MonteCarloView::export_data(const std::string& path) const {
  require(io::extension_of(path) == "csv", path, "Monte Carlo trials are exported as .csv (the JSON with Export entry)");
  const validate::MonteCarloResult r = validate::result_from_json(result_, path);
  std::string text = "trial,seed";
  for (const auto& p : r.study.parameters) text += "," + p.name;
  text += ",outcome,unstable\n";
  for (const auto& t : r.trials) {
    text += std::to_string(t.index) + "," + std::to_string(t.seed);
    for (double d : t.draw) text += "," + io::format_lossless(d);
    text += ",";
    text += validate::outcome_name(t.outcome);
    text += validate::counts_as_unstable(t.outcome) ? ",1\n" : ",0\n";
  }
  io::write_text_atomically(path, text);
}

// ---- DiagnosisView ----

DiagnosisView::DiagnosisView(const json& result, QWidget* parent) : AnalysisView(parent), plot_(new widgets::DiagnosisPlot) {
  layout_->addWidget(plot_, 1);
  set_result(result);
}

void DiagnosisView::set_result(const json& result) {
  const ident::DataDiagnosis d = ident::diagnosis_from_json(result, "diagnosis");
  plot_->set_diagnosis(d);
  QStringList lines{widgets::DiagnosisPlot::verdict_text(d)};
  lines << QString("%1: %2 samples at %3 Hz; model %4, measured on samples %5")
               .arg(QString::fromStdString(result.value("data", std::string("data"))))
               .arg(d.samples)
               .arg(number(1 / d.Ts))
               .arg(QString::fromStdString(d.linearity.description),
                    QString::fromStdString(ident::sample_range_text(d.linearity.evaluated)));
  lines << QString("Thresholds: R\u00b2 \u2265 %1, \u03b3 within 1 \u00b1 %2; run test at %3 % on %4 segments, gain window %5 samples")
               .arg(number(d.min_r2), number(d.gain_tolerance), number(100 * d.run_test.significance))
               .arg(d.run_test.segments)
               .arg(d.window);
  text_->setText(lines.join("\n"));
  result_ = result;
}

std::vector<QwtPlot*> DiagnosisView::figure_plots() const { return plot_->plots(); }

void DiagnosisView::export_data(const std::string& path) const {
  require(io::extension_of(path) == "csv", path, "windowed gains are exported as .csv (the JSON with Export entry)");
  const ident::DataDiagnosis d = ident::diagnosis_from_json(result_, path);
  std::string text = "time_s";
  for (const auto& t : d.gains) text += ",\"gain " + t.output + "/" + t.input + "\"";
  text += "\n";
  const Eigen::Index windows = d.gains.empty() ? 0 : d.gains.front().gain.size();
  for (Eigen::Index k = 0; k < windows; ++k) {
    text += io::format_lossless((double(k) + 0.5) * double(d.window) * d.Ts);
    for (const auto& t : d.gains) text += "," + io::format_lossless(t.gain(k));
    text += "\n";
  }
  io::write_text_atomically(path, text);
}

// ---- DiscrepancyView ----

DiscrepancyView::DiscrepancyView(const json& result, QWidget* parent) : AnalysisView(parent), tabs_(new QTabWidget) {
  layout_->addWidget(tabs_, 1);
  set_result(result);
}

namespace {
// "V2: NRMSE 19.1 % → 1.81 % (RMS 0.0086 → 0.00082 V)" per output, then the effects and the stop reason.
QString report_text(const reports::DiscrepancyReport& r) {
  QStringList lines;
  lines << QString("%1, validation %2: model %3")
               .arg(QString::fromStdString(r.data.empty() ? std::string("data") : r.data), QString::fromStdString(r.validate),
                    QString::fromStdString(r.model));
  for (std::size_t i = 0; i < r.outputs.size(); ++i)
    lines << QString("%1: NRMSE %2 % \u2192 %3 % (RMS %4 \u2192 %5%6)")
                 .arg(QString::fromStdString(r.outputs[i]))
                 .arg(100 * r.baseline.nrmse[i], 0, 'f', 2)
                 .arg(100 * r.final.nrmse[i], 0, 'f', 2)
                 .arg(number(r.baseline.rms[i]), number(r.final.rms[i]))
                 .arg(r.output_units[i].empty() ? QString() : " " + QString::fromStdString(r.output_units[i]));
  QStringList effects;
  for (const auto& e : r.effects)
    effects << QString("%1 at %2 (NRMSE \u00d7 %3)").arg(QString::fromStdString(e.name), QString::fromStdString(e.where), number(e.gain, 3));
  lines << (effects.isEmpty() ? QString("No effect found") : "Effects: " + effects.join(", "));
  lines << "Stopped: " + QString::fromStdString(r.stop_reason);
  return lines.join("\n");
}
}  // namespace

void DiscrepancyView::set_result(const json& result) {
  const reports::DiscrepancyReport r = reports::read_discrepancy_report(result, "discrepancy report");
  const int shown = tabs_->currentIndex();
  while (tabs_->count() > 0) {
    QWidget* w = tabs_->widget(0);
    tabs_->removeTab(0);
    delete w;
  }
  const char* titles[3] = {"Residual spectrum", "Correlations", "Validation traces"};
  for (int k = 0; k < 3; ++k)
    tabs_->addTab(reports::discrepancy_figure(reports::DiscrepancyFigure(k), r.figures).release(), titles[k]);
  tabs_->setCurrentIndex(std::max(shown, 0));
  text_->setText(report_text(r));
  result_ = result;
}

widgets::PlotView* DiscrepancyView::current() const { return static_cast<widgets::PlotView*>(tabs_->currentWidget()); }

std::vector<QwtPlot*> DiscrepancyView::figure_plots() const { return current()->plots(); }
std::vector<int> DiscrepancyView::figure_weights() const { return current()->plot_weights(); }
void DiscrepancyView::export_data(const std::string& path) const { current()->export_data(path); }

}  // namespace ambstudio::gui
