// Widgets: the Bode plot draws what the engine computes and exports real PNG/SVG/PDF files;
// OSMesa renders an OpenGL scene with no display.
#include <gtest/gtest.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include <GL/gl.h>
#include <QFile>
#include <QImage>
#include <QXmlStreamReader>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "lti/transfer_function.hpp"
#include "widgets/bode_plot.hpp"
#include "widgets/figure_export.hpp"
#include "widgets/offscreen_gl.hpp"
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
