#pragma once
// MainWindow: project tree on the left, a dock area for plots, a status bar with job progress.
#include <QMainWindow>

class QTreeView;
class QProgressBar;

namespace ambstudio::gui {

class ProjectModel;
class JobRunner;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);

  ProjectModel* project() const { return project_; }
  JobRunner* jobs() const { return jobs_; }
  /// Reads a state-space model file, lists it under Models and opens its Bode plot in a dock.
  /// Returns false (and shows the reason in the status bar) if the file is invalid.
  bool open_model(const QString& path);
  int dock_count() const;

 private:
  void build_menus();
  void open_model_dialog();
  void open_selected();

  ProjectModel* project_;
  QTreeView* tree_;
  JobRunner* jobs_;
  QProgressBar* progress_;
};

}  // namespace ambstudio::gui
