#pragma once
// WeightPlot: the magnitude of an ETFE (markers) against uncertainty weights fitted to it (lines), in dB over a
// logarithmic frequency axis in Hz, as the reference's figures 4.6(b)–4.8: the measured mismatch, the
// piecewise-linear curve through its peaks, the fitted weights and, dashed, a scaled weight. Used headless by
// `ambstudio-cli figure weights`.
#include <QString>
#include <vector>

#include "widgets/plot_view.hpp"

class QwtPlot;

namespace ambstudio::widgets {

class WeightPlot : public PlotView {
  Q_OBJECT
 public:
  enum class Style {
    Measured,  ///< markers (the ETFE)
    Envelope,  ///< a thin grey line (the peak curve of the preprocessing)
    Weight,    ///< a line in the next colour of the cycle
    Scaled,    ///< a dashed line in the next colour
  };

  explicit WeightPlot(QWidget* parent = nullptr);
  /// One curve of magnitudes in dB at the frequencies (Hz), named in the legend.
  void add_curve(const QString& name, const std::vector<double>& frequency_hz, const std::vector<double>& magnitude_db,
                 Style style);
  QwtPlot* plot() const { return plot_; }
  std::vector<QwtPlot*> plots() const override { return {plot_}; }
  int curve_count() const { return curves_; }

 private:
  QwtPlot* plot_;
  PlotInteraction* interaction_;
  int curves_ = 0, colours_ = 0;
  double fmin_ = 1e300, fmax_ = 0;
};

}  // namespace ambstudio::widgets
