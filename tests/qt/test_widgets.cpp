// Widgets: the Bode plot draws what the engine computes and exports real PNG/SVG/PDF files; every plot kind
// zooms, pans, resets, reads out and toggles curves alike; the orbit keeps equal aspect; OSMesa renders an
// OpenGL scene with no display.
#include <gtest/gtest.h>
#include <qwt_legend.h>
#include <qwt_legend_label.h>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_plot_picker.h>
#include <qwt_plot_zoomer.h>
#include <qwt_scale_draw.h>
#include <qwt_scale_map.h>
#include <qwt_scale_widget.h>
#include <qwt_symbol.h>
#include <qwt_text.h>

#include <GL/gl.h>
#include <QCoreApplication>
#include <QFile>
#include <QImage>
#include <QMouseEvent>
#include <QRegularExpression>
#include <QWheelEvent>
#include <QXmlStreamReader>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "lti/transfer_function.hpp"
#include "validate/monte_carlo.hpp"
#include "widgets/bode_plot.hpp"
#include "widgets/figure_export.hpp"
#include "widgets/monte_carlo_plot.hpp"
#include "widgets/mu_plot.hpp"
#include "widgets/offscreen_gl.hpp"
#include "widgets/plot_interaction.hpp"
#include "widgets/time_series_plot.hpp"

using namespace ambstudio;
namespace fs = std::filesystem;

namespace {

lti::StateSpace resonance() { return lti::to_state_space(lti::TransferFunction{{100.0 * 100.0}, {1.0, 2 * 0.05 * 100.0, 100.0 * 100.0}, 0.0}); }

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("ambstudio_widgets_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Fraction of pixels that are neither white nor transparent.
double ink_fraction(const QImage& img) {
  long ink = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) ink += img.pixelColor(x, y) != QColor(Qt::white);
  return double(ink) / (double(img.width()) * img.height());
}

}  // namespace

TEST(BodePlot, CurvesCarryTheEngineFrequencyResponse) {
  widgets::BodePlot plot;
  plot.add_model("G", resonance(), 1, 100, 500);
  ASSERT_EQ(plot.curve_count(), 1);
  const auto items = plot.magnitude_plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
  ASSERT_EQ(items.size(), 1);
  const auto* curve = static_cast<QwtPlotCurve*>(items.front());
  ASSERT_EQ(curve->dataSize(), 500u);
  // Peak of 1/(2ζ) = 10 → 20 dB at ≈ 100/(2π) Hz: closed form of the second-order resonance.
  double peak = -1e9;
  for (size_t k = 0; k < curve->dataSize(); ++k) peak = std::max(peak, curve->sample(k).y());
  EXPECT_NEAR(peak, 20.0 * std::log10(1.0 / (2 * 0.05 * std::sqrt(1 - 0.05 * 0.05))), 0.05);
  // MIMO: one curve per channel.
  widgets::BodePlot mimo;
  mimo.add_model("M", lti::StateSpace(Eigen::MatrixXd::Identity(2, 2) * -1.0, Eigen::MatrixXd::Ones(2, 3),
                                      Eigen::MatrixXd::Ones(2, 2), Eigen::MatrixXd::Zero(2, 3)),
                 0.01, 10, 50);
  EXPECT_EQ(mimo.curve_count(), 6);
}

TEST(FigureExport, WritesNonBlankPngAndWellFormedSvgAndPdf) {
  const fs::path d = temp_dir();
  widgets::BodePlot plot;
  plot.add_model("G", resonance(), 1, 100);
  const std::vector<QwtPlot*> plots{plot.magnitude_plot(), plot.phase_plot()};
  const QString png = QString::fromStdString((d / "bode.png").string());
  widgets::export_figure(plots, png.toStdString(), {800, 600, 100}, {3, 2});
  QImage img(png);
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.width(), 800);
  EXPECT_EQ(img.height(), 600);
  const double ink = ink_fraction(img);
  EXPECT_GT(ink, 0.01);  // axes, grid, curves, labels
  EXPECT_LT(ink, 0.6);   // not a filled block

  const QString svg = QString::fromStdString((d / "bode.svg").string());
  widgets::export_figure(plots, svg.toStdString(), {800, 600, 100});
  QFile f(svg);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  QXmlStreamReader xml(&f);
  int elements = 0;
  while (!xml.atEnd()) elements += xml.readNext() == QXmlStreamReader::StartElement;
  EXPECT_FALSE(xml.hasError()) << xml.errorString().toStdString();
  EXPECT_GT(elements, 20);

  const fs::path pdf = d / "bode.pdf";
  widgets::export_figure(plots, pdf.string(), {800, 600, 100});
  std::ifstream in(pdf, std::ios::binary);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content.rfind("%PDF-", 0), 0u);
  EXPECT_NE(content.find("%%EOF"), std::string::npos);

  EXPECT_THROW(widgets::export_figure(plots, (d / "x.bmp").string(), {}), InvalidInput);
  EXPECT_THROW(widgets::export_figure(plots, "/nonexistent_dir/x.png", {}), InvalidInput);
  EXPECT_FALSE(fs::exists(d / "x.bmp"));
  fs::remove_all(d);
}

