#include "widgets/force_surface_view.hpp"

#include <QBuffer>
#include <QFontMetricsF>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QPainter>
#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <Eigen/Dense>

#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "widgets/offscreen_gl.hpp"

namespace ambstudio::widgets {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kBoxHeight = 0.75;  // the force axis spans ±0.75 of the box, position and current ±1

// The OpenGL 1.x functions the drawing uses, resolved through the current context.
struct Gl {
  void (*Viewport)(GLint, GLint, GLsizei, GLsizei);
  void (*ClearColor)(GLfloat, GLfloat, GLfloat, GLfloat);
  void (*Clear)(GLbitfield);
  void (*Enable)(GLenum);
  void (*Disable)(GLenum);
  void (*DepthFunc)(GLenum);
  void (*MatrixMode)(GLenum);
  void (*LoadMatrixd)(const GLdouble*);
  void (*LoadIdentity)();
  void (*PolygonOffset)(GLfloat, GLfloat);
  void (*LineWidth)(GLfloat);
  void (*Begin)(GLenum);
  void (*End)();
  void (*Color3d)(GLdouble, GLdouble, GLdouble);
  void (*Vertex3d)(GLdouble, GLdouble, GLdouble);

  explicit Gl(const GlFunctionResolver& resolve) {
    auto get = [&](auto& f, const char* name) {
      void* p = resolve(name);
      if (!p) throw NumericalFailure(std::string("OpenGL: the context has no ") + name);
      f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(p);
    };
    get(Viewport, "glViewport");
    get(ClearColor, "glClearColor");
    get(Clear, "glClear");
    get(Enable, "glEnable");
    get(Disable, "glDisable");
    get(DepthFunc, "glDepthFunc");
    get(MatrixMode, "glMatrixMode");
    get(LoadMatrixd, "glLoadMatrixd");
    get(LoadIdentity, "glLoadIdentity");
    get(PolygonOffset, "glPolygonOffset");
    get(LineWidth, "glLineWidth");
    get(Begin, "glBegin");
    get(End, "glEnd");
    get(Color3d, "glColor3d");
    get(Vertex3d, "glVertex3d");
  }
};

// Viridis at nine points, interpolated linearly.
Eigen::Vector3d colour_of(double t) {
  static const std::array<Eigen::Vector3d, 9> map = {{{0.267, 0.004, 0.329}, {0.278, 0.176, 0.482}, {0.231, 0.322, 0.545},
                                                      {0.173, 0.447, 0.557}, {0.129, 0.569, 0.549}, {0.122, 0.627, 0.533},
                                                      {0.369, 0.788, 0.384}, {0.678, 0.863, 0.188}, {0.993, 0.906, 0.144}}};
  t = std::clamp(t, 0.0, 1.0) * (map.size() - 1);
  const int k = std::min(int(t), int(map.size()) - 2);
  return map[k] + (t - k) * (map[k + 1] - map[k]);
}

// Ticks at 1, 2 or 5 × 10^k inside [lo, hi], about `count` of them.
std::vector<double> nice_ticks(double lo, double hi, int count) {
  const double raw = (hi - lo) / count, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = magnitude * (raw / magnitude < 1.5 ? 1 : raw / magnitude < 3.5 ? 2 : raw / magnitude < 7.5 ? 5 : 10);
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return ticks;
}

// The surface in the unit box and the view of it: world (X, Y, Z) = (position, current, force) scaled to
// ±1, ±1, ±kBoxHeight; `clip` maps world points to OpenGL's normalised device coordinates.
struct View {
  double y_range, i_range, f_lo, f_hi;
  Eigen::Matrix4d clip;
  double width, height;

