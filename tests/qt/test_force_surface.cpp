// The force surface of figure 3.3 (reference section 3.2.1; issue 11, "One OpenGL view") drawn by one GL
// code path: headless through OSMesa, tested by pixels (the same inputs twice give the same image, the
// image is not blank and spans the colour map, another viewpoint gives another image), the QOpenGLWidget's
// mouse rotation, and `ambstudio-cli figure force-surface`.
#include <gtest/gtest.h>

#include <QApplication>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "amb/force_surface.hpp"
#include "app/cli/cli_app.hpp"
#include "qt/qt_test_support.hpp"
#include "widgets/force_surface_view.hpp"

using namespace ambstudio;
using qt_tests::CliRun;
using qt_tests::run_cli_args;
namespace fs = std::filesystem;

namespace {

const amb::ForceSurface& sensed_surface() {
  static const amb::ForceSurface s = amb::force_surface(amb::load_system("sensed"));
  return s;
}

long pixels_where(const QImage& img, const std::function<bool(QColor)>& test) {
  long n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) n += test(img.pixelColor(x, y));
  return n;
}

long differing_pixels(const QImage& a, const QImage& b) {
  long n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) n += a.pixel(x, y) != b.pixel(x, y);
  return n;
}

// Near a colour (the colour map's ends: viridis purple 0.267, 0.004, 0.329 and yellow 0.993, 0.906, 0.144).
std::function<bool(QColor)> near(double r, double g, double b) {
  return [=](QColor c) { return std::abs(c.redF() - r) + std::abs(c.greenF() - g) + std::abs(c.blueF() - b) < 0.12; };
}


}  // namespace

TEST(ForceSurfaceRender, SameInputsGiveTheSameImageAndAnotherViewAnotherImage) {
  const widgets::SurfaceAngles view;
  const QImage a = widgets::render_force_surface(sensed_surface(), view, 640, 480);
  const QImage b = widgets::render_force_surface(sensed_surface(), view, 640, 480);
  ASSERT_EQ(a.size(), QSize(640, 480));
  EXPECT_EQ(differing_pixels(a, b), 0);
  EXPECT_TRUE(a == b);
  // Not blank: the surface, its wireframe and the labels cover a good part of the image, and the surface
  // spans the colour map from the most negative force (purple) to the most positive (yellow).
  const long total = 640L * 480L, ink = pixels_where(a, [](QColor c) { return c != QColor(Qt::white); });
  EXPECT_GT(ink, total / 5);
  EXPECT_LT(ink, total * 9 / 10);
  EXPECT_GT(pixels_where(a, near(0.267, 0.004, 0.329)), 100);
  EXPECT_GT(pixels_where(a, near(0.993, 0.906, 0.144)), 100);
  // Another azimuth: another picture (most of the surface moves).
  const QImage c = widgets::render_force_surface(sensed_surface(), {.azimuth_deg = 60, .elevation_deg = 30}, 640, 480);
  EXPECT_GT(differing_pixels(a, c), total / 10);
  // Saturation on at B_sat 0.5 T bends the surface: the drawing follows the data.
  const amb::ForceSurface saturated = amb::force_surface(amb::load_system("sensed", {{"saturation_flux_density", "0.5"}}),
                                                         {.saturation = true});
  EXPECT_GT(differing_pixels(a, widgets::render_force_surface(saturated, view, 640, 480)), total / 100);
}

