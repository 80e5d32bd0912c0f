#pragma once
// The bearing's force surface (amb::ForceSurface, figure 3.3 of the reference) in 3-D: the surface coloured
// by force, its wireframe, the axes box with a floor grid, tick labels, axis titles and a colour bar. One
// drawing code serves the window and the headless export: draw_force_surface_gl (OpenGL 1.x, the
// functions resolved through the current context) and paint_force_surface_labels (QPainter over it), used
// by ForceSurfaceView::paintGL and, through OSMesa, by render_force_surface.
#include <QImage>
#include <QOpenGLWidget>
#include <QPoint>
#include <functional>
#include <string>

#include "amb/force_surface.hpp"
#include "widgets/figure_export.hpp"

class QPainter;

namespace ambstudio::widgets {

/// The viewpoint as MATLAB's view(az, el): azimuth about the vertical (force) axis, counter-clockwise seen
/// from above, 0 looking along +current; elevation above the position–current plane. Degrees.
struct SurfaceAngles {
  double azimuth_deg = -37.5;  ///< MATLAB's default 3-D view
  double elevation_deg = 30;   ///< −90 … 90
};

/// Resolves an OpenGL function of the current context by name (null if unknown).
using GlFunctionResolver = std::function<void*(const char*)>;

/// Draws the surface into the current context's viewport of width × height pixels (clears it first).
/// Throws NumericalFailure if `resolve` lacks a function.
void draw_force_surface_gl(const GlFunctionResolver& resolve, const amb::ForceSurface& surface, const SurfaceAngles& angles,
                           int width, int height);
/// The labels of the same view over it: title, ticks, axis titles, colour bar (width × height in the
/// painter's units; the projection depends only on the aspect ratio, so device and logical pixels agree).
void paint_force_surface_labels(QPainter& painter, const amb::ForceSurface& surface, const SurfaceAngles& angles, int width,
                                int height);

/// The view rendered headless (OSMesa, no display needed) with its labels, on white.
QImage render_force_surface(const amb::ForceSurface& surface, const SurfaceAngles& angles, int width, int height);
/// render_force_surface written to `path` as PNG, atomically. The render is a raster image: any other
/// extension (.svg and .pdf included) throws InvalidInput naming the file. Sizes 50 … 4096 pixels.
void export_force_surface(const amb::ForceSurface& surface, const SurfaceAngles& angles, const std::string& path,
                          const FigureSize& size);

/// The surface in a QOpenGLWidget, its labels in a transparent child widget over it: dragging with the left
/// mouse button rotates it (azimuth with the horizontal motion, elevation with the vertical, 0.5° a pixel).
class ForceSurfaceView : public QOpenGLWidget {
 public:
  explicit ForceSurfaceView(amb::ForceSurface surface, QWidget* parent = nullptr);

  const amb::ForceSurface& surface() const { return surface_; }
  SurfaceAngles angles() const { return angles_; }
  /// Sets the view (elevation clamped to −90 … 90, azimuth wrapped to −180 … 180) and repaints.
  void set_angles(const SurfaceAngles& angles);
  QSize sizeHint() const override { return {800, 600}; }

 protected:
  void paintGL() override;
  void resizeGL(int width, int height) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;

 private:
  amb::ForceSurface surface_;
  SurfaceAngles angles_;
  QPoint drag_start_;
  SurfaceAngles angles_at_drag_start_;
  QWidget* labels_;  ///< the labels, a transparent child over the GL drawing
};

}  // namespace ambstudio::widgets
