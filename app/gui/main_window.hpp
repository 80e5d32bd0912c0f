#pragma once
// MainWindow: the application shell. A central workspace of result views (tabs or tiles), and tool docks
// around it: the project tree, the selected entry's properties, the jobs and the log. Every panel has an
// entry in the View menu; the layout and window state are restored from QSettings and always fit the screen.
// Projects are saved and reopened (project_file.hpp), autosaved for recovery after a crash; parameter edits
// are undoable. Analyses run as jobs (JobRunner) and deliver their results as project entries.
#include <QMainWindow>
#include <QString>
#include <map>

#include "amb/simulation_request.hpp"
#include "app/common/discrepancy_task.hpp"
#include "app/gui/analysis_tasks.hpp"
#include "app/gui/job_runner.hpp"
#include "app/gui/project_model.hpp"
#include "fagraph/frequency_amplitude_graph.hpp"
#include "io/time_series.hpp"
#include "widgets/figure_export.hpp"

class QTreeView;
class QPlainTextEdit;
class QDockWidget;
class QUndoStack;
class QMenu;
class QTimer;

namespace ambstudio::gui {

class JobsPanel;
class Workspace;
class FagraphPanel;
class IdentifyPanel;
class MuPanel;
class WeightsPanel;
class MonteCarloPanel;
class AmbChainPanel;
struct AmbChainTask;
class DiagnosisPanel;
class DiscrepancyPanel;
struct IdentificationTask;
class GraphView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  ProjectModel* project() const { return project_; }
  JobRunner* jobs() const { return jobs_; }
  JobsPanel* jobs_panel() const { return jobs_panel_; }
  Workspace* workspace() const { return workspace_; }
  QUndoStack* undo_stack() const { return undo_; }
  /// The entry whose properties the Properties dock shows (0: none).
  int properties_entry() const { return properties_id_; }
  QWidget* properties_widget() const;
  QString log_text() const;

  /// Reads a state-space model file into Models and opens its Bode view. Returns false (the reason in the
  /// log and status bar) for an invalid file.
  bool open_model(const QString& path);
  /// Reads a time series (CSV or .mat) into Data and opens its view; `rate_hz` for files without a time
  /// column. Returns false with the reason logged.
  bool import_data(const QString& path, double rate_hz = 0);
  /// Adds a data set read elsewhere (the import dialog) and opens its view; returns its id.
  int add_data_set(const QString& source, io::TimeSeries record, std::vector<std::string> inputs,
                   std::vector<std::string> outputs);
  /// Opens (or focuses) the view of entry `id`; its properties go to the Properties dock.
  void open_entry(int id);
  /// The force surface of system `id` (figure 3.3; its parameter edits applied) in a 3-D view. False with
  /// the reason logged if it cannot be computed.
  bool open_force_surface(int system_id);
  /// One Bode view of several models.
  void open_overlay(const std::vector<int>& model_ids);
  /// Makes simulation `id`'s record a data set (sharing its samples, not copying them): the references and
  /// current commands as inputs, the positions as outputs. Returns the data set's id (0 if `id` is no simulation).
  int data_set_from_simulation(int id);
  /// Writes entry `id` to `path`: a model as a model file, a graph as its JSON (format ambstudio.fagraph/1), a
  /// data set or simulation record as .csv or .mat. False with the reason logged (systems have nothing to write).
  bool export_entry(int id, const QString& path);
  /// Renames entry `id`, one undoable step (an empty or unchanged name does nothing).
  void rename_entry(int id, const QString& name);
  /// Closes the entry's views and deletes it with its data.
  void delete_entry(int id);
  /// Runs a simulation in the background and returns its job id; when done, its result is a new entry under
  /// Results and its view opens. Problems (a bad key, a request too large) end the job as failed.
  int run_simulation(const amb::SimulationRequest& request);
  /// Computes the frequency-amplitude graph of system `system_id` (its edits applied) as a job; the graph fills
  /// in row by row in a live view, and the finished graph is an entry under Results. Returns the job id (0 if
  /// `system_id` is no system).
  int run_fagraph(int system_id, fagraph::GraphOptions options);
  FagraphPanel* fagraph_panel() const { return fagraph_panel_; }
  /// Identifies a model from a data set as a job (engine/ident); the model is a new entry under Models, its
  /// view the diagnostics (fit, singular values, compare, residuals, Bode against the ETFE). Returns the
  /// job id (0 if the data has no record).
  int run_identification(const IdentificationTask& task);
  IdentifyPanel* identify_panel() const { return identify_panel_; }
  /// The AMB subsystem chain (`identify-amb`, engine/pipeline) as a job: its subsystem models and closed loop
  /// join Models (the closed loop's properties hold the chain's summary), its validation records Data, and
  /// the record of check (a) opens. Returns the job id (0 if the system does not load).
  int run_amb_chain(const AmbChainTask& task);
  AmbChainPanel* amb_chain_panel() const { return amb_chain_panel_; }
  /// The robustness analyses (issue 13) as jobs with progress and cancel, each delivering an Analysis entry
  /// under Results whose view opens: μ bounds and margins (engine/mu), uncertainty weights of an ETFE
  /// (engine/uncertainty), a Monte Carlo study whose progress message is the running estimate with its
  /// interval (engine/validate). Each returns the job id.
  int run_mu(const MuTask& task);
  int run_weights(const WeightsTask& task);
  int run_montecarlo(const MonteCarloTask& task);
  /// Re-fits the last weights result of run_weights with `task` (another tolerance), replacing its result
  /// and redrawing its view; a re-fit still running is cancelled first. Returns the job id (0 when there is
  /// no such result to re-fit).
  int retune_weights(const WeightsTask& task);
  MuPanel* mu_panel() const { return mu_panel_; }
  WeightsPanel* weights_panel() const { return weights_panel_; }
  MonteCarloPanel* montecarlo_panel() const { return montecarlo_panel_; }
  /// "Is this data LTI?" (section 3.1) as a job with progress and cancel: an Analysis entry under Results whose
  /// view opens, and the dock shows the verdicts. Returns the job id.
  int run_diagnosis(const DiagnosisTask& task);
  DiagnosisPanel* diagnosis_panel() const { return diagnosis_panel_; }
  QDockWidget* diagnosis_dock() const { return diagnosis_dock_; }
  /// Residual → effect (engine/discrepancy, issue 12) as a job with progress and cancel, followed in its dock:
  /// an Analysis entry (format ambstudio.discrepancy/1) under Results whose view opens, and the dock shows
  /// the errors, effects, hypotheses and plots. Returns the job id.
  int run_discrepancy(const reports::DiscrepancyTask& task);
  DiscrepancyPanel* discrepancy_panel() const { return discrepancy_panel_; }
  QDockWidget* discrepancy_dock() const { return discrepancy_dock_; }
  /// The one-button start: a short stepped-sine sweep on the bundled self-sensing bearing.
  int quick_start();

