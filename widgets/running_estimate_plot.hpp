#pragma once
// RunningEstimatePlot: the running estimate p̂(n) of a Monte Carlo study (engine/validate, reference section
// 4.5) over the number of trials n (a log axis; a shard's linear), with its 95 % Clopper–Pearson band,
// settling as trials accumulate. It is
// the top plot of MonteCarloPlot (a finished study: validate::running_estimate of its trials) and, alone, the
// Monte Carlo dock's live plot, which grows as estimates arrive across an axis spanning the study's trials;
// a study stopped early keeps its curve, with a line where it stopped.
#include <qwt_plot.h>

#include <QString>
#include <cstdint>
#include <vector>

#include "validate/monte_carlo.hpp"
#include "widgets/plot_view.hpp"

class QwtPlotCurve;
class QwtPlotIntervalCurve;
class QwtPlotMarker;

namespace ambstudio::widgets {

class RunningEstimatePlot : public PlotView {
  Q_OBJECT
 public:
  /// `legend`: beside the plot in a figure, below it in a narrow dock.
  explicit RunningEstimatePlot(QWidget* parent = nullptr, QwtPlot::LegendPosition legend = QwtPlot::RightLegend);

  /// The titles of `form`: the probability of instability (LTI) or of delevitation (nonlinear).
  void set_form(validate::StudyForm form);
  /// Draws `estimates` (ascending trials) at n = offset + trials, a shard's first trial index being its
  /// offset; the x home runs from its first trial to the last point.
  void set_estimates(std::vector<validate::ProbabilityEstimate> estimates, double offset = 0);
  /// Empties the plot for a study of `total` trials about to run: the x home spans 1 … total, so that the
  /// curve grows across a fixed axis.
  void start(validate::StudyForm form, std::uint64_t total);
  /// Adds estimates at more trials than the last point's and redraws once: the caller decides how often.
  void append(const std::vector<validate::ProbabilityEstimate>& more);
  /// Where a started study stopped before its end: a dashed line at the last point, labelled
  /// "`how` at n of N trials" (the text stop_text() returns).
  void mark_stop(const QString& how);

  const std::vector<validate::ProbabilityEstimate>& estimates() const { return estimates_; }
  QString stop_text() const;
  /// How many times the curve was drawn (set_estimates, append): a live plot's update rate.
  int redraws() const { return redraws_; }
  QwtPlot* plot() const { return plot_; }
  std::vector<QwtPlot*> plots() const override { return {plot_}; }

 private:
  void redraw();
  void set_x_home(double end);
  QwtPlot* plot_;
  PlotInteraction* interaction_;
  QwtPlotIntervalCurve* band_;
  QwtPlotCurve* curve_;
  QwtPlotMarker* stop_;
  std::vector<validate::ProbabilityEstimate> estimates_;
  double offset_ = 0;
  std::uint64_t total_ = 0;  ///< the started study's trials; 0 for a finished one (set_estimates)
  int redraws_ = 0;
};

}  // namespace ambstudio::widgets
