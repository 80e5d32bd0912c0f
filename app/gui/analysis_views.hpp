#pragma once
// The views of Analysis entries (issue 13), chosen by their result's "format":
//  - MuView (ambstudio.mu/1): μ's bounds over frequency (widgets::MuPlot) under a read-out of the peak, the
//    margin 1/μ, the exact real-parameter margin, the verification of the worst perturbation and the warnings.
//  - WeightsView (ambstudio.weight-study/1, analysis_tasks.hpp): the ETFE, its peak curve and the weight of
//    each fitter (widgets::WeightPlot), with their orders and worst under- and over-bound.
//  - MonteCarloView (ambstudio.montecarlo/1): the running estimate with its band and the draws by outcome
//    (widgets::MonteCarloPlot), under the estimate and its 95 % Clopper–Pearson interval.
//  - DiagnosisView (ambstudio.diagnosis/1): "Is this data LTI?" — the verdicts and the numbers behind them
//    over the windowed gain and the run test (widgets::DiagnosisPlot).
//  - DiscrepancyView (ambstudio.discrepancy/1): residual → effect — the errors before and after and the effects
//    found over tabs of the residual spectrum, correlations and validation traces (widgets/discrepancy_plots.hpp).
// Each can be shown a new result of its format (a re-fit at another tolerance redraws the open view).
#include <nlohmann/json.hpp>

#include "app/gui/result_views.hpp"

class QLabel;
class QTabWidget;
class QVBoxLayout;

namespace ambstudio::widgets {
class MuPlot;
class WeightPlot;
class MonteCarloPlot;
class DiagnosisPlot;
class PlotView;
}

namespace ambstudio::gui {

class AnalysisView : public ResultView {
  Q_OBJECT
 public:
  /// The view for `result`'s format; InvalidInput (naming `where`) for a format no view draws or a result
  /// that does not read.
  static AnalysisView* of(const nlohmann::json& result, const std::string& where = "result");
  /// Redraws with a result of the same format. Throws InvalidInput.
  virtual void set_result(const nlohmann::json& result) = 0;
  /// The read-out above the plot.
  QString text() const;

 protected:
  explicit AnalysisView(QWidget* parent = nullptr);
  QLabel* text_;
  QVBoxLayout* layout_;
};

class MuView : public AnalysisView {
  Q_OBJECT
 public:
  explicit MuView(const nlohmann::json& result, QWidget* parent = nullptr);
  void set_result(const nlohmann::json& result) override;
  std::vector<QwtPlot*> figure_plots() const override;
  /// CSV: frequency_hz, mu_upper, mu_lower (the sweep's points, refined ones included).
  void export_data(const std::string& path) const override;
  widgets::MuPlot* plot() const { return plot_; }

 private:
  nlohmann::json result_;
  widgets::MuPlot* plot_;
};

class WeightsView : public AnalysisView {
  Q_OBJECT
 public:
  explicit WeightsView(const nlohmann::json& result, QWidget* parent = nullptr);
  void set_result(const nlohmann::json& result) override;
  std::vector<QwtPlot*> figure_plots() const override;
  /// CSV: frequency_hz, etfe_db, peak_curve_db, then each weight's magnitude in dB, at the ETFE's frequencies.
  void export_data(const std::string& path) const override;
  widgets::WeightPlot* plot() const { return plot_; }

 private:
  nlohmann::json result_;
  widgets::WeightPlot* plot_ = nullptr;
};

class MonteCarloView : public AnalysisView {
  Q_OBJECT
 public:
  explicit MonteCarloView(const nlohmann::json& result, QWidget* parent = nullptr);
  void set_result(const nlohmann::json& result) override;
  std::vector<QwtPlot*> figure_plots() const override;
  std::vector<int> figure_weights() const override { return {1, 1}; }
  /// CSV: trial, seed, one column per drawn parameter, outcome (its name), unstable (0/1).
  void export_data(const std::string& path) const override;
  widgets::MonteCarloPlot* plot() const { return plot_; }

 private:
  nlohmann::json result_;
  widgets::MonteCarloPlot* plot_;
};

class DiagnosisView : public AnalysisView {
  Q_OBJECT
 public:
  explicit DiagnosisView(const nlohmann::json& result, QWidget* parent = nullptr);
  void set_result(const nlohmann::json& result) override;
  std::vector<QwtPlot*> figure_plots() const override;
  std::vector<int> figure_weights() const override { return {3, 2}; }
  /// CSV: time_s (window centres), then the windowed gain of each output/input pair.
  void export_data(const std::string& path) const override;
  widgets::DiagnosisPlot* plot() const { return plot_; }

 private:
  nlohmann::json result_;
  widgets::DiagnosisPlot* plot_;
};

class DiscrepancyView : public AnalysisView {
  Q_OBJECT
 public:
  explicit DiscrepancyView(const nlohmann::json& result, QWidget* parent = nullptr);
  void set_result(const nlohmann::json& result) override;
  /// The plots of the tab shown (spectrum, correlations or traces).
  std::vector<QwtPlot*> figure_plots() const override;
  std::vector<int> figure_weights() const override;
  /// CSV of the tab shown: every curve's samples (widgets::PlotView::export_data).
  void export_data(const std::string& path) const override;
  QTabWidget* tabs() const { return tabs_; }

 private:
  widgets::PlotView* current() const;
  nlohmann::json result_;
  QTabWidget* tabs_;
};

}  // namespace ambstudio::gui
