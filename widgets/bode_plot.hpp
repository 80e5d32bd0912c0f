#pragma once
// BodePlot: magnitude (dB) over phase (degrees) on a shared logarithmic frequency axis (Hz), several
// models overlaid with a legend. Used in the GUI and, headless, by `ambstudio-cli figure bode`.
#include <QString>
#include <complex>
#include <map>
#include <vector>

#include "lti/state_space.hpp"
#include "widgets/plot_view.hpp"

class QwtPlot;
class QwtPlotItem;

namespace ambstudio::widgets {

/// Zoom and pan carry along the frequency axis between the two plots; a legend entry shows or hides a curve's
/// magnitude and phase together.
class BodePlot : public PlotView {
  Q_OBJECT
 public:
  explicit BodePlot(QWidget* parent = nullptr);

  std::vector<QwtPlot*> plots() const override { return {magnitude_, phase_}; }
  std::vector<int> plot_weights() const override { return {kMagnitudeWeight, kPhaseWeight}; }

  /// Adds one curve pair for every input→output channel of `model` over [fmin, fmax] Hz (log grid of
  /// `points`); a discrete model is drawn up to its Nyquist frequency. Curves are named
  /// "name: output ← input" for MIMO models and "name" for SISO ones.
  void add_model(const QString& name, const lti::StateSpace& model, double fmin_hz, double fmax_hz, int points = 1000);
  /// Adds a measured or estimated response (e.g. an ETFE), drawn as markers.
  void add_response(const QString& name, const std::vector<double>& frequencies_hz,
                    const std::vector<std::complex<double>>& values, bool markers = true);
  void clear();
  int curve_count() const { return curves_; }

  QwtPlot* magnitude_plot() const { return magnitude_; }
  QwtPlot* phase_plot() const { return phase_; }

 private:
  static constexpr int kMagnitudeWeight = 3, kPhaseWeight = 2;
  void add_curve(const QString& name, const std::vector<double>& f, const std::vector<std::complex<double>>& v,
                 bool markers);
  QwtPlot* magnitude_;
  QwtPlot* phase_;
  std::map<const QwtPlotItem*, QwtPlotItem*> phase_of_;  ///< each magnitude curve's phase curve
  int curves_ = 0;
  double fmin_ = 1e300, fmax_ = 0;  ///< frequency span of all curves, the shared x range
};

/// Sensible default frequency range of a model: a decade around its poles and zeros, clipped to Nyquist.
std::pair<double, double> default_frequency_range(const lti::StateSpace& model);

}  // namespace ambstudio::widgets
