#pragma once
// Headless figure export of one or several stacked Qwt plots to PNG, SVG or PDF (QwtPlotRenderer),
// written atomically. Works under QT_QPA_PLATFORM=offscreen.
#include <QString>
#include <string>
#include <vector>

class QwtPlot;

namespace ambstudio::widgets {

struct FigureSize {
  int width = 1000;   ///< pixels (PNG) or points at `dpi` (SVG/PDF)
  int height = 700;
  int dpi = 100;
};

/// Renders `plots` top to bottom, with heights in proportion to `weights` (equal if empty), into `path`;
/// the format follows the extension (.png, .svg, .pdf). Throws ambstudio::InvalidInput for another
/// extension or an unwritable path. `path` is the file system's name, byte for byte (not necessarily UTF-8).
/// The same figure's bytes in memory, `format` one of "png", "svg", "pdf" (for pages that embed figures, e.g.
/// the HTML report's base64 PNGs). Throws ambstudio::InvalidInput for a bad size or format.
std::string render_figure(const std::vector<QwtPlot*>& plots, const std::string& format, const FigureSize& size,
                          const std::vector<int>& weights = {});

void export_figure(const std::vector<QwtPlot*>& plots, const std::string& path, const FigureSize& size,
                   const std::vector<int>& weights = {});

}  // namespace ambstudio::widgets