  View(const amb::ForceSurface& s, const SurfaceAngles& a, double w, double h) : width(w), height(h) {
    y_range = std::max(std::abs(s.position(0)), std::abs(s.position(s.position.size() - 1)));
    i_range = std::max(std::abs(s.current(0)), std::abs(s.current(s.current.size() - 1)));
    f_lo = s.force.minCoeff(), f_hi = s.force.maxCoeff();
    if (!(f_hi > f_lo)) f_lo -= 1, f_hi += 1;  // a flat surface still gets an axis
    // MATLAB's view(az, el): camera direction c, screen right r, screen up u = c × r.
    const double az = a.azimuth_deg * kDeg, el = a.elevation_deg * kDeg;
    const Eigen::Vector3d c(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el), std::sin(el)), r(std::cos(az), std::sin(az), 0);
    const Eigen::Vector3d u = c.cross(r);
    Eigen::Matrix3d rot;
    rot << r.transpose(), u.transpose(), c.transpose();
    // Fit the box's corners into the plot area (fractions of the viewport, room for labels).
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d v = rot * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? kBoxHeight : -kBoxHeight);
      lo = lo.cwiseMin(v.head<2>()), hi = hi.cwiseMax(v.head<2>());
    }
    const double left = 0.14 * w, right = 0.80 * w, top = 0.14 * h, bottom = 0.86 * h;
    const double scale = std::min((right - left) / (hi.x() - lo.x()), (bottom - top) / (hi.y() - lo.y()));
    const Eigen::Vector2d centre = (lo + hi) / 2;
    const double px = (left + right) / 2, py = (top + bottom) / 2;  // pixel centre (top-down y)
    // view → NDC: x_ndc = 2 (px + scale (x − cx))/w − 1, y_ndc = 1 − 2 (py − scale (y − cy))/h, z_ndc = −z/2.
    Eigen::Matrix4d ndc = Eigen::Matrix4d::Zero();
    ndc(0, 0) = 2 * scale / w, ndc(0, 3) = 2 * (px - scale * centre.x()) / w - 1;
    ndc(1, 1) = 2 * scale / h, ndc(1, 3) = 1 - 2 * (py + scale * centre.y()) / h;
    ndc(2, 2) = -0.5, ndc(3, 3) = 1;
    Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
    world.topLeftCorner<3, 3>() = rot;
    clip = ndc * world;
  }
  Eigen::Vector3d world(double y, double i, double f) const {
    return {y / y_range, i / i_range, kBoxHeight * (2 * (f - f_lo) / (f_hi - f_lo) - 1)};
  }
  double box_z(double f) const { return kBoxHeight * (2 * (f - f_lo) / (f_hi - f_lo) - 1); }
  QPointF pixel(const Eigen::Vector3d& p) const {
    const Eigen::Vector4d q = clip * p.homogeneous();
    return {(q.x() + 1) / 2 * width, (1 - q.y()) / 2 * height};
  }
};

void vertex(const Gl& gl, const Eigen::Vector3d& p) { gl.Vertex3d(p.x(), p.y(), p.z()); }

std::vector<int> every(int n, int most) {  // indices 0 … n−1, at most `most` of them, the ends included
  const int step = std::max(1, (n - 1 + most - 2) / (most - 1));
  std::vector<int> k;
  for (int j = 0; j < n - 1; j += step) k.push_back(j);
  k.push_back(n - 1);
  return k;
}

QString number(double v) { return QString::number(v, 'g', 4).replace('-', QChar(0x2212)); }

// Text centred at `anchor` pushed outward along the unit vector `d` by `gap` plus half its size.
void text_at(QPainter& p, const QPointF& anchor, QPointF d, const QString& text, double gap = 6) {
  const double n = std::hypot(d.x(), d.y());
  d = n > 0 ? d / n : QPointF(0, 1);
  const QSizeF size = QFontMetricsF(p.font()).size(0, text);
  const QPointF c = anchor + d * gap + QPointF(d.x() * size.width() / 2, d.y() * size.height() / 2);
  p.drawText(QRectF(c.x() - size.width() / 2, c.y() - size.height() / 2, size.width(), size.height()), Qt::AlignCenter, text);
}

}  // namespace

