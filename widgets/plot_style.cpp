#include "widgets/plot_style.hpp"

#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_legend.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>

#include <QPen>
#include <QVBoxLayout>
#include <algorithm>

namespace ambstudio::widgets {

QColor curve_colour(int k) {
  static const QColor palette[] = {QColor(0, 114, 178), QColor(213, 94, 0),  QColor(0, 158, 115),
                                   QColor(204, 121, 167), QColor(230, 159, 0), QColor(86, 180, 233),
                                   QColor(0, 0, 0),       QColor(240, 228, 66)};
  return palette[k % 8];
}

void apply_plot_style(QwtPlot* plot) {
  plot->setAutoFillBackground(true);
  QPalette pal = plot->palette();
  pal.setColor(QPalette::Window, Qt::white);
  plot->setPalette(pal);
  plot->setCanvasBackground(Qt::white);
  if (auto* canvas = qobject_cast<QwtPlotCanvas*>(plot->canvas())) canvas->setFrameStyle(QFrame::Box | QFrame::Plain);
  auto* grid = new QwtPlotGrid;
  grid->enableXMin(true);
  grid->enableYMin(true);
  grid->setMajorPen(QPen(QColor(200, 200, 200), 0, Qt::SolidLine));
  grid->setMinorPen(QPen(QColor(230, 230, 230), 0, Qt::DotLine));
  grid->attach(plot);
}

QVBoxLayout* stack_layout(QWidget* owner) {
  auto* layout = new QVBoxLayout(owner);
  layout->setContentsMargins(0, 0, 0, 0);
  return layout;
}

QwtPlot* add_plot(QWidget* owner, QVBoxLayout* layout, bool legend) {
  auto* p = new QwtPlot(owner);
  apply_plot_style(p);
  if (legend) p->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  layout->addWidget(p);
  return p;
}

QwtPlotCurve* curve(QwtPlot* plot, const QString& name, const std::vector<double>& x, const std::vector<double>& y,
                    const QPen& pen, bool in_legend) {
  auto* c = new QwtPlotCurve(name);
  c->setItemAttribute(QwtPlotItem::Legend, in_legend);  // before attach: the legend is built then
  c->setRenderHint(QwtPlotItem::RenderAntialiased);
  c->setPen(pen);
  c->setSamples(x.data(), y.data(), static_cast<int>(std::min(x.size(), y.size())));
  c->attach(plot);
  return c;
}

}  // namespace ambstudio::widgets
