#pragma once
// Off-screen OpenGL through OSMesa (software, llvmpipe): the headless path for exporting 3-D views
// (force surfaces, frequency-amplitude surfaces) where no display or GPU exists. Under
// QT_QPA_PLATFORM=offscreen, QOpenGLContext cannot be created; OSMesa needs no window system.
#include <QImage>
#include <functional>

namespace ambstudio::widgets {

/// Creates an RGBA OSMesa context of width × height with a depth buffer, makes it current, calls
/// `draw()` (plain OpenGL calls), and returns the frame as an image in top-down row order (OSMesa's buffer
/// is bottom-up). Throws ambstudio::NumericalFailure if no context can be created.
QImage render_offscreen_gl(int width, int height, const std::function<void()>& draw);

/// The address of OpenGL function `name` in the current OSMesa context (call it inside `draw`), for drawing
/// code that resolves its functions through a context, as a QOpenGLWidget's must
/// (force_surface_view.hpp): OSMesa's and the window system's libGL both export gl* symbols, and which
/// one a direct call reaches depends on the link order. Null if OSMesa does not know the name.
void* offscreen_gl_function(const char* name);

}  // namespace ambstudio::widgets