void draw_force_surface_gl(const GlFunctionResolver& resolve, const amb::ForceSurface& s, const SurfaceAngles& angles, int width,
                           int height) {
  const Gl gl(resolve);
  const View v(s, angles, width, height);
  gl.Viewport(0, 0, width, height);
  gl.ClearColor(1, 1, 1, 1);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadMatrixd(v.clip.data());  // Eigen is column-major, as OpenGL
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LEQUAL);

  // Floor grid at the position and current ticks, and the box's edges.
  const double floor = -kBoxHeight;
  gl.LineWidth(1);
  gl.Begin(GL_LINES);
  gl.Color3d(0.85, 0.85, 0.85);
  for (double t : nice_ticks(-v.y_range, v.y_range, 6))
    vertex(gl, {t / v.y_range, -1, floor}), vertex(gl, {t / v.y_range, 1, floor});
  for (double t : nice_ticks(-v.i_range, v.i_range, 6))
    vertex(gl, {-1, t / v.i_range, floor}), vertex(gl, {1, t / v.i_range, floor});
  gl.Color3d(0.55, 0.55, 0.55);
  for (int k = 0; k < 8; ++k)
    for (int axis = 0; axis < 3; ++axis) {
      if (k & (1 << axis)) continue;  // each edge once: from the corner with that coordinate low
      const Eigen::Vector3d a(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? kBoxHeight : -kBoxHeight);
      Eigen::Vector3d b = a;
      b(axis) = axis == 2 ? kBoxHeight : 1;
      vertex(gl, a), vertex(gl, b);
    }
  gl.End();

  // The surface, coloured by force, pushed back a little so that its wireframe stays in front of it.
  const Eigen::Index rows = s.force.rows(), cols = s.force.cols();
  auto point = [&](Eigen::Index r, Eigen::Index c) { return v.world(s.position(r), s.current(c), s.force(r, c)); };
  auto colour = [&](Eigen::Index r, Eigen::Index c) {
    const Eigen::Vector3d rgb = colour_of((s.force(r, c) - v.f_lo) / (v.f_hi - v.f_lo));
    gl.Color3d(rgb.x(), rgb.y(), rgb.z());
  };
  gl.Enable(GL_POLYGON_OFFSET_FILL);
  gl.PolygonOffset(1, 1);
  gl.Begin(GL_QUADS);
  for (Eigen::Index r = 0; r + 1 < rows; ++r)
    for (Eigen::Index c = 0; c + 1 < cols; ++c)
      for (auto [rr, cc] : {std::pair{r, c}, {r + 1, c}, {r + 1, c + 1}, {r, c + 1}}) colour(rr, cc), vertex(gl, point(rr, cc));
  gl.End();
  gl.Disable(GL_POLYGON_OFFSET_FILL);

  // Wireframe along at most 21 grid lines each way.
  gl.Color3d(0.2, 0.2, 0.2);
  for (int r : every(int(rows), 21)) {
    gl.Begin(GL_LINE_STRIP);
    for (Eigen::Index c = 0; c < cols; ++c) vertex(gl, point(r, c));
    gl.End();
  }
  for (int c : every(int(cols), 21)) {
    gl.Begin(GL_LINE_STRIP);
    for (Eigen::Index r = 0; r < rows; ++r) vertex(gl, point(r, c));
    gl.End();
  }
  gl.Disable(GL_DEPTH_TEST);  // as QPainter expects to find it
}