TEST(OffscreenGl, RendersATriangleWithoutADisplay) {
  const QImage img = widgets::render_offscreen_gl(64, 48, [] {
    glViewport(0, 0, 64, 48);
    glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    // A red triangle covering the upper half: its apex is at the top of the image.
    glColor3f(1.0f, 0.0f, 0.0f);
    glBegin(GL_TRIANGLES);
    glVertex2f(-1.0f, 0.0f);
    glVertex2f(1.0f, 0.0f);
    glVertex2f(0.0f, 1.0f);
    glEnd();
  });
  ASSERT_EQ(img.width(), 64);
  ASSERT_EQ(img.height(), 48);
  EXPECT_EQ(img.pixelColor(32, 8), QColor(255, 0, 0));   // inside the triangle, near the top (image rows top-down)
  EXPECT_EQ(img.pixelColor(32, 40), QColor(0, 0, 255));  // lower half: clear colour
  EXPECT_EQ(img.pixelColor(2, 2), QColor(0, 0, 255));    // top-left corner outside the triangle
}

TEST(TimeSeriesAndOrbitPlots, RenderTheSimulatedSignals) {
  const fs::path d = temp_dir();
  std::vector<double> x(2000), y(2000);
  for (int k = 0; k < 2000; ++k) x[k] = 100e-6 * std::cos(k * 0.01), y[k] = -35e-6 + 100e-6 * std::sin(k * 0.01);
  widgets::TimeSeriesPlot ts("Rotor position", "Position [\u00b5m]");
  ts.add_series("x", x, 10000, 0, 1e6);
  ts.add_series("y", y, 10000, 0, 1e6);
  EXPECT_EQ(ts.curve_count(), 2);
  widgets::OrbitPlot orbit(x, y, 250e-6);
  const QString a = QString::fromStdString((d / "ts.png").string()), b = QString::fromStdString((d / "orbit.png").string());
  widgets::export_figure({ts.plot()}, a.toStdString(), {800, 400, 100});
  widgets::export_figure({orbit.plot()}, b.toStdString(), {500, 500, 100});
  EXPECT_GT(ink_fraction(QImage(a)), 0.01);
  EXPECT_GT(ink_fraction(QImage(b)), 0.01);
  if (std::getenv("AMBSTUDIO_KEEP_FIGURES")) return;  // for looking at them
  fs::remove_all(d);
}

namespace {

void show_at(QWidget& w, int width, int height) {
  w.resize(width, height);
  w.show();
  for (int i = 0; i < 5; ++i) QCoreApplication::processEvents();
}

void send_mouse(QWidget* target, QEvent::Type type, QPoint at, Qt::MouseButton button, Qt::MouseButtons buttons) {
  QMouseEvent e(type, QPointF(at), button, buttons, Qt::NoModifier);
  QCoreApplication::sendEvent(target, &e);
}

void drag(QWidget* canvas, Qt::MouseButton button, QPoint from, QPoint to) {
  send_mouse(canvas, QEvent::MouseButtonPress, from, button, button);
  send_mouse(canvas, QEvent::MouseMove, to, Qt::NoButton, button);
  send_mouse(canvas, QEvent::MouseButtonRelease, to, button, Qt::NoButton);
}

void click(QWidget* target) {
  send_mouse(target, QEvent::MouseButtonPress, QPoint(5, 5), Qt::LeftButton, Qt::LeftButton);
  send_mouse(target, QEvent::MouseButtonRelease, QPoint(5, 5), Qt::LeftButton, Qt::NoButton);
}

void wheel(QWidget* canvas, QPoint at, int delta) {
  QWheelEvent e(QPointF(at), QPointF(canvas->mapToGlobal(at)), QPoint(), QPoint(0, delta), Qt::NoButton, Qt::NoModifier,
                Qt::NoScrollPhase, false);
  QCoreApplication::sendEvent(canvas, &e);
}

QwtInterval x_of(const QwtPlot* p) { return p->axisInterval(QwtPlot::xBottom); }
QwtInterval y_of(const QwtPlot* p) { return p->axisInterval(QwtPlot::yLeft); }

void expect_interval(const QwtInterval& i, double lo, double hi, double tolerance) {
  EXPECT_NEAR(i.minValue(), lo, tolerance);
  EXPECT_NEAR(i.maxValue(), hi, tolerance);
}

std::vector<double> sine(int n, double amplitude) {
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) v[k] = amplitude * std::sin(k * 0.02);
  return v;
}

