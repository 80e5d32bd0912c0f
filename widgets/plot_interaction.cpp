#include "widgets/plot_interaction.hpp"

#include <qwt_legend.h>
#include <qwt_legend_label.h>
#include <qwt_plot.h>
#include <qwt_plot_magnifier.h>
#include <qwt_plot_panner.h>
#include <qwt_plot_picker.h>
#include <qwt_plot_zoomer.h>
#include <qwt_scale_draw.h>
#include <qwt_scale_engine.h>
#include <qwt_scale_map.h>
#include <qwt_scale_widget.h>
#include <qwt_text.h>

#include <QEvent>
#include <QFontMetrics>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <functional>

namespace ambstudio::widgets {
namespace {

constexpr double kWheelStep = 0.8;  ///< one wheel notch or +/- key scales both intervals by this (zoom in)

// Enough digits to tell neighbouring pixels apart, no more.
QString format_at_resolution(double v, double step) {
  if (!(step > 0) || !std::isfinite(step)) return QString::number(v, 'g', 6);
  const int decimals = std::max(0, int(std::ceil(-std::log10(step))));
  if (decimals <= 6 && std::abs(v) < 1e7) return QString::number(v, 'f', decimals);
  const int digits = std::clamp(int(std::floor(std::log10(std::max(std::abs(v), step)))) + decimals + 1, 1, 15);
  return QString::number(v, 'g', digits);
}

QString readout_part(const AxisReadout& axis, double v, double step) {
  const QString value = format_at_resolution(v, step);
  return (axis.symbol.isEmpty() ? QString() : axis.symbol + " = ") + value +
         (axis.unit.isEmpty() ? QString() : " " + axis.unit);
}

// The zoomer's zoom base is taken when a zoom starts from an unzoomed view: the plot kinds and the panner change
// the scales after the zoomer was made, so a base taken earlier would be stale ("back" would jump elsewhere).
class Zoomer : public QwtPlotZoomer {
 public:
  explicit Zoomer(QWidget* canvas) : QwtPlotZoomer(canvas, false) {
    setTrackerMode(AlwaysOff);  // the readout picker shows the position
    // Right drag pans (QwtPlotPanner), so right click must not also zoom out to the base; the Home key and a
    // double-click reset the whole view instead of the zoomer's own keys (+/- are the magnifier's).
    setMousePattern(MouseSelect2, Qt::NoButton);
    setKeyPattern(KeyUndo, Qt::Key_unknown);
    setKeyPattern(KeyRedo, Qt::Key_unknown);
    setKeyPattern(KeyHome, Qt::Key_unknown);
  }
  using QwtPlotZoomer::zoom;
  void zoom(const QRectF& rect) override {
    refresh_base();
    QwtPlotZoomer::zoom(rect);
  }

 protected:
  void begin() override {
    refresh_base();
    QwtPlotZoomer::begin();
  }

 private:
  void refresh_base() {
    if (zoomRectIndex() == 0) setZoomBase(false);
  }
};

// An axis' values in its scale's linear coordinates (log10 on a log axis), where zooming and shifting are linear.
struct LinearScale {
  explicit LinearScale(const QwtScaleMap& map) : t(map.transformation()) {}
  double to(double v) const { return t ? t->transform(v) : v; }
  double from(double u) const { return t ? t->invTransform(u) : u; }
  const QwtTransform* t;
};

void scale_about(QwtPlot* p, int axis, double pixel, double factor) {
  const QwtScaleMap map = p->canvasMap(axis);
  const LinearScale lin(map);
  const double a = lin.to(map.invTransform(pixel));
  p->setAxisScale(axis, lin.from(a + (lin.to(map.s1()) - a) * factor), lin.from(a + (lin.to(map.s2()) - a) * factor));
}

void shift_to(QwtPlot* p, int axis, double pixel, double value) {
  const QwtScaleMap map = p->canvasMap(axis);
  const LinearScale lin(map);
  const double d = lin.to(value) - lin.to(map.invTransform(pixel));
  p->setAxisScale(axis, lin.from(lin.to(map.s1()) + d), lin.from(lin.to(map.s2()) + d));
}

// Wheel zoom about the cursor (the point under it stays put), in each axis' linear coordinates so that a log
// axis zooms by decades; +/- keys zoom about the centre.
class WheelZoom : public QwtPlotMagnifier {
 public:
  WheelZoom(QWidget* canvas, std::function<void()> changed) : QwtPlotMagnifier(canvas), changed_(std::move(changed)) {
    setMouseButton(Qt::NoButton);  // Qwt's default right-drag magnify would clash with the panner
    setWheelFactor(1.0 / kWheelStep);  // Qwt inverts it for a forward turn: forward zooms in
    setKeyFactor(kWheelStep);
  }

