#include "widgets/figure_export.hpp"

#include <qwt_plot.h>
#include <qwt_plot_renderer.h>
#include <qwt_scale_map.h>

#include <QBuffer>
#include <QImage>
#include <QPainter>
#include <QPageSize>
#include <QPdfWriter>
#include <QSvgGenerator>
#include <numeric>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "widgets/plot_interaction.hpp"

namespace ambstudio::widgets {
namespace {

// Records the scale lengths a render gives the plot, drawing nothing: the axes' widths depend on their labels,
// so the plot area of an export is only known from the renderer's own layout.
class AreaProbe : public QwtPlotRenderer {
 public:
  void renderCanvas(const QwtPlot*, QPainter*, const QRectF&, const QwtScaleMap* maps) const override {
    area = QSizeF(maps[QwtPlot::xBottom].pDist(), maps[QwtPlot::yLeft].pDist());
  }
  mutable QSizeF area;
};

// The plot area `plot` gets when rendered into `rect` on `device` (its dpi scales the layout).
QSizeF export_area(QwtPlot* plot, const QPaintDevice& device, const QRectF& rect) {
  QImage scratch(1, 1, QImage::Format_ARGB32);
  scratch.setDotsPerMeterX(qRound(device.logicalDpiX() / 0.0254));
  scratch.setDotsPerMeterY(qRound(device.logicalDpiY() / 0.0254));
  QPainter painter(&scratch);
  AreaProbe probe;
  probe.setDiscardFlag(QwtPlotRenderer::DiscardBackground, false);
  probe.render(plot, &painter, rect);
  return probe.area;
}

// Fits the plot's ticks and aspect to the export's area before rendering (twice: the fit changes the tick
// labels, hence the axes' widths), and back to the widget's own area afterwards.
void render_fitted(const QwtPlotRenderer& renderer, QwtPlot* plot, QPainter& painter, const QRectF& rect) {
  PlotInteraction* interaction = interaction_of(plot);
  for (int pass = 0; interaction && pass < 2; ++pass)
    interaction->set_export_area(export_area(plot, *painter.device(), rect));
  plot->replot();
  renderer.render(plot, &painter, rect);
  if (interaction) interaction->set_export_area(std::nullopt);
}

void draw_stack(QPainter& painter, const std::vector<QwtPlot*>& plots, const QRectF& area, const std::vector<int>& w) {
  QwtPlotRenderer renderer;
  renderer.setDiscardFlag(QwtPlotRenderer::DiscardBackground, false);
  renderer.setDiscardFlag(QwtPlotRenderer::DiscardCanvasBackground, false);
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  double y = area.top();
  for (size_t i = 0; i < plots.size(); ++i) {
    const double h = area.height() * w[i] / total;
    render_fitted(renderer, plots[i], painter, QRectF(area.left(), y, area.width(), h));
    y += h;
  }
}

}  // namespace

std::string render_figure(const std::vector<QwtPlot*>& plots, const std::string& format, const FigureSize& size,
                          const std::vector<int>& weights_in) {
  require(!plots.empty(), "export_figure", "nothing to draw");
  require(size.width >= 50 && size.height >= 50 && size.width <= 20000 && size.height <= 20000, "figure size",
          "width and height must lie in 50 … 20000");
  require(size.dpi >= 10 && size.dpi <= 2400, "figure dpi", "must lie in 10 … 2400");
  std::vector<int> weights = weights_in.empty() ? std::vector<int>(plots.size(), 1) : weights_in;
  require(weights.size() == plots.size(), "export_figure", "one weight per plot");
  require(format == "png" || format == "svg" || format == "pdf", "figure format",
          "'" + format + "' is none of png, svg, pdf");
  QBuffer bytes;
  bytes.open(QIODevice::WriteOnly);
  const QRectF area(0, 0, size.width, size.height);
  if (format == "png") {
    QImage image(size.width, size.height, QImage::Format_ARGB32);
    image.fill(Qt::white);
    image.setDotsPerMeterX(qRound(size.dpi / 0.0254));
    image.setDotsPerMeterY(qRound(size.dpi / 0.0254));
    {
      QPainter painter(&image);
      draw_stack(painter, plots, area, weights);
    }
    if (!image.save(&bytes, "PNG")) throw InvalidInput("encoding the PNG failed");
  } else if (format == "svg") {
    QSvgGenerator gen;
    gen.setOutputDevice(&bytes);
    gen.setSize(QSize(size.width, size.height));
    gen.setViewBox(area);
    gen.setResolution(size.dpi);
    gen.setTitle("AMB Studio figure");
    QPainter painter(&gen);
    draw_stack(painter, plots, area, weights);
  } else {
    QPdfWriter pdf(&bytes);
    pdf.setResolution(size.dpi);
    pdf.setPageSize(QPageSize(QSizeF(size.width * 25.4 / size.dpi, size.height * 25.4 / size.dpi), QPageSize::Millimeter));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    QPainter painter(&pdf);
    draw_stack(painter, plots, QRectF(0, 0, pdf.width(), pdf.height()), weights);
  }
  bytes.close();
  const QByteArray& data = bytes.data();
  return std::string(data.constData(), std::size_t(data.size()));
}

void export_figure(const std::vector<QwtPlot*>& plots, const std::string& path, const FigureSize& size,
                   const std::vector<int>& weights) {
  const std::string ext = io::extension_of(path);
  require(ext == "png" || ext == "svg" || ext == "pdf", path,
          (ext.empty() ? std::string("no file extension") : "unknown figure format '." + ext + "'") +
              " (expected .png, .svg or .pdf)");
  // Rendered into memory first: Qt's painters drop write errors silently, so the bytes are written (and every
  // write checked) by the atomic writer.
  io::write_text_atomically(path, render_figure(plots, ext, size, weights));
}

}  // namespace ambstudio::widgets