// Pixels per axis unit of the plot as drawn (its canvas maps).
double pixels_per_unit(const QwtPlot* p, int axis) {
  const QwtScaleMap m = p->canvasMap(axis);
  return m.pDist() / m.sDist();
}

QwtPlotCurve* curve_titled(const QwtPlot* p, const QString& title) {
  for (QwtPlotItem* item : p->itemList(QwtPlotItem::Rtti_PlotCurve))
    if (item->title().text() == title) return static_cast<QwtPlotCurve*>(item);
  return nullptr;
}

}  // namespace

TEST(PlotInteraction, ZoomToARectangleShowsItAndResetRestoresTheFullView) {
  widgets::TimeSeriesPlot ts("T", "Position [\u00b5m]");
  ts.add_series("x", sine(1000, 100), 1000);
  show_at(ts, 700, 400);
  QwtPlot* p = ts.plot();
  const QwtInterval x0 = x_of(p), y0 = y_of(p);
  // Reference: the rectangle asked for, and the autoscaled full view before it.
  widgets::interaction_of(p)->zoomer()->zoom(QRectF(0.2, -30, 0.3, 50));
  expect_interval(x_of(p), 0.2, 0.5, 1e-12);
  expect_interval(y_of(p), -30, 20, 1e-12);
  ts.reset_view();
  expect_interval(x_of(p), x0.minValue(), x0.maxValue(), 0);
  expect_interval(y_of(p), y0.minValue(), y0.maxValue(), 0);
  // A double-click on the canvas resets too.
  widgets::interaction_of(p)->zoomer()->zoom(QRectF(0.2, -30, 0.3, 50));
  send_mouse(p->canvas(), QEvent::MouseButtonDblClick, QPoint(50, 50), Qt::LeftButton, Qt::LeftButton);
  expect_interval(x_of(p), x0.minValue(), x0.maxValue(), 0);
  expect_interval(y_of(p), y0.minValue(), y0.maxValue(), 0);
}

TEST(PlotInteraction, RubberBandOnTheBodeLogAxisZoomsToTheDraggedFrequencies) {
  widgets::BodePlot plot;
  plot.add_model("G", resonance(), 1, 100, 200);
  show_at(plot, 800, 600);
  QwtPlot* m = plot.magnitude_plot();
  const QwtScaleMap xm = m->canvasMap(QwtPlot::xBottom), ym = m->canvasMap(QwtPlot::yLeft);
  ASSERT_EQ(xm.s1(), 1.0);
  ASSERT_EQ(xm.s2(), 100.0);
  // Reference: the closed-form log axis, f = 1 Hz · 100^((pixel − p1)/(p2 − p1)), and the linear dB axis.
  auto frequency_at = [&](int px) { return std::pow(100.0, (px - xm.p1()) / (xm.p2() - xm.p1())); };
  auto db_at = [&](int py) { return ym.s1() + (py - ym.p1()) / (ym.p2() - ym.p1()) * (ym.s2() - ym.s1()); };
  drag(m->canvas(), Qt::LeftButton, QPoint(150, 40), QPoint(450, 160));
  expect_interval(x_of(m), frequency_at(150), frequency_at(450), 1e-9);
  expect_interval(y_of(m), db_at(160), db_at(40), 1e-9);
  expect_interval(x_of(plot.phase_plot()), frequency_at(150), frequency_at(450), 1e-9);
}