 protected:
  void widgetWheelEvent(QWheelEvent* event) override {
    anchor_ = event->position();
    QwtPlotMagnifier::widgetWheelEvent(event);
    anchor_.reset();
  }
  void rescale(double factor) override {
    QwtPlot* p = plot();
    if (!p || !(factor > 0) || factor == 1.0) return;
    const QPointF anchor = anchor_.value_or(QRectF(canvas()->rect()).center());
    const int axes[] = {QwtPlot::xBottom, QwtPlot::yLeft};
    const double pixel[] = {anchor.x(), anchor.y()};
    double value[2];
    for (int i = 0; i < 2; ++i) {
      value[i] = p->canvasMap(axes[i]).invTransform(pixel[i]);
      if (isAxisEnabled(axes[i])) scale_about(p, axes[i], pixel[i], factor);
    }
    p->replot();
    // The new tick labels can change the axes' widths, moving the canvas' edges by a pixel or two: shift the
    // scales back so that the point under the cursor really stays there.
    for (int i = 0; i < 2; ++i)
      if (isAxisEnabled(axes[i])) shift_to(p, axes[i], pixel[i], value[i]);
    p->replot();
    changed_();
  }

 private:
  std::function<void()> changed_;
  std::optional<QPointF> anchor_;
};

// The position under the cursor in axis units (QwtPlotPicker maps the pixel through the canvas maps, so a log
// axis reads logarithmically).
class Readout : public QwtPlotPicker {
 public:
  Readout(QWidget* canvas, AxisReadout x, AxisReadout y)
      : QwtPlotPicker(QwtPlot::xBottom, QwtPlot::yLeft, NoRubberBand, AlwaysOn, canvas), x_(std::move(x)), y_(std::move(y)) {}

 protected:
  QwtText trackerTextF(const QPointF& pos) const override {
    QwtText text(readout_text(x_, y_, pos, {pixel_step(xAxis(), pos.x()), pixel_step(yAxis(), pos.y())}));
    text.setBackgroundBrush(QColor(255, 255, 255, 210));  // readable over curves and grid
    return text;
  }