  /// Project file operations; false with the reason logged on failure.
  void new_project();
  bool save_project(const QString& path);
  bool open_project(const QString& path);
  QString project_path() const { return project_path_; }
  bool is_modified() const { return modified_; }
  /// Writes the autosave copy now (also done every minute while modified).
  void autosave_now();
  /// Where the autosave copy goes (the application's data folder).
  static QString autosave_path();

  /// Exports the view in front (its current plots) to PNG, SVG or PDF; false with the reason logged.
  bool export_current_view(const QString& path, const widgets::FigureSize& size = {});
  /// Exports every open view into `folder` as "<title>.<format>"; returns how many were written.
  int export_all_views(const QString& folder, const QString& format, const widgets::FigureSize& size = {});
  /// Writes the data behind the view in front (.csv or .mat); false with the reason logged.
  bool export_view_data(const QString& path);

 protected:
  void closeEvent(class QCloseEvent* event) override;

 private:
  QDockWidget* add_panel(const QString& title, const QString& name, QWidget* widget, Qt::DockWidgetArea area);
  void build_panels();
  void connect_jobs();
  void connect_project();
  void build_menus();
  void build_view_menu(QMenu* view);
  void restore_layout();
  void fit_to_screen();
  void log(const QString& message);
  void warn(const QString& title);
  void show_properties(int id);
  void tree_context_menu(const QPoint& at);
  void simulate_dialog(int system_id);
  void rename_dialog(int id);
  void export_entry_dialog(int id);
  void export_view_dialog();
  void save_as_dialog();
  void open_project_dialog();
  void import_data_dialog();
  void remember_recent(const QString& path);
  void rebuild_recent_menu();
  void set_modified(bool modified);
  void update_title();
  void add_bundled_systems();
  int selected_id() const;
  int entry_from(EntryKind kind, const QString& path) const;
  void end_live_view(int job, const QString& how);
  JobRunner::Completion result_completion(const QString& message, std::shared_ptr<ProjectEntry> entry,
                                          const QString& live_key);
  GraphView* graph_view(GraphView* view, const QString& system);
  void build_analysis_panels();

  ProjectModel* project_;
  QTreeView* tree_;
  Workspace* workspace_;
  JobRunner* jobs_;
  JobsPanel* jobs_panel_;
  QPlainTextEdit* log_;
  QDockWidget* properties_dock_;
  QUndoStack* undo_;
  QMenu* recent_menu_ = nullptr;
  QTimer* autosave_timer_;
  QString project_path_;
  QString last_message_;  ///< the log's last line (without its time)
  bool modified_ = false;
  int properties_id_ = 0;
  int simulations_ = 0;
  int graphs_ = 0;
  FagraphPanel* fagraph_panel_ = nullptr;
  IdentifyPanel* identify_panel_ = nullptr;
  QDockWidget* identify_dock_ = nullptr;
  QDockWidget* fagraph_dock_ = nullptr;
  MuPanel* mu_panel_ = nullptr;
  WeightsPanel* weights_panel_ = nullptr;
  MonteCarloPanel* montecarlo_panel_ = nullptr;
  AmbChainPanel* amb_chain_panel_ = nullptr;
  QDockWidget* amb_chain_dock_ = nullptr;
  QDockWidget *mu_dock_ = nullptr, *weights_dock_ = nullptr, *montecarlo_dock_ = nullptr;
  DiagnosisPanel* diagnosis_panel_ = nullptr;
  QDockWidget* diagnosis_dock_ = nullptr;
  DiscrepancyPanel* discrepancy_panel_ = nullptr;
  QDockWidget* discrepancy_dock_ = nullptr;
  int analyses_ = 0;
  int weights_entry_ = 0;  ///< the last weights result, which a tolerance change re-fits
  int retune_job_ = 0;     ///< the re-fit running, if any
  std::map<int, QString> live_views_;  ///< running simulation job → the key of its live view
};

}  // namespace ambstudio::gui
