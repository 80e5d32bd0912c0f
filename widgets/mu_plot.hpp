#pragma once
// MuPlot: μ's upper and lower bounds over frequency (reference figure C.5 and chapter 5's μ plots), the peak
// marked and labelled with its margin 1/μ, the level 1 (the robust-stability boundary) and, where it was
// computed, the exact real-parameter margin as the level 1/exact: where μ's peak stays below that line μ
// was optimistic, above it conservative. Frequency axis logarithmic in Hz (points at 0 Hz are drawn at the
// lowest positive frequency, and the text says so). Used headless by `ambstudio-cli figure mu` and in the
// GUI's μ views.
#include <vector>

#include "mu/mu_json.hpp"
#include "widgets/plot_view.hpp"

class QwtPlot;

namespace ambstudio::widgets {

class MuPlot : public PlotView {
  Q_OBJECT
 public:
  explicit MuPlot(QWidget* parent = nullptr);
  void set_curves(const mu::MuCurves& curves);
  QwtPlot* plot() const { return plot_; }
  std::vector<QwtPlot*> plots() const override { return {plot_}; }

 private:
  QwtPlot* plot_;
  PlotInteraction* interaction_;
};

}  // namespace ambstudio::widgets