 private:
  double pixel_step(int axis, double v) const {
    const QwtScaleMap m = plot()->canvasMap(axis);
    return std::abs(m.invTransform(m.transform(v) + 1) - v);
  }
  AxisReadout x_, y_;
};

bool labels_fit(const QwtPlot* p, int axis, double length) {
  const QwtScaleDiv& div = p->axisScaleDiv(axis);
  QwtScaleMap map;
  map.setTransformation(p->axisScaleEngine(axis)->transformation());
  map.setPaintInterval(0, length);
  map.setScaleInterval(div.lowerBound(), div.upperBound());
  const QFont font = p->axisWidget(axis)->font();
  const double gap = QFontMetrics(font).averageCharWidth();
  auto extent = [&](double v) {
    const QSizeF s = p->axisScaleDraw(axis)->labelSize(font, v);
    return axis == QwtPlot::xBottom ? s.width() : s.height();
  };
  const QList<double> ticks = div.ticks(QwtScaleDiv::MajorTick);
  for (int i = 0; i + 1 < ticks.size(); ++i)
    if (std::abs(map.transform(ticks[i + 1]) - map.transform(ticks[i])) < 0.5 * (extent(ticks[i]) + extent(ticks[i + 1])) + gap)
      return false;
  return true;
}

void copy_x_axis(const QwtPlot* from, QwtPlot* to) {
  const QwtInterval i = from->axisInterval(QwtPlot::xBottom);
  if (to->axisInterval(QwtPlot::xBottom) == i) return;  // also ends the echo from `to` back to `from`
  to->setAxisScale(QwtPlot::xBottom, i.minValue(), i.maxValue());
  to->replot();
}

}  // namespace

QString readout_text(const AxisReadout& x, const AxisReadout& y, const QPointF& value, const QPointF& resolution) {
  return readout_part(x, value.x(), resolution.x()) + ", " + readout_part(y, value.y(), resolution.y());
}

QRectF equal_aspect_rect(const QRectF& wanted, const QSizeF& pixels) {
  const double per_pixel = std::max(wanted.width() / pixels.width(), wanted.height() / pixels.height());
  QRectF r(0, 0, per_pixel * pixels.width(), per_pixel * pixels.height());
  r.moveCenter(wanted.center());
  return r;
}

PlotInteraction::PlotInteraction(QwtPlot* plot, AxisReadout x, AxisReadout y)
    : QObject(plot),
      plot_(plot),
      zoomer_(new Zoomer(plot->canvas())),
      picker_(new Readout(plot->canvas(), std::move(x), std::move(y))) {
  new WheelZoom(plot->canvas(), [this] { remember_view(); });
  auto* panner = new QwtPlotPanner(plot->canvas());
  panner->setMouseButton(Qt::RightButton);
  connect(zoomer_, &QwtPlotZoomer::zoomed, this, [this] { remember_view(); });
  connect(panner, &QwtPanner::panned, this, [this] { remember_view(); });
  plot->canvas()->setFocusPolicy(Qt::StrongFocus);  // for the Home and +/- keys
  // Installed after the Qwt tools, so this filter sees the canvas' events first (resize, double-click, Home).
  canvas_ = plot->canvas();
  canvas_->installEventFilter(this);
  install_legend_toggles();
  wanted_ = current_rect();
}

void PlotInteraction::install_legend_toggles() {
  auto* legend = qobject_cast<QwtLegend*>(plot_->legend());
  if (!legend) return;
  legend->setDefaultItemMode(QwtLegendData::Checkable);
  connect(legend, &QwtLegend::checked, this,
          [this](const QVariant& info, bool on, int) { show_item(plot_->infoToItem(info), on); });
  // Connected after the legend's own slot, so the entry exists when it is checked to match its item.
  connect(plot_, &QwtPlot::legendDataChanged, this, [this](const QVariant& info) {
    auto* current = qobject_cast<QwtLegend*>(plot_->legend());  // none once the plot's legend is removed
    for (QWidget* w : current ? current->legendWidgets(info) : QList<QWidget*>())
      if (auto* label = qobject_cast<QwtLegendLabel*>(w)) label->setChecked(plot_->infoToItem(info)->isVisible());
  });
}

void PlotInteraction::show_item(QwtPlotItem* item, bool visible) {
  item->setVisible(visible);
  plot_->replot();
  Q_EMIT item_toggled(item, visible);
}

void PlotInteraction::set_home(int axis, double lo, double hi) {
  home_[axis] = std::make_pair(lo, hi);
  plot_->setAxisScale(axis, lo, hi);
  plot_->replot();
  remember_view();
}

void PlotInteraction::clear_home(int axis) {
  home_[axis].reset();
  plot_->setAxisAutoScale(axis);
}

void PlotInteraction::reset_view() {
  for (int axis = 0; axis < QwtPlot::axisCnt; ++axis) {
    if (home_[axis])
      plot_->setAxisScale(axis, home_[axis]->first, home_[axis]->second);
    else
      plot_->setAxisAutoScale(axis);
  }
  plot_->replot();
  remember_view();
  zoomer_->setZoomBase(false);
}

void PlotInteraction::set_equal_aspect(bool on) {
  equal_aspect_ = on;
  remember_view();
}

QSizeF PlotInteraction::plot_area() const {
  return {plot_->canvasMap(QwtPlot::xBottom).pDist(), plot_->canvasMap(QwtPlot::yLeft).pDist()};
}

void PlotInteraction::set_export_area(const std::optional<QSizeF>& pixels) {
  export_area_ = pixels;
  fit_to(pixels.value_or(plot_area()));
}

// After a zoom, pan or wheel turn the current scales are what the user asked to see; with equal aspect, a zoom
// rectangle of another shape than the canvas is widened to fit.
void PlotInteraction::remember_view() {
  wanted_ = current_rect();
  if (equal_aspect_) fit_to(export_area_.value_or(plot_area()));
}

void PlotInteraction::fit_to(const QSizeF& pixels) {
  if (fitting_ || pixels.isEmpty()) return;
  fitting_ = true;
  if (equal_aspect_) apply_rect(equal_aspect_rect(wanted_, pixels));
  fit_ticks(pixels);  // for the fitted scales
  plot_->replot();
  fitting_ = false;
}

// The most major ticks (up to Qwt's default 8) whose labels, laid along `length` pixels, keep a character apart.
void PlotInteraction::fit_ticks(const QSizeF& pixels) {
  for (int axis : {int(QwtPlot::xBottom), int(QwtPlot::yLeft)}) {
    const double length = axis == QwtPlot::xBottom ? pixels.width() : pixels.height();
    for (int ticks = 8; ticks >= 2; --ticks) {
      plot_->setAxisMaxMajor(axis, ticks);
      plot_->updateAxes();
      if (labels_fit(plot_, axis, length)) break;
    }
  }
}

QRectF PlotInteraction::current_rect() const {
  const QwtInterval x = plot_->axisInterval(QwtPlot::xBottom), y = plot_->axisInterval(QwtPlot::yLeft);
  return {x.minValue(), y.minValue(), x.width(), y.width()};
}

void PlotInteraction::apply_rect(const QRectF& r) {
  plot_->setAxisScale(QwtPlot::xBottom, r.left(), r.right());
  plot_->setAxisScale(QwtPlot::yLeft, r.top(), r.bottom());
}

// Compares with the canvas kept at construction and touches the plot only for the events handled: while the
// plot is being destroyed its canvas's children still send events here (valgrind: QwtPlot::canvas() of a
// half-destroyed plot, from ~QwtPicker's setAttribute).
bool PlotInteraction::eventFilter(QObject* watched, QEvent* event) {
  if (watched != canvas_) return false;
  switch (event->type()) {
    case QEvent::Resize:
      // A fit changes tick labels, hence the axes' widths and the canvas again: refit until it settles.
      for (int i = 0; i < 3 && !export_area_; ++i) {
        const QSizeF area = plot_area();
        fit_to(area);
        if (plot_area() == area) break;
      }
      return false;
    case QEvent::MouseButtonDblClick:
      if (static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton) Q_EMIT reset_requested();
      return false;
    case QEvent::KeyPress:
      if (static_cast<QKeyEvent*>(event)->key() != Qt::Key_Home) return false;
      Q_EMIT reset_requested();
      return true;
    default:
      return false;
  }
}

PlotInteraction* interaction_of(const QwtPlot* plot) {
  return plot->findChild<PlotInteraction*>(QString(), Qt::FindDirectChildrenOnly);
}

void link_x_axes(const std::vector<QwtPlot*>& plots) {
  for (QwtPlot* from : plots)
    for (QwtPlot* to : plots)
      if (from != to)
        QObject::connect(from->axisWidget(QwtPlot::xBottom), &QwtScaleWidget::scaleDivChanged, to,
                         [from, to] { copy_x_axis(from, to); });
}

}  // namespace ambstudio::widgets