void paint_force_surface_labels(QPainter& p, const amb::ForceSurface& s, const SurfaceAngles& angles, int width, int height) {
  const View v(s, angles, width, height);
  p.save();
  p.setRenderHint(QPainter::Antialiasing);
  p.setRenderHint(QPainter::TextAntialiasing);
  QFont font = p.font();
  font.setPixelSize(std::clamp(int(std::min(width, height) / 45), 9, 28));
  p.setFont(font);
  p.setPen(Qt::black);
  const double floor = -kBoxHeight;
  const QPointF box_centre = v.pixel({0, 0, floor});

  // The floor edge of an axis nearest the viewer (lowest on the screen), ticks and title outward of it.
  auto floor_axis = [&](bool along_position, double range, double scale, const QString& title) {
    double best = -1e9, other = 1;
    for (double o : {-1.0, 1.0}) {
      const Eigen::Vector3d mid = along_position ? Eigen::Vector3d(0, o, floor) : Eigen::Vector3d(o, 0, floor);
      if (v.pixel(mid).y() > best) best = v.pixel(mid).y(), other = o;
    }
    auto at = [&](double t) { return along_position ? Eigen::Vector3d(t, other, floor) : Eigen::Vector3d(other, t, floor); };
    const QPointF outward = v.pixel(at(0)) - box_centre;
    for (double t : nice_ticks(-range, range, 6)) {
      const QPointF a = v.pixel(at(t / range));
      p.drawLine(a, a + outward / std::max(1.0, std::hypot(outward.x(), outward.y())) * 4);
      text_at(p, a, outward, number(t * scale));
    }
    text_at(p, v.pixel(at(0)), outward, title, 10 + QFontMetricsF(p.font()).height() * 1.2);
  };
  floor_axis(true, v.y_range, 1e6, QString::fromUtf8("rotor position y [µm]"));
  floor_axis(false, v.i_range, 1, QString::fromUtf8("control current i_y [A]"));

  // The force axis on the vertical edge leftmost on the screen.
  Eigen::Vector3d edge(-1, -1, 0);
  for (double a : {-1.0, 1.0})
    for (double b : {-1.0, 1.0})
      if (v.pixel({a, b, 0}).x() < v.pixel(edge).x()) edge = {a, b, 0};
  double widest = 0;
  for (double t : nice_ticks(v.f_lo, v.f_hi, 6)) {
    const QPointF a = v.pixel({edge.x(), edge.y(), v.box_z(t)});
    p.drawLine(a, a - QPointF(4, 0));
    text_at(p, a, {-1, 0}, number(t));
    widest = std::max(widest, QFontMetricsF(p.font()).size(0, number(t)).width());
  }
  const QPointF mid = v.pixel({edge.x(), edge.y(), 0});
  p.save();
  p.translate(mid.x() - widest - 14 - QFontMetricsF(p.font()).height() / 2, mid.y());
  p.rotate(-90);
  p.drawText(QRectF(-200, -20, 400, 40), Qt::AlignCenter, QString::fromUtf8("force F_y [N]"));
  p.restore();

  // Colour bar at the right.
  const QRectF bar(0.86 * width, 0.2 * height, 0.025 * width, 0.6 * height);
  QLinearGradient gradient(bar.bottomLeft(), bar.topLeft());
  for (int k = 0; k <= 16; ++k) {
    const Eigen::Vector3d c = colour_of(k / 16.0);
    gradient.setColorAt(k / 16.0, QColor::fromRgbF(c.x(), c.y(), c.z()));
  }
  p.fillRect(bar, gradient);
  p.drawRect(bar);
  for (double t : nice_ticks(v.f_lo, v.f_hi, 6)) {
    const double y = bar.bottom() - (t - v.f_lo) / (v.f_hi - v.f_lo) * bar.height();
    p.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + 4, y));
    text_at(p, {bar.right() + 4, y}, {1, 0}, number(t), 3);
  }
  text_at(p, {bar.center().x(), bar.top()}, {0, -1}, "N");

  // Title and the numbers behind the surface.
  QFont bold = font;
  bold.setBold(true);
  p.setFont(bold);
  const QString title = QString::fromUtf8("Bearing force over rotor position and control current — %1, saturation %2")
                            .arg(QString::fromStdString(s.system), s.saturation ? "on" : "off");
  p.drawText(QRectF(0, 0.015 * height, width, 1.5 * font.pixelSize()), Qt::AlignCenter, title);
  p.setFont(font);
  const QString numbers = QString::fromUtf8("i0 = %1 A   k_i = %2 N/A   k_s = %3 N/m   plane R² = %4")
                              .arg(number(s.bias_current), number(s.current_stiffness), number(s.position_stiffness),
                                   QString::number(s.plane_r_squared, 'f', 4));
  p.drawText(QRectF(0, 0.015 * height + 1.6 * font.pixelSize(), width, 1.5 * font.pixelSize()), Qt::AlignCenter, numbers);
  p.restore();
}