TEST(PlotInteraction, BodeZoomPanAndResetCarryBetweenMagnitudeAndPhase) {
  widgets::BodePlot plot;
  plot.add_model("G", resonance(), 1, 100, 200);
  show_at(plot, 800, 600);
  QwtPlot *m = plot.magnitude_plot(), *ph = plot.phase_plot();
  const QwtInterval phase_y = y_of(ph), magnitude_y = y_of(m);
  widgets::interaction_of(m)->zoomer()->zoom(QRectF(5, -10, 15, 20));
  expect_interval(x_of(ph), 5, 20, 1e-12);
  expect_interval(y_of(ph), phase_y.minValue(), phase_y.maxValue(), 0);  // only x is shared
  drag(ph->canvas(), Qt::RightButton, QPoint(300, 60), QPoint(200, 60));  // pan the phase plot
  EXPECT_GT(x_of(ph).minValue(), 5.0);
  expect_interval(x_of(m), x_of(ph).minValue(), x_of(ph).maxValue(), 0);
  send_mouse(ph->canvas(), QEvent::MouseButtonDblClick, QPoint(50, 50), Qt::LeftButton, Qt::LeftButton);
  expect_interval(x_of(m), 1, 100, 0);  // the models' frequency span
  expect_interval(x_of(ph), 1, 100, 0);
  expect_interval(y_of(m), magnitude_y.minValue(), magnitude_y.maxValue(), 0);
}

TEST(PlotInteraction, WheelScalesTheViewByTheMagnifierFactorAboutTheCursor) {
  // Reference: one notch forward scales each interval by 0.8 (README), the point under the cursor staying put
  // (within 2 px: new tick labels may change the axes' widths, hence the canvas, by a pixel).
  widgets::TimeSeriesPlot ts("T", "Position [\u00b5m]");
  ts.add_series("x", sine(1000, 100), 1000);
  show_at(ts, 700, 400);
  QwtPlot* p = ts.plot();
  const QPoint at(200, 120);
  const QwtInterval x0 = x_of(p), y0 = y_of(p);
  const double vx = p->canvasMap(QwtPlot::xBottom).invTransform(at.x());
  const double vy = p->canvasMap(QwtPlot::yLeft).invTransform(at.y());
  wheel(p->canvas(), at, 120);
  EXPECT_NEAR(x_of(p).width(), 0.8 * x0.width(), 1e-12 * x0.width());
  EXPECT_NEAR(y_of(p).width(), 0.8 * y0.width(), 1e-12 * y0.width());
  EXPECT_NEAR(p->canvasMap(QwtPlot::xBottom).invTransform(at.x()), vx, 2 / pixels_per_unit(p, QwtPlot::xBottom));
  EXPECT_NEAR(p->canvasMap(QwtPlot::yLeft).invTransform(at.y()), vy, 2 / pixels_per_unit(p, QwtPlot::yLeft));
  wheel(p->canvas(), at, -120);
  EXPECT_NEAR(x_of(p).width(), x0.width(), 1e-12 * x0.width());

  // On the Bode's log axis the span in decades scales, and the frequency under the cursor stays.
  widgets::BodePlot bode;
  bode.add_model("G", resonance(), 1, 100, 200);
  show_at(bode, 800, 600);
  QwtPlot* m = bode.magnitude_plot();
  const double f = m->canvasMap(QwtPlot::xBottom).invTransform(at.x());
  wheel(m->canvas(), at, 120);
  EXPECT_NEAR(std::log10(x_of(m).maxValue() / x_of(m).minValue()), 0.8 * 2.0, 1e-9);
  const QwtScaleMap xm = m->canvasMap(QwtPlot::xBottom);
  EXPECT_NEAR(std::log10(xm.invTransform(at.x()) / f), 0, 2 * 1.6 / xm.pDist());  // 2 px of 1.6 decades
}

TEST(PlotInteraction, RightDragPansByTheDraggedPixels) {
  widgets::TimeSeriesPlot ts("T", "Position [\u00b5m]");
  ts.add_series("x", sine(1000, 100), 1000);
  show_at(ts, 700, 400);
  QwtPlot* p = ts.plot();
  const QwtInterval x0 = x_of(p), y0 = y_of(p);
  const double x_per_pixel = 1 / pixels_per_unit(p, QwtPlot::xBottom), y_per_pixel = 1 / pixels_per_unit(p, QwtPlot::yLeft);
  // Reference: the content follows the mouse, 100 px right and 20 px down: the view moves left and up.
  drag(p->canvas(), Qt::RightButton, QPoint(300, 150), QPoint(400, 170));
  expect_interval(x_of(p), x0.minValue() - 100 * x_per_pixel, x0.maxValue() - 100 * x_per_pixel, 1e-9 * x0.width());
  expect_interval(y_of(p), y0.minValue() + 20 * y_per_pixel, y0.maxValue() + 20 * y_per_pixel, 1e-9 * y0.width());
}

