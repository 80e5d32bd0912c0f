#pragma once
// DiagnosisPlot: "Is this data LTI?" (engine/ident/data_diagnosis.hpp, reference section 3.1). Top: the
// windowed gain (3.9) of every output/input pair over time, each with its whole-record gain dashed (the
// reference of its runs), titled with the verdicts and the numbers behind them (R² (3.7), γ (3.8)). Bottom:
// the run test of every signal — the runs of each of the four moments (marker per moment) against the
// acceptance interval of its run distribution (grey bar), a rejected moment marked red. Used headless by
// `ambstudio-cli figure diagnose` and in the GUI's diagnosis view.
#include <QString>
#include <vector>

#include "ident/data_diagnosis.hpp"
#include "widgets/plot_view.hpp"

class QwtPlot;

namespace ambstudio::widgets {

class DiagnosisPlot : public PlotView {
  Q_OBJECT
 public:
  explicit DiagnosisPlot(QWidget* parent = nullptr);
  void set_diagnosis(const ident::DataDiagnosis& d);
  QwtPlot* gain_plot() const { return gain_; }
  QwtPlot* runs_plot() const { return runs_; }
  std::vector<QwtPlot*> plots() const override { return {gain_, runs_}; }
  std::vector<int> plot_weights() const override { return {3, 2}; }
  /// The verdict line of the title: "stationary: no (run test rejects y; gain not steady) · linear: no (R² 0.62, γ 1.41, given model)".
  static QString verdict_text(const ident::DataDiagnosis& d);
  /// Moments the run test rejected, over all signals (red markers).
  int rejected_moments() const { return rejected_; }

 private:
  QwtPlot* gain_;
  QwtPlot* runs_;
  PlotInteraction* gain_interaction_;
  PlotInteraction* runs_interaction_;
  int rejected_ = 0;
};

}  // namespace ambstudio::widgets
