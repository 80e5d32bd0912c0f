#pragma once
// Shared look of every AMB Studio plot: white canvas, light grids (Qwt's default minor-grid pen is solid
// black), a qualitative colour cycle that stays distinguishable in print.
#include <QColor>

class QwtPlot;

namespace ambstudio::widgets {

/// Colour of the k-th curve (cycles through 8 colours).
QColor curve_colour(int k);
/// White background, grid with light major and lighter dotted minor lines, flat canvas.
void apply_plot_style(QwtPlot* plot);

}  // namespace ambstudio::widgets