TEST(PlotInteraction, LegendEntriesShowAndHideTheirCurves) {
  widgets::BodePlot plot;
  plot.add_model("G", resonance(), 1, 100, 50);
  plot.add_model("H", resonance(), 1, 100, 50);
  show_at(plot, 800, 600);
  const auto magnitude = plot.magnitude_plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
  const auto phase = plot.phase_plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
  ASSERT_EQ(magnitude.size(), 2);
  ASSERT_EQ(phase.size(), 2);
  auto* legend = qobject_cast<QwtLegend*>(plot.magnitude_plot()->legend());
  ASSERT_NE(legend, nullptr);
  auto* entry = qobject_cast<QwtLegendLabel*>(legend->legendWidget(plot.magnitude_plot()->itemToInfo(magnitude[0])));
  ASSERT_NE(entry, nullptr);
  EXPECT_TRUE(entry->isChecked());  // checked = shown
  // Reference: the curves' own visibility; the entry of G hides G's magnitude and phase, not H's.
  click(entry);
  EXPECT_FALSE(entry->isChecked());
  EXPECT_FALSE(magnitude[0]->isVisible());
  EXPECT_FALSE(phase[0]->isVisible());
  EXPECT_TRUE(magnitude[1]->isVisible());
  EXPECT_TRUE(phase[1]->isVisible());
  click(entry);
  EXPECT_TRUE(magnitude[0]->isVisible());
  EXPECT_TRUE(phase[0]->isVisible());
}

TEST(PlotInteraction, ReadoutGivesTheCursorPositionInAxisUnitsOnALogAxis) {
  EXPECT_EQ(widgets::readout_text({"f", "Hz"}, {"", "dB"}, {12.3, 4.5}, {0.1, 0.1}), "f = 12.3 Hz, 4.5 dB");
  widgets::BodePlot plot;
  plot.add_model("G", resonance(), 1, 100, 200);
  show_at(plot, 800, 600);
  QwtPlot* m = plot.magnitude_plot();
  const QwtScaleMap xm = m->canvasMap(QwtPlot::xBottom), ym = m->canvasMap(QwtPlot::yLeft);
  const QPoint at(300, 120);
  // Reference: the closed-form log axis (as in the rubber-band test) and the linear dB axis.
  const double f = std::pow(100.0, (at.x() - xm.p1()) / (xm.p2() - xm.p1()));
  const double db = ym.s1() + (at.y() - ym.p1()) / (ym.p2() - ym.p1()) * (ym.s2() - ym.s1());
  const QwtPicker& picker = *widgets::interaction_of(m)->picker();
  const QString text = picker.trackerText(at).text();
  const QRegularExpressionMatch match = QRegularExpression("^f = ([0-9.]+) Hz, (-?[0-9.]+) dB$").match(text);
  ASSERT_TRUE(match.hasMatch()) << text.toStdString();
  const double pixel_f = f * std::log(100.0) / (xm.p2() - xm.p1()), pixel_db = ym.sDist() / ym.pDist();
  EXPECT_NEAR(match.captured(1).toDouble(), f, pixel_f);
  EXPECT_NEAR(match.captured(2).toDouble(), db, pixel_db);
}

