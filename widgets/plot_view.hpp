#pragma once
// PlotView: what every plot kind (Bode, time series, orbit) is to the application: its stacked QwtPlots, each
// with the shared PlotInteraction, a reset of the whole view, and export of the image and of the data behind it.
#include <QWidget>
#include <string>
#include <vector>

#include "widgets/figure_export.hpp"
#include "widgets/plot_interaction.hpp"

class QwtPlot;

namespace ambstudio::widgets {

class PlotView : public QWidget {
  Q_OBJECT
 public:
  using QWidget::QWidget;

  /// The view's plots, top to bottom.
  virtual std::vector<QwtPlot*> plots() const = 0;
  /// Their relative heights, in the widget and in exports (equal by default).
  virtual std::vector<int> plot_weights() const { return std::vector<int>(plots().size(), 1); }

  /// Every plot back to its home view (a double-click or the Home key on any of them does the same).
  void reset_view();
  /// The plots as shown (zoom included), stacked, as PNG, SVG or PDF (export_figure).
  void export_image(const std::string& path, const FigureSize& size) const;
  /// The same image's bytes in memory ("png", "svg" or "pdf"; render_figure).
  std::string render_image(const std::string& format, const FigureSize& size) const;
  /// Every curve's samples as plotted, as CSV: one row per sample "curve,x,y", the curves numbered from 1 and
  /// named, with their axes and units, in the comment lines before the header (io::read_csv reads it back).
  /// Throws ambstudio::InvalidInput for another extension than .csv or an unwritable path.
  void export_data(const std::string& path) const;

 protected:
  /// Installs the shared interaction on `plot` (after its legend, if any), its reset wired to reset_view().
  PlotInteraction* install_interaction(QwtPlot* plot, AxisReadout x, AxisReadout y);
};

}  // namespace ambstudio::widgets
