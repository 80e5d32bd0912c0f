#include "widgets/figure_export.hpp"

#include <qwt_plot.h>
#include <qwt_plot_renderer.h>

#include <QBuffer>
#include <QImage>
#include <QPainter>
#include <QPageSize>
#include <QPdfWriter>
#include <QSvgGenerator>
#include <numeric>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"

namespace ambstudio::widgets {
namespace {

void draw_stack(QPainter& painter, const std::vector<QwtPlot*>& plots, const QRectF& area, const std::vector<int>& w) {
  QwtPlotRenderer renderer;
  renderer.setDiscardFlag(QwtPlotRenderer::DiscardBackground, false);
  renderer.setDiscardFlag(QwtPlotRenderer::DiscardCanvasBackground, false);
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  double y = area.top();
  for (size_t i = 0; i < plots.size(); ++i) {
    const double h = area.height() * w[i] / total;
    plots[i]->replot();
    renderer.render(plots[i], &painter, QRectF(area.left(), y, area.width(), h));
    y += h;
  }
}

}  // namespace

void export_figure(const std::vector<QwtPlot*>& plots, const std::string& path, const FigureSize& size,
                   const std::vector<int>& weights_in) {
  require(!plots.empty(), "export_figure", "nothing to draw");
  require(size.width >= 50 && size.height >= 50 && size.width <= 20000 && size.height <= 20000, "figure size",
          "width and height must lie in 50 … 20000");
  require(size.dpi >= 10 && size.dpi <= 2400, "figure dpi", "must lie in 10 … 2400");
  std::vector<int> weights = weights_in.empty() ? std::vector<int>(plots.size(), 1) : weights_in;
  require(weights.size() == plots.size(), "export_figure", "one weight per plot");
  const std::string ext = io::extension_of(path);
  require(ext == "png" || ext == "svg" || ext == "pdf", path,
          (ext.empty() ? std::string("no file extension") : "unknown figure format '." + ext + "'") +
              " (expected .png, .svg or .pdf)");
  // Rendered into memory first: Qt's painters drop write errors silently, so the bytes are written (and every
  // write checked) by the atomic writer.
  QBuffer bytes;
  bytes.open(QIODevice::WriteOnly);
  const QRectF area(0, 0, size.width, size.height);
  if (ext == "png") {
    QImage image(size.width, size.height, QImage::Format_ARGB32);
    image.fill(Qt::white);
    image.setDotsPerMeterX(qRound(size.dpi / 0.0254));
    image.setDotsPerMeterY(qRound(size.dpi / 0.0254));
    {
      QPainter painter(&image);
      draw_stack(painter, plots, area, weights);
    }
    if (!image.save(&bytes, "PNG")) throw InvalidInput(path + ": encoding the PNG failed");
  } else if (ext == "svg") {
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
  io::write_text_atomically(path, std::string_view(data.constData(), std::size_t(data.size())));
}

}  // namespace ambstudio::widgets
