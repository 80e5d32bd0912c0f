#pragma once
// PlotInteraction: what the mouse and keyboard do on one QwtPlot, the same for every plot kind (README's table):
// rubber-band zoom, wheel zoom about the cursor, pan, reset to the home view, a readout in axis units, legend
// entries that show and hide their curves. It also fits the view to the canvas: tick counts whose labels do not
// overlap and, for the orbit, one unit equally long on both axes, in the widget and in exports.
#include <QObject>
#include <QRectF>
#include <QString>
#include <array>
#include <optional>
#include <vector>

class QwtPlot;
class QwtPlotItem;
class QwtPlotPicker;
class QwtPlotZoomer;

namespace ambstudio::widgets {

/// How the readout names one axis: "f = 12.3 Hz" (symbol "f", unit "Hz"), or "4.5 dB" without a symbol.
struct AxisReadout {
  QString symbol;
  QString unit;
};

/// The readout text of a point in axis units, each value with as many digits as one pixel resolves
/// (`resolution` = the axis units one pixel spans there): "f = 12.3 Hz, 4.5 dB".
QString readout_text(const AxisReadout& x, const AxisReadout& y, const QPointF& value, const QPointF& resolution);

/// The axis rectangle that shows all of `wanted` with one unit equally long on both axes on a plot area of
/// `pixels` (the lengths of the x and y scales): the tighter axis is widened about its centre.
QRectF equal_aspect_rect(const QRectF& wanted, const QSizeF& pixels);

class PlotInteraction : public QObject {
  Q_OBJECT
 public:
  /// Installs the interaction on `plot` (its child, deleted with it). Install it after the plot's legend.
  PlotInteraction(QwtPlot* plot, AxisReadout x, AxisReadout y);

  QwtPlot* plot() const { return plot_; }
  QwtPlotZoomer* zoomer() const { return zoomer_; }
  QwtPlotPicker* picker() const { return picker_; }

  /// The range of `axis` that reset_view() restores, applied now. An axis without one autoscales on reset.
  void set_home(int axis, double lo, double hi);
  void clear_home(int axis);
  /// The home ranges (autoscale where none is set), an empty zoom history.
  void reset_view();

  /// Keeps one unit equally long on x and y whatever the canvas' shape (the orbit's circle stays a circle).
  void set_equal_aspect(bool on);
  /// The plot's x and y scale lengths in pixels (a plot without interaction: its canvas maps).
  QSizeF plot_area() const;
  /// Fits ticks and, with equal aspect, the scales to an export's plot area (pixels of the x and y scales,
  /// export_figure measures them), and holds it against resizes of the widget; nullopt: back to the widget's own.
  void set_export_area(const std::optional<QSizeF>& pixels);

 Q_SIGNALS:
  /// A double-click or the Home key asked for the home view (the PlotView resets all its plots).
  void reset_requested();
  /// A legend entry showed or hid `item` (a plot kind whose curves come in pairs follows with the partner).
  void item_toggled(QwtPlotItem* item, bool visible);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void install_legend_toggles();
  void show_item(QwtPlotItem* item, bool visible);
  void remember_view();
  void fit_to(const QSizeF& pixels);
  void fit_ticks(const QSizeF& pixels);
  QRectF current_rect() const;
  void apply_rect(const QRectF& r);

  QwtPlot* plot_;
  QWidget* canvas_ = nullptr;  ///< the plot's canvas, watched for resizes, double-clicks and Home
  QwtPlotZoomer* zoomer_;
  QwtPlotPicker* picker_;
  std::array<std::optional<std::pair<double, double>>, 4> home_;  ///< per QwtPlot::Axis
  bool equal_aspect_ = false;
  QRectF wanted_;                         ///< with equal aspect: what the user asked to see (zoom, pan, home)
  std::optional<QSizeF> export_area_;     ///< set while an export renders
  bool fitting_ = false;                  ///< a fit's replot can resize the canvas again: no nested fit
};

/// The interaction installed on `plot`, or nullptr.
PlotInteraction* interaction_of(const QwtPlot* plot);

/// Keeps the x axes of `plots` in step (Bode magnitude over phase): a zoom, pan or reset of one carries to all.
void link_x_axes(const std::vector<QwtPlot*>& plots);

}  // namespace ambstudio::widgets