QImage render_force_surface(const amb::ForceSurface& surface, const SurfaceAngles& angles, int width, int height) {
  QImage gl = render_offscreen_gl(width, height, [&] { draw_force_surface_gl(offscreen_gl_function, surface, angles, width, height); });
  QImage image = gl.convertToFormat(QImage::Format_ARGB32);
  QPainter painter(&image);
  paint_force_surface_labels(painter, surface, angles, width, height);
  return image;
}

void export_force_surface(const amb::ForceSurface& surface, const SurfaceAngles& angles, const std::string& path,
                          const FigureSize& size) {
  require(size.width >= 50 && size.height >= 50 && size.width <= 4096 && size.height <= 4096, "force surface size",
          "width and height must lie in 50 … 4096 pixels");
  const std::string ext = io::extension_of(path);
  require(ext == "png", path,
          ext == "svg" || ext == "pdf" ? "a force surface is an OpenGL raster image: only .png (not ." + ext + ")"
                                       : (ext.empty() ? std::string("no file extension") : "unknown figure format '." + ext + "'") +
                                             " (expected .png)");
  QImage image = render_force_surface(surface, angles, size.width, size.height);
  image.setDotsPerMeterX(qRound(size.dpi / 0.0254));
  image.setDotsPerMeterY(qRound(size.dpi / 0.0254));
  QBuffer bytes;
  bytes.open(QIODevice::WriteOnly);
  if (!image.save(&bytes, "PNG")) throw InvalidInput(path + ": encoding the PNG failed");
  bytes.close();
  io::write_text_atomically(path, std::string_view(bytes.data().constData(), std::size_t(bytes.data().size())));
}

namespace {

// The labels as a transparent child widget over the GL surface, painted by the raster engine: QPainter's
// OpenGL engine inside paintGL, after the fixed-function drawing, drew nothing under Mesa's GLX (Xvfb).
class SurfaceLabels : public QWidget {
 public:
  explicit SurfaceLabels(ForceSurfaceView* view) : QWidget(view), view_(view) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setAttribute(Qt::WA_NoSystemBackground);
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter painter(this);
    paint_force_surface_labels(painter, view_->surface(), view_->angles(), width(), height());
  }

 private:
  ForceSurfaceView* view_;
};

}  // namespace

ForceSurfaceView::ForceSurfaceView(amb::ForceSurface surface, QWidget* parent)
    : QOpenGLWidget(parent), surface_(std::move(surface)), labels_(new SurfaceLabels(this)) {
  setMinimumSize(320, 240);
}

void ForceSurfaceView::set_angles(const SurfaceAngles& a) {
  angles_.elevation_deg = std::clamp(a.elevation_deg, -90.0, 90.0);
  angles_.azimuth_deg = std::remainder(a.azimuth_deg, 360.0);
  update();
  labels_->update();
}

void ForceSurfaceView::resizeGL(int, int) { labels_->setGeometry(rect()); }

void ForceSurfaceView::paintGL() {
  QOpenGLContext* context = QOpenGLContext::currentContext();
  const double ratio = devicePixelRatioF();
  draw_force_surface_gl([context](const char* name) { return reinterpret_cast<void*>(context->getProcAddress(name)); }, surface_,
                        angles_, int(std::lround(width() * ratio)), int(std::lround(height() * ratio)));
}

void ForceSurfaceView::mousePressEvent(QMouseEvent* event) {
  drag_start_ = event->pos();
  angles_at_drag_start_ = angles_;
}

void ForceSurfaceView::mouseMoveEvent(QMouseEvent* event) {
  if (!(event->buttons() & Qt::LeftButton)) return;
  const QPoint d = event->pos() - drag_start_;
  set_angles({angles_at_drag_start_.azimuth_deg - 0.5 * d.x(), angles_at_drag_start_.elevation_deg + 0.5 * d.y()});
}

}  // namespace ambstudio::widgets
