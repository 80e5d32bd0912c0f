#pragma once
// MonteCarloPlot: a Monte Carlo study of engine/validate (reference section 4.5, table 5.1). Top: the
// running estimate of the probability of instability (or delevitation) over the trial count, with its 95 %
// Clopper–Pearson band, settling as trials accumulate (RunningEstimatePlot, which the Monte Carlo dock also
// shows live while a study runs). Bottom: the drawn parameter values coloured by outcome
// — the first two parameters against each other, or the only one against the trial index — which shows
// where in the perturbation range the loop fails.
#include <vector>

#include "validate/monte_carlo.hpp"
#include "widgets/plot_view.hpp"

class QwtPlot;

namespace ambstudio::widgets {

class RunningEstimatePlot;

class MonteCarloPlot : public PlotView {
  Q_OBJECT
 public:
  explicit MonteCarloPlot(QWidget* parent = nullptr);
  /// Draws `result` (its trials in index order); a GUI may call it again as trials arrive.
  void set_result(const validate::MonteCarloResult& result);
  QwtPlot* estimate_plot() const;
  QwtPlot* draws_plot() const { return draws_; }
  std::vector<QwtPlot*> plots() const override { return {estimate_plot(), draws_}; }
  /// Points per outcome in the draws plot: {stable or levitated, unstable/ill-posed or delevitated}.
  std::vector<int> point_counts() const { return counts_; }

 private:
  RunningEstimatePlot* estimate_;
  QwtPlot* draws_;
  PlotInteraction* draws_interaction_;
  std::vector<int> counts_ = {0, 0};
};

}  // namespace ambstudio::widgets
