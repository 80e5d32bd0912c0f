#pragma once
// Shared look of every AMB Studio plot: white canvas, light grids (Qwt's default minor-grid pen is solid
// black), a qualitative colour cycle that stays distinguishable in print.
#include <QColor>
#include <QPen>
#include <QString>
#include <vector>

class QwtPlot;
class QwtPlotCurve;
class QVBoxLayout;
class QWidget;

namespace ambstudio::widgets {

/// Colour of the k-th curve (cycles through 8 colours).
QColor curve_colour(int k);
/// White background, grid with light major and lighter dotted minor lines, flat canvas.
void apply_plot_style(QwtPlot* plot);

/// A vertical stack of plots filling `owner` (no margins), for widgets that show several plots.
QVBoxLayout* stack_layout(QWidget* owner);
/// A styled plot added to `layout`, with a legend on top unless `legend` is false.
QwtPlot* add_plot(QWidget* owner, QVBoxLayout* layout, bool legend = true);
/// A curve of the points (x, y) (the shorter length of the two), antialiased, attached to `plot`.
QwtPlotCurve* curve(QwtPlot* plot, const QString& name, const std::vector<double>& x, const std::vector<double>& y,
                    const QPen& pen, bool in_legend = true);

}  // namespace ambstudio::widgets
