#pragma once
// MainWindow: project tree on the left, a dock area for plots, a status bar with job progress.
#include <QMainWindow>

#include "app/gui/simulation_dialog.hpp"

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
  /// Runs a simulation in the background (engine thread pool); when it is done, docks with the position
  /// signals, the coil currents and the orbit open, and the run's summary (amb::summary_to_json, as the
  /// CLI prints it) is the tool tip of its entry under Results. Progress shows in the status bar.
  void run_simulation(const amb::SimulationRequest& request);

 private:
  void build_menus();
  void open_model_dialog();
  void open_selected();
  void simulation_dialog();
  int simulations_ = 0;

  ProjectModel* project_;
  QTreeView* tree_;
  JobRunner* jobs_;
  QProgressBar* progress_;
};

}  // namespace ambstudio::gui
