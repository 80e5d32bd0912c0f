// ambstudio: the desktop application. `--version` and `--help` answer without a display.
#include <QApplication>
#include <cstring>
#include <iostream>

#include "app/gui/main_window.hpp"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--version")) {
      std::cout << "ambstudio " << AMBSTUDIO_VERSION << "\n";
      return 0;
    }
    if (!std::strcmp(argv[i], "--help")) {
      std::cout << "usage: ambstudio [MODEL.json …]\n"
                   "Opens the AMB Studio main window; each MODEL.json is opened as a Bode plot.\n"
                   "Headless work: see ambstudio-cli --help.\n";
      return 0;
    }
  }
  QApplication app(argc, argv);
  QApplication::setApplicationName("AMB Studio");
  ambstudio::gui::MainWindow window;
  for (int i = 1; i < argc; ++i) window.open_model(QString::fromLocal8Bit(argv[i]));
  window.show();
  return app.exec();
}
