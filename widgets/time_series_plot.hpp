#pragma once
// TimeSeriesPlot: signals against time (s) with a legend, each scaled for display (e.g. m → µm).
// OrbitPlot: the rotor orbit y against x (µm) with the retainer-bearing circle.
#include <QString>
#include <QWidget>
#include <vector>

class QwtPlot;

namespace ambstudio::widgets {

class TimeSeriesPlot : public QWidget {
  Q_OBJECT
 public:
  explicit TimeSeriesPlot(const QString& title, const QString& y_label, QWidget* parent = nullptr);
  /// Adds one curve; samples at t0 + k / rate_hz, values multiplied by `scale` for display.
  void add_series(const QString& name, const std::vector<double>& values, double rate_hz, double t0 = 0.0,
                  double scale = 1.0);
  int curve_count() const { return curves_; }
  QwtPlot* plot() const { return plot_; }

 private:
  QwtPlot* plot_;
  int curves_ = 0;
};

class OrbitPlot : public QWidget {
  Q_OBJECT
 public:
  /// retainer_radius in metres (drawn as a circle); the orbit is shown in µm.
  OrbitPlot(const std::vector<double>& x, const std::vector<double>& y, double retainer_radius, QWidget* parent = nullptr);
  QwtPlot* plot() const { return plot_; }

 private:
  QwtPlot* plot_;
};

}  // namespace ambstudio::widgets
