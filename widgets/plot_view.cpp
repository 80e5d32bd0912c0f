#include "widgets/plot_view.hpp"

#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace ambstudio::widgets {
namespace {

// Stacked plots share one x axis, labelled only on the bottom plot (the Bode's magnitude has no x title).
QString x_title(const std::vector<QwtPlot*>& plots, const QwtPlot* plot) {
  QString title = plot->axisTitle(QwtPlot::xBottom).text();
  for (auto it = plots.rbegin(); title.isEmpty() && it != plots.rend(); ++it) title = (*it)->axisTitle(QwtPlot::xBottom).text();
  return title;
}

// One comment line; a name's line breaks would end the comment early.
std::string curve_comment(int number, const QString& name, const QString& x, const QString& y) {
  QString line = QString("# curve %1 \"%2\": x = %3, y = %4").arg(number).arg(name, x, y);
  line.replace('\n', ' ').replace('\r', ' ');
  return line.toStdString() + "\n";
}

std::string curve_rows(int number, const QwtPlotCurve& curve) {
  std::string rows;
  const std::string prefix = std::to_string(number) + ",";
  for (size_t k = 0; k < curve.dataSize(); ++k) {
    const QPointF s = curve.sample(int(k));
    rows.append(prefix).append(io::format_lossless(s.x())).append(",").append(io::format_lossless(s.y())).append("\n");
  }
  return rows;
}

}  // namespace

void PlotView::reset_view() {
  for (QwtPlot* p : plots())
    if (PlotInteraction* i = interaction_of(p)) i->reset_view();
}

void PlotView::export_image(const std::string& path, const FigureSize& size) const {
  export_figure(plots(), path, size, plot_weights());
}

std::string PlotView::render_image(const std::string& format, const FigureSize& size) const {
  return render_figure(plots(), format, size, plot_weights());
}

void PlotView::export_data(const std::string& path) const {
  require(io::extension_of(path) == "csv", path, "plot data is written as CSV (expected a .csv file name)");
  const std::vector<QwtPlot*> stack = plots();
  std::string comments = "# AMB Studio plot data: " + stack.front()->title().text().toStdString() + "\n", rows;
  int number = 0;
  for (QwtPlot* p : stack)
    for (QwtPlotItem* item : p->itemList(QwtPlotItem::Rtti_PlotCurve)) {
      const auto& curve = static_cast<const QwtPlotCurve&>(*item);
      ++number;
      comments += curve_comment(number, curve.title().text(), x_title(stack, p), p->axisTitle(QwtPlot::yLeft).text());
      rows += curve_rows(number, curve);
    }
  require(number > 0, path, "the view has no curves to export");
  io::write_text_atomically(path, comments + "curve,x,y\n" + rows);
}

PlotInteraction* PlotView::install_interaction(QwtPlot* plot, AxisReadout x, AxisReadout y) {
  auto* interaction = new PlotInteraction(plot, std::move(x), std::move(y));
  connect(interaction, &PlotInteraction::reset_requested, this, &PlotView::reset_view);
  return interaction;
}

}  // namespace ambstudio::widgets
