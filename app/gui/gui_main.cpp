// ambstudio: the desktop application. `--version` and `--help` answer without a display.
#include <QApplication>
#include <QFileInfo>
#include <QMessageBox>
#include <cstring>
#include <iostream>

#include "app/gui/main_window.hpp"

namespace {

// Each argument by its kind: a project, a model, or a data set.
void open_argument(ambstudio::gui::MainWindow& window, const QString& path) {
  const QString ext = QFileInfo(path).suffix().toLower();
  if (ext == "ambproj") window.open_project(path);
  else if (ext == "csv" || ext == "mat") window.import_data(path);
  else window.open_model(path);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--version")) {
      std::cout << "ambstudio " << AMBSTUDIO_VERSION << "\n";
      return 0;
    }
    if (!std::strcmp(argv[i], "--help")) {
      std::cout << "usage: ambstudio [PROJECT.ambproj | MODEL.json | DATA.csv | DATA.mat …]\n"
                   "Opens the AMB Studio main window with the given project, models (Bode views) and data sets.\n"
                   "Headless work: see ambstudio-cli --help.\n";
      return 0;
    }
  }
  QApplication app(argc, argv);
  QApplication::setOrganizationName("AMB Studio");
  QApplication::setApplicationName("AMB Studio");
  QApplication::setApplicationVersion(AMBSTUDIO_VERSION);
  ambstudio::gui::MainWindow window;
  window.show();
  // An autosave copy left behind means the last session did not close cleanly.
  if (QFileInfo::exists(ambstudio::gui::MainWindow::autosave_path()) &&
      QMessageBox::question(&window, "Recover project",
                            "AMB Studio did not close cleanly last time. Recover the autosaved project?") ==
          QMessageBox::Yes)
    window.open_project(ambstudio::gui::MainWindow::autosave_path());
  for (int i = 1; i < argc; ++i) open_argument(window, QString::fromLocal8Bit(argv[i]));
  return app.exec();
}
