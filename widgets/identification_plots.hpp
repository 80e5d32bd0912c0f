#pragma once
// The plots of an identification's diagnostics (ident::IdentificationDiagnostics, the "ambstudio.ident/1"
// file), one class per kind, drawn the same in the GUI's identification view and by `ambstudio-cli figure`:
//  - SingularValuePlot: the singular values on a log scale, the retained ones coloured, the chosen order and
//    the largest gap's proposal marked (the order choice of a subspace method).
//  - ComparePlot: per output (one plot each, stacked), measured against the model's simulated or k-step
//    predicted output over the validation time, the fit with x0 estimated and with x0 = 0 in the title
//    (MATLAB's compare), in the output's display unit.
//  - ResidualPlot: the residual autocorrelation (lags 1 … M; lag 0 is 1 by definition) and the
//    residual–input cross-correlations (lags −M … M) with their 99 % bands, the whiteness and independence
//    verdicts in the legend (MATLAB's resid).
#include <vector>

#include "ident/diagnostics.hpp"
#include "widgets/plot_view.hpp"

class QwtPlot;

namespace ambstudio::widgets {

class SingularValuePlot : public PlotView {
  Q_OBJECT
 public:
  /// Throws InvalidInput when `d` has no singular values (an ARX model).
  explicit SingularValuePlot(const ident::IdentificationDiagnostics& d, QWidget* parent = nullptr);
  QwtPlot* plot() const { return plot_; }
  std::vector<QwtPlot*> plots() const override { return {plot_}; }

 private:
  QwtPlot* plot_;
};

class ComparePlot : public PlotView {
  Q_OBJECT
 public:
  explicit ComparePlot(const ident::IdentificationDiagnostics& d, QWidget* parent = nullptr);
  std::vector<QwtPlot*> plots() const override { return plots_; }

 private:
  std::vector<QwtPlot*> plots_;  ///< one per output
};

class ResidualPlot : public PlotView {
  Q_OBJECT
 public:
  explicit ResidualPlot(const ident::IdentificationDiagnostics& d, QWidget* parent = nullptr);
  QwtPlot* autocorrelation_plot() const { return auto_; }
  QwtPlot* cross_correlation_plot() const { return cross_; }
  std::vector<QwtPlot*> plots() const override { return {auto_, cross_}; }
  /// The cross-correlations' plot grows with its legend (a line per four output–input pairs).
  std::vector<int> plot_weights() const override { return {4, 4 + (pairs_ - 1) / 4}; }

 private:
  int pairs_ = 0;
  QwtPlot* auto_;
  QwtPlot* cross_;
};

}  // namespace ambstudio::widgets
