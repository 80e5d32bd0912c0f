#pragma once
// The Qt application that figure rendering needs, started only when a figure is drawn: commands that
// draw nothing (simulate, benchmark, …) never start a GUI stack. Without a display it uses Qt's offscreen
// platform, and it keeps the platform's start-up noise (the offscreen platform's "XDG_RUNTIME_DIR not set")
// off stderr, which carries only progress and errors.
namespace ambstudio::widgets {

/// Creates the QApplication if none exists (once per process; it lives until exit).
void ensure_gui_application();

}  // namespace ambstudio::widgets
