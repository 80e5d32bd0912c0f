#include "widgets/headless_application.hpp"

#include <QApplication>
#include <QString>
#include <cstdlib>
#include <cstring>
#include <iostream>

namespace ambstudio::widgets {
namespace {

// Forwards Qt's messages to stderr, except the runtime-directory warning, which says nothing about the
// figure (offscreen rendering needs no runtime directory).
void quiet_message_handler(QtMsgType type, const QMessageLogContext&, const QString& message) {
  if (message.startsWith("QStandardPaths: XDG_RUNTIME_DIR not set")) return;
  std::cerr << message.toStdString() << "\n";
  if (type == QtFatalMsg) std::abort();
}

}  // namespace

void ensure_gui_application() {
  if (QCoreApplication::instance()) return;
  if (!std::getenv("QT_QPA_PLATFORM") && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  qInstallMessageHandler(quiet_message_handler);
  static int argc = 1;
  static char name[] = "ambstudio-cli";
  static char* argv[] = {name, nullptr};
  static QApplication* app = new QApplication(argc, argv);  // lives until exit, as Qt expects
  (void)app;
}

}  // namespace ambstudio::widgets
