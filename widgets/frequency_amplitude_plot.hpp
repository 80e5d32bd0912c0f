#pragma once
// FrequencyAmplitudePlot: the frequency-amplitude graph (reference figures 3.9–3.11, 5.2): the region
// boundaries f_ab, f_bc, f_d against the excitation amplitude (horizontal axis, µm at injection point 1, mA
// at point 2) with frequency in Hz vertical — the reference superimposes an excitation's spectrum "onto the
// vertical axis" (section 5.1.1) — regions A–D shaded, a legend, and optionally an excitation's amplitude
// spectrum overlaid as in figure 5.1.
#include <QString>
#include <vector>

#include "fagraph/consistency.hpp"
#include "widgets/plot_view.hpp"

class QwtPlot;
class QwtPlotCurve;
class QwtPlotIntervalCurve;
class QwtPlotMarker;

namespace ambstudio::widgets {

class FrequencyAmplitudePlot : public PlotView {
  Q_OBJECT
 public:
  /// amplitude_unit: "m" (shown in µm) or "A" (shown in mA), the graph file's amplitude_unit.
  explicit FrequencyAmplitudePlot(const QString& amplitude_unit, QWidget* parent = nullptr);
  /// The graph's rows (ascending amplitude); a GUI calls it again as rows arrive. A boundary not reached
  /// is drawn nowhere; the region below it extends to the row's end frequency (what the sweep observed).
  void set_rows(const std::vector<fagraph::BoundaryRow>& rows);
  /// An excitation's amplitude spectrum (frequencies in Hz, peak amplitude per line in the graph's amplitude
  /// unit) as horizontal lines from zero at each frequency, and its peak amplitude as a dashed vertical line.
  void set_excitation_spectrum(const std::vector<double>& frequency_hz, const std::vector<double>& amplitude,
                               double peak_amplitude);
  QwtPlot* plot() const { return plot_; }
  std::vector<QwtPlot*> plots() const override { return {plot_}; }
  /// Display factor of the amplitude axis (1e6 for m → µm, 1e3 for A → mA).
  double amplitude_scale() const { return scale_; }

 private:
  void update_home();
  QwtPlot* plot_;
  PlotInteraction* interaction_;
  double scale_;
  std::vector<QwtPlotIntervalCurve*> regions_;  ///< A, B, C, D
  std::vector<QwtPlotCurve*> boundaries_;       ///< f_ab, f_bc, f_d
  QwtPlotCurve* spectrum_ = nullptr;
  QwtPlotMarker* peak_ = nullptr;
  double max_amplitude_ = 0, max_frequency_ = 0;
};

}  // namespace ambstudio::widgets