TEST(PlotInteraction, TickLabelsDoNotOverlap) {
  // Reference: Qwt's own label sizes at the ticks' pixel positions; neighbouring labels must not touch.
  auto expect_apart = [](const QwtPlot* p, int axis, const char* what) {
    const QList<double> ticks = p->axisScaleDiv(axis).ticks(QwtScaleDiv::MajorTick);
    ASSERT_GE(ticks.size(), 2) << what;
    const QwtScaleMap map = p->canvasMap(axis);
    const QFont font = p->axisWidget(axis)->font();
    auto extent = [&](double v) {
      const QSizeF s = p->axisScaleDraw(axis)->labelSize(font, v);
      return axis == QwtPlot::xBottom ? s.width() : s.height();
    };
    for (int i = 0; i + 1 < ticks.size(); ++i)
      EXPECT_GT(std::abs(map.transform(ticks[i + 1]) - map.transform(ticks[i])), 0.5 * (extent(ticks[i]) + extent(ticks[i + 1])))
          << what << " ticks " << ticks[i] << " and " << ticks[i + 1];
  };
  widgets::OrbitPlot orbit(sine(100, 1e-4), sine(100, 1e-4), 250e-6);
  show_at(orbit, 220, 600);
  expect_apart(orbit.plot(), QwtPlot::xBottom, "narrow orbit, x");
  show_at(orbit, 600, 160);
  expect_apart(orbit.plot(), QwtPlot::yLeft, "flat orbit, y");
  widgets::TimeSeriesPlot ts("T", "Position [\u00b5m]");
  ts.add_series("x", sine(1000, 100), 1000);
  show_at(ts, 260, 180);
  expect_apart(ts.plot(), QwtPlot::xBottom, "small time series, x");
  expect_apart(ts.plot(), QwtPlot::yLeft, "small time series, y");
}

TEST(OrbitPlot, OneMicrometreIsEquallyLongOnBothAxesWhateverTheShape) {
  widgets::OrbitPlot orbit(sine(100, 1e-4), sine(100, 1e-4), 250e-6);
  QwtPlot* p = orbit.plot();
  // Reference: the canvas maps the plot draws with; over the retainer's 500 µm diameter within 1 px.
  auto expect_round = [&](const char* what) {
    EXPECT_LT(std::abs(pixels_per_unit(p, QwtPlot::xBottom) - pixels_per_unit(p, QwtPlot::yLeft)) * 500, 1.0) << what;
  };
  for (auto [w, h] : {std::pair{800, 300}, {300, 800}}) {
    show_at(orbit, w, h);
    expect_round(w > h ? "wide" : "tall");
    EXPECT_LE(x_of(p).minValue(), -275);  // the home view, ±1.1 × the clearance, stays whole
    EXPECT_LE(y_of(p).minValue(), -275);
    EXPECT_GE(x_of(p).maxValue(), 275);
    EXPECT_GE(y_of(p).maxValue(), 275);
  }
  // A zoom rectangle of another shape than the canvas is widened to fit, not stretched.
  widgets::interaction_of(p)->zoomer()->zoom(QRectF(-100, -10, 200, 20));
  expect_round("zoomed");
  EXPECT_LE(x_of(p).minValue(), -100);
  EXPECT_GE(x_of(p).maxValue(), 100);
  EXPECT_LE(y_of(p).minValue(), -10);
  EXPECT_GE(y_of(p).maxValue(), 10);
}

TEST(OrbitPlot, ExportedRetainerCircleIsAsWideAsItIsHigh) {
  const fs::path d = temp_dir();
  widgets::OrbitPlot orbit(sine(100, 1e-4), sine(100, 1e-4), 250e-6);  // never shown, as in the CLI
  QwtPlotCurve* circle = curve_titled(orbit.plot(), "retainer bearing");
  ASSERT_NE(circle, nullptr);
  // Drawn solid red, without the legend (its icon would be red too), so that its pixels are the only red ones.
  circle->setPen(QPen(Qt::red, 1));
  orbit.plot()->insertLegend(nullptr);
  for (auto [w, h] : {std::pair{900, 400}, {400, 900}}) {
    const std::string png = (d / "orbit.png").string();
    orbit.export_image(png, {w, h, 100});
    const QImage img(QString::fromStdString(png));
    int left = img.width(), right = -1, top = img.height(), bottom = -1;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        const QColor c = img.pixelColor(x, y);
        if (c.red() - c.green() > 100 && c.red() - c.blue() > 100)
          left = std::min(left, x), right = std::max(right, x), top = std::min(top, y), bottom = std::max(bottom, y);
      }
    // Reference: a circle's horizontal and vertical diameters are equal.
    EXPECT_GT(right - left, 100) << w << "x" << h;
    EXPECT_NEAR(right - left, bottom - top, 2) << w << "x" << h;
  }
  fs::remove_all(d);
}

