// ambstudio-cli entry point. Figures are rendered with Qt, so a QApplication exists; without a display
// it uses the offscreen platform, so the CLI runs in scripts and CI without X.
#include <QApplication>
#include <cstdlib>
#include <iostream>

#include "app/cli/cli_app.hpp"

int main(int argc, char** argv) {
  if (!std::getenv("QT_QPA_PLATFORM") && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  int qt_argc = 1;
  QApplication qt(qt_argc, argv);
  return ambstudio::cli::run_cli(argc, argv, std::cout, std::cerr);
}