TEST(ForceSurfaceView, DraggingRotatesTheView) {
  widgets::ForceSurfaceView view(sensed_surface());
  EXPECT_EQ(view.surface().force.rows(), 41);
  view.resize(400, 300);
  const QPoint start(200, 150);
  QMouseEvent press(QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
  QCoreApplication::sendEvent(&view, &press);
  QMouseEvent move(QEvent::MouseMove, start + QPoint(40, -20), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
  QCoreApplication::sendEvent(&view, &move);
  EXPECT_DOUBLE_EQ(view.angles().azimuth_deg, -37.5 - 20);  // 0.5° a pixel
  EXPECT_DOUBLE_EQ(view.angles().elevation_deg, 30 - 10);
  view.set_angles({.azimuth_deg = 200, .elevation_deg = 120});
  EXPECT_DOUBLE_EQ(view.angles().azimuth_deg, -160);
  EXPECT_DOUBLE_EQ(view.angles().elevation_deg, 90);
}

TEST(ForceSurfaceView, DrawsTheSameSurfaceAsTheHeadlessPathWhereOpenGlExists) {
  // Qt's offscreen platform (CI) has no OpenGL context; under a real X server (QT_QPA_PLATFORM=xcb with Xvfb)
  // the widget renders through the same GL code.
  QOpenGLContext probe;
  if (!probe.create()) GTEST_SKIP() << "no OpenGL context on the platform '" << QGuiApplication::platformName().toStdString() << "'";
  widgets::ForceSurfaceView view(sensed_surface());
  view.resize(640, 480);
  view.show();
  QCoreApplication::processEvents();
  // The widget as shown: the GL drawing with the labels' child widget over it.
  const QImage grabbed = view.grab().toImage().convertToFormat(QImage::Format_ARGB32);
  const QImage headless = widgets::render_force_surface(sensed_surface(), view.angles(), grabbed.width(), grabbed.height());
  // The GL rasterisers differ a little at edges; the purple and yellow ends of the surface are there alike.
  EXPECT_GT(pixels_where(grabbed, near(0.993, 0.906, 0.144)), 100);
  EXPECT_GT(pixels_where(grabbed, near(0.267, 0.004, 0.329)), 100);
  EXPECT_LT(differing_pixels(grabbed, headless), grabbed.width() * grabbed.height() / 5);
}

TEST(CliForceSurface, WritesAPngWithTheSurfaceNumbersAndRefusesVectorFormats) {
  const fs::path d = fs::temp_directory_path() / ("ambstudio_surface_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string png = (d / "surface.png").string();
  const CliRun r = run_cli_args({"--json", "figure", "force-surface", "--system", "sensed", "--out", png, "--width", "500",
                                 "--height", "400", "--saturation", "off", "--azimuth", "30"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["out"], png);
  EXPECT_EQ(j["width"], 500);
  EXPECT_EQ(j["kind"], "force-surface");
  EXPECT_EQ(j["saturation"], false);
  EXPECT_EQ(j["azimuth_deg"], 30.0);
  EXPECT_NEAR(j["current_stiffness"].get<double>(), sensed_surface().current_stiffness, 1e-9);
  EXPECT_GT(j["plane"]["r_squared"].get<double>(), 0.9);
  const QImage written(QString::fromStdString(png));
  EXPECT_EQ(written.size(), QSize(500, 400));
  EXPECT_EQ(written.convertToFormat(QImage::Format_ARGB32),
            widgets::render_force_surface(sensed_surface(), {.azimuth_deg = 30}, 500, 400));
  // An OpenGL render is a raster: .svg and .pdf are invalid input, naming the file; no file is left.
  const CliRun svg = run_cli_args({"--json", "figure", "force-surface", "--system", "sensed", "--out", (d / "s.svg").string()});
  EXPECT_EQ(svg.code, 3);
  EXPECT_NE(svg.out.find("only .png"), std::string::npos) << svg.out;
  EXPECT_FALSE(fs::exists(d / "s.svg"));
  EXPECT_EQ(run_cli_args({"figure", "force-surface", "--system", "nosuch", "--out", png}).code, 3);
  EXPECT_EQ(run_cli_args({"figure", "force-surface", "--out", png}).code, 2);                            // --system missing
  EXPECT_EQ(run_cli_args({"figure", "force-surface", "--system", "sensed", "--from", "m.json", "--out", png}).code, 2);
  EXPECT_EQ(run_cli_args({"figure", "bode", "--system", "sensed", "--from", "m.json", "--out", png}).code, 2);
  EXPECT_EQ(run_cli_args({"figure", "force-surface", "--system", "sensed", "--width", "5000", "--out", png}).code, 2);
  fs::remove_all(d);
}