TEST(FigureExport, LeavesTheRubberBandAndReadoutOutOfTheImage) {
  const fs::path d = temp_dir();
  widgets::BodePlot plot;
  plot.add_model("G", resonance(), 1, 100, 200);
  show_at(plot, 800, 600);
  const std::string before = (d / "before.png").string(), during = (d / "during.png").string();
  plot.export_image(before, {600, 400, 100});
  // Reference: the image before the mouse moved; the tracker text and a rubber band in progress are overlays.
  QWidget* canvas = plot.magnitude_plot()->canvas();
  send_mouse(canvas, QEvent::MouseMove, QPoint(200, 100), Qt::NoButton, Qt::NoButton);
  send_mouse(canvas, QEvent::MouseButtonPress, QPoint(200, 100), Qt::LeftButton, Qt::LeftButton);
  send_mouse(canvas, QEvent::MouseMove, QPoint(400, 150), Qt::NoButton, Qt::LeftButton);
  plot.export_image(during, {600, 400, 100});
  EXPECT_EQ(QImage(QString::fromStdString(before)), QImage(QString::fromStdString(during)));
  fs::remove_all(d);
}

TEST(PlotView, ExportsTheCurvesSamplesAsCsvThatReadsBack) {
  const fs::path d = temp_dir();
  widgets::TimeSeriesPlot ts("Rotor position", "Position [\u00b5m]");
  const std::vector<double> a{1e-6, -2e-6, 3.5e-6, 0.1e-6, 7e-6}, b{-4e-6, 5e-6, 6e-6};
  ts.add_series("x", a, 1000, 0.5, 1e6);
  ts.add_series("y", b, 2000, 0.25, 1e6);
  const std::string path = (d / "data.csv").string();
  ts.export_data(path);
  io::ReadOptions no_time;
  no_time.rate_hz = 1;  // rows are samples of several curves, not a time base
  const io::TimeSeries back = io::read_csv(path, no_time);
  ASSERT_EQ(back.names, (std::vector<std::string>{"curve", "x", "y"}));
  ASSERT_EQ(back.samples(), 8);
  // Reference: the samples as TimeSeriesPlot documents them, t0 + k / rate and scale × value, bit for bit.
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(back.values(k, 0), 1);
    EXPECT_EQ(back.values(k, 1), 0.5 + double(k) / 1000);
    EXPECT_EQ(back.values(k, 2), 1e6 * a[k]);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(back.values(5 + k, 0), 2);
    EXPECT_EQ(back.values(5 + k, 1), 0.25 + double(k) / 2000);
    EXPECT_EQ(back.values(5 + k, 2), 1e6 * b[k]);
  }
  const std::string text = io::read_text_file(path);
  EXPECT_NE(text.find("# curve 2 \"y\": x = Time [s], y = Position [\u00b5m]\n"), std::string::npos) << text.substr(0, 300);
  EXPECT_THROW(ts.export_data((d / "data.txt").string()), InvalidInput);
  fs::remove_all(d);
}

// The Monte Carlo figure draws each trial once, in the colour of its outcome, and its running estimate ends at
// the study's p̂ within its interval; two drawn parameters go against each other. M: ẋ = (−1 + 2δ₁ + δ₂) x.
TEST(MonteCarloPlot, DrawsEveryTrialByOutcomeAndTheEstimateEndsAtTheStudysValue) {
  validate::LtiStudy study;
  study.model = lti::StateSpace(Eigen::MatrixXd::Constant(1, 1, -1), Eigen::MatrixXd::Ones(1, 2),
                                (Eigen::MatrixXd(2, 1) << 2, 1).finished(), Eigen::MatrixXd::Zero(2, 2));
  study.blocks = mu::BlockStructure::parse("r1,r1");
  validate::MonteCarloOptions options;
  options.trials = 300;
  jobs::ThreadPool pool(1);
  const validate::MonteCarloResult r = validate::run_lti_monte_carlo(study, options, pool);
  widgets::MonteCarloPlot plot;
  plot.resize(800, 600);
  plot.set_result(r);
  EXPECT_EQ(plot.point_counts()[1], int(r.estimate.unstable));
  EXPECT_EQ(plot.point_counts()[0] + plot.point_counts()[1], 300);
  const QwtPlotItemList curves = plot.estimate_plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
  ASSERT_EQ(curves.size(), 1);
  const auto* estimate = static_cast<const QwtPlotCurve*>(curves[0]);
  EXPECT_DOUBLE_EQ(estimate->sample(int(estimate->dataSize()) - 1).y(), r.estimate.p);
  EXPECT_DOUBLE_EQ(estimate->sample(int(estimate->dataSize()) - 1).x(), 300.0);
  EXPECT_EQ(plot.draws_plot()->axisTitle(QwtPlot::xBottom).text(), "delta1");
  EXPECT_EQ(plot.draws_plot()->axisTitle(QwtPlot::yLeft).text(), "delta2");
  // Every drawn point lies where the closed form puts it: unstable iff −1 + 2δ₁ + δ₂ ≥ 0.
  for (const QwtPlotItem* item : plot.draws_plot()->itemList(QwtPlotItem::Rtti_PlotCurve)) {
    const auto* c = static_cast<const QwtPlotCurve*>(item);
    const bool unstable = c->title().text().startsWith("unstable");
    for (size_t k = 0; k < c->dataSize(); ++k) EXPECT_EQ(-1 + 2 * c->sample(int(k)).x() + c->sample(int(k)).y() >= 0, unstable);
  }
}

