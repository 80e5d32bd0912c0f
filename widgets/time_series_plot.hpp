#pragma once
// TimeSeriesPlot: signals against time (s) with a legend, each scaled for display (e.g. m → µm).
// OrbitPlot: the rotor orbit y against x (µm) with the retainer-bearing circle, at equal aspect.
#include <QString>
#include <vector>

#include "widgets/plot_view.hpp"

class QwtPlot;

namespace ambstudio::widgets {

class TimeSeriesPlot : public PlotView {
  Q_OBJECT
 public:
  /// `y_label` as DisplayScale::axis_label gives it ("Position [µm]"); the readout takes the unit in brackets.
  explicit TimeSeriesPlot(const QString& title, const QString& y_label, QWidget* parent = nullptr);
  /// Adds one curve; samples at t0 + k / rate_hz, values multiplied by `scale` for display.
  void add_series(const QString& name, const std::vector<double>& values, double rate_hz, double t0 = 0.0,
                  double scale = 1.0);
  int curve_count() const { return curves_; }
  QwtPlot* plot() const { return plot_; }
  std::vector<QwtPlot*> plots() const override { return {plot_}; }

 private:
  QwtPlot* plot_;
  int curves_ = 0;
};

/// One µm is equally long on both axes, in the widget whatever its shape and in exports (the retainer circle is
/// a circle); a zoom rectangle of another shape is widened to keep it so.
class OrbitPlot : public PlotView {
  Q_OBJECT
 public:
  /// retainer_radius in metres (drawn as a circle); the orbit is shown in µm.
  OrbitPlot(const std::vector<double>& x, const std::vector<double>& y, double retainer_radius, QWidget* parent = nullptr);
  QwtPlot* plot() const { return plot_; }
  std::vector<QwtPlot*> plots() const override { return {plot_}; }

 private:
  QwtPlot* plot_;
};

}  // namespace ambstudio::widgets