// A μ peak at either end of the sweep (at DC, drawn at the lowest positive frequency, or at Nyquist, the last
// point): the peak's marker, a 10 px diamond with a 1 px pen, stays whole inside the canvas, its centre at
// least half its width plus the pen from the edge.
// Reference: the μ file's own numbers. A dithered study's curve (mu --dither) is drawn beside the real bounds,
// named with its ε, sample for sample, and the axis makes room for it (the dithered μ exceeds the real one).
TEST(MuPlot, DrawsTheDitheredLowerBoundApart) {
  mu::MuCurves c;
  c.frequency_hz = {0, 1, 10, 100};
  c.upper = {1.0, 0.6, 0.3, 0.1};
  c.lower = {1.0, 0.5, 0.3, 0.1};
  c.dithered_lower = {1.06, 0.7, 0.35, 0.12};
  c.dither = 0.05;
  c.peak_upper = 1.0, c.margin = 1.0;
  widgets::MuPlot plot;
  show_at(plot, 900, 600);
  plot.set_curves(c);
  const QwtPlotCurve* dithered = nullptr;
  for (const QwtPlotItem* item : plot.plot()->itemList(QwtPlotItem::Rtti_PlotCurve))
    if (item->title().text().startsWith("dithered")) dithered = static_cast<const QwtPlotCurve*>(item);
  ASSERT_NE(dithered, nullptr);
  EXPECT_EQ(dithered->title().text(), QString("dithered lower bound (\u03b5 = 0.05)"));
  ASSERT_EQ(dithered->dataSize(), 4u);
  for (size_t k = 0; k < 4; ++k) EXPECT_EQ(dithered->sample(k).y(), c.dithered_lower[k]);
  EXPECT_GE(plot.plot()->axisScaleDiv(QwtPlot::yLeft).upperBound(), 1.06);
}

TEST(MuPlot, PeakMarkerAtEitherEndOfTheSweepStaysInsideTheCanvas) {
  for (const bool at_dc : {true, false}) {
    mu::MuCurves c;
    c.frequency_hz = {0, 1, 10, 100, 500};
    c.upper = at_dc ? std::vector<double>{0.8, 0.5, 0.2, 0.1, 0.1} : std::vector<double>{0.1, 0.1, 0.2, 0.5, 0.8};
    c.lower = c.upper;
    c.peak_upper = 0.8, c.peak_frequency_hz = at_dc ? 0 : 500, c.margin = 1.25;
    widgets::MuPlot plot;
    show_at(plot, 1000, 700);
    plot.set_curves(c);
    const QwtPlotMarker* peak = nullptr;
    for (const QwtPlotItem* item : plot.plot()->itemList(QwtPlotItem::Rtti_PlotMarker))
      if (static_cast<const QwtPlotMarker*>(item)->symbol()) peak = static_cast<const QwtPlotMarker*>(item);
    ASSERT_NE(peak, nullptr);
    EXPECT_EQ(peak->xValue(), at_dc ? 1.0 : 500.0);
    const QwtScaleMap map = plot.plot()->canvasMap(QwtPlot::xBottom);
    const double x = map.transform(peak->xValue()), half = 0.5 * peak->symbol()->size().width() + 1;
    EXPECT_GE(x - std::min(map.p1(), map.p2()), half) << (at_dc ? "DC" : "Nyquist");
    EXPECT_GE(std::max(map.p1(), map.p2()) - x, half) << (at_dc ? "DC" : "Nyquist");
  }
}
