#include "app/gui/main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QMdiSubWindow>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPointer>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QTreeView>
#include <QTreeWidget>
#include <QUndoStack>

#include "app/gui/analysis_views.hpp"
#include "app/gui/job_runner.hpp"
#include "app/gui/jobs_panel.hpp"
#include "app/gui/fagraph_panel.hpp"
#include "app/gui/identify_panel.hpp"
#include "app/gui/live_trace.hpp"
#include "app/gui/simulation_dialog.hpp"
#include "app/gui/model_properties.hpp"
#include "app/gui/project_model.hpp"
#include "app/gui/result_views.hpp"
#include "app/gui/system_editor.hpp"
#include "app/gui/workspace.hpp"
#include "amb/system_parameters.hpp"
#include "fagraph/graph_json.hpp"
#include "core/errors.hpp"
#include "io/model_file.hpp"
#include "widgets/display_units.hpp"

namespace ambstudio::gui {
namespace {

QString force_key(int system_id) { return QString("force:%1").arg(system_id); }

// The properties of a data set: where it came from, its rate, length and signals with units.
QWidget* record_properties(const ProjectEntry& e) {
  nlohmann::json info = {{"source", e.source.toStdString()},
                         {"samples", e.record->samples()},
                         {"sample_rate_hz", e.record->sample_rate_hz},
                         {"duration_s", double(e.record->samples()) / e.record->sample_rate_hz}};
  nlohmann::json signals_by_unit = nlohmann::json::object();
  for (std::size_t k = 0; k < e.record->names.size(); ++k)
    signals_by_unit[e.record->names[k]] = e.record->units.empty() || e.record->units[k].empty() ? "?" : e.record->units[k];
  info["signals"] = signals_by_unit;
  if (!e.inputs.empty()) info["inputs"] = e.inputs;
  if (!e.outputs.empty()) info["outputs"] = e.outputs;
  return json_tree(info, "property");
}

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), project_(new ProjectModel(this)), tree_(new QTreeView), workspace_(new Workspace),
      jobs_(new JobRunner(0, this)), jobs_panel_(new JobsPanel(jobs_)), log_(new QPlainTextEdit),
      properties_dock_(nullptr), undo_(new QUndoStack(this)), autosave_timer_(new QTimer(this)) {
  setCentralWidget(workspace_);
  setDockNestingEnabled(true);
  build_panels();
  connect_jobs();
  connect_project();
  connect(autosave_timer_, &QTimer::timeout, this, [this] {
    if (modified_) autosave_now();
  });
  autosave_timer_->start(60 * 1000);
  build_menus();
  new_project();
  restore_layout();
  statusBar()->showMessage("Ready. Press \u201cQuick start\u201d to simulate the bundled self-sensing bearing.");
}

void MainWindow::build_panels() {
  tree_->setModel(project_);
  tree_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  tree_->setContextMenuPolicy(Qt::CustomContextMenu);
  tree_->setToolTip("Double-click an entry to open its view; right-click for more");
  connect(tree_, &QTreeView::doubleClicked, this, [this](const QModelIndex& i) {
    if (const int id = project_->id_at(i)) open_entry(id);
  });
  connect(tree_, &QTreeView::customContextMenuRequested, this, &MainWindow::tree_context_menu);
  connect(tree_->selectionModel(), &QItemSelectionModel::currentChanged, this,
          [this](const QModelIndex& i) { show_properties(project_->id_at(i)); });
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  add_panel("Project", "project_panel", tree_, Qt::LeftDockWidgetArea);
  properties_dock_ = add_panel("Properties", "properties_panel", new QLabel("Select an entry in the project"),
                               Qt::LeftDockWidgetArea);
  fagraph_panel_ = new FagraphPanel(project_);
  fagraph_dock_ = add_panel("Frequency-amplitude graph", "fagraph_panel", fagraph_panel_, Qt::RightDockWidgetArea);
  fagraph_dock_->hide();  // Analysis → Frequency-amplitude graph… shows it
  connect(fagraph_panel_, &FagraphPanel::run_requested, this, &MainWindow::run_fagraph);
  identify_panel_ = new IdentifyPanel(project_);
  identify_dock_ = add_panel("Identification", "identify_panel", identify_panel_, Qt::RightDockWidgetArea);
  identify_dock_->hide();  // Analysis → Identification… shows it
  connect(identify_panel_, &IdentifyPanel::run_requested, this, &MainWindow::run_identification);
  build_analysis_panels();
  QDockWidget* jobs = add_panel("Jobs", "jobs_panel", jobs_panel_, Qt::BottomDockWidgetArea);
  QDockWidget* log_dock = add_panel("Log", "log_panel", log_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(jobs, log_dock);
  jobs->raise();
}

void MainWindow::connect_jobs() {
  connect(jobs_, &JobRunner::started, this, [this](int, const QString& label) { log(label + " started"); });
  connect(jobs_, &JobRunner::finished, this, [this](int id, const QString& m) {
    live_views_.erase(id);
    log("finished: " + m);
  });
  connect(jobs_, &JobRunner::cancelled, this, [this](int id) {
    end_live_view(id, "cancelled");
    log(QString("job %1 cancelled").arg(id));
  });
  connect(jobs_, &JobRunner::failed, this, [this](int id, const QString& e) {
    end_live_view(id, "failed: " + e);
    log("failed: " + e);
  });
}

// Views follow their entries: closed with a deleted one, retitled with a renamed one, and a system's force
// surface recomputed with its parameter edits.
void MainWindow::connect_project() {
  connect(project_, &ProjectModel::entry_removed, this, [this](int id) {
    workspace_->close_view(view_key(id));
    workspace_->close_view(force_key(id));
    if (properties_id_ == id) show_properties(0);
    set_modified(true);
  });
  connect(project_, &ProjectModel::entry_changed, this, [this](int id) {
    if (const ProjectEntry* e = project_->entry(id)) workspace_->set_title(view_key(id), e->name);
    if (auto* analysis = qobject_cast<AnalysisView*>(workspace_->view(view_key(id)))) {
      analysis->set_result(project_->entry(id)->summary);  // a re-fit redraws the open view
      if (properties_id_ == id) show_properties(id);
    }
    if (workspace_->view(force_key(id))) {
      workspace_->close_view(force_key(id));
      open_force_surface(id);
    }
    set_modified(true);
  });
  connect(project_, &QStandardItemModel::rowsInserted, this, [this] { tree_->expandAll(); });
  // The Properties panel and the tree's selection follow the view in front.
  connect(workspace_, &QMdiArea::subWindowActivated, this, [this] {
    const int id = entry_of_view_key(workspace_->current_key());
    if (!project_->entry(id) || id == properties_id_) return;
    show_properties(id);
    tree_->setCurrentIndex(project_->index_of(id));
  });
}

// The jobs stop (and their pending results are dropped) before the project they would deliver to goes.
MainWindow::~MainWindow() { delete jobs_; }

QDockWidget* MainWindow::add_panel(const QString& title, const QString& name, QWidget* widget, Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(name);  // saveState/restoreState find docks by name
  dock->setWidget(widget);
  addDockWidget(area, dock);
  return dock;
}

void MainWindow::log(const QString& message) {
  last_message_ = message;
  log_->appendPlainText(QDateTime::currentDateTime().toString("HH:mm:ss  ") + message);
  statusBar()->showMessage(message, 10000);
}

QString MainWindow::log_text() const { return log_->toPlainText(); }

QWidget* MainWindow::properties_widget() const { return properties_dock_->widget(); }

// Window geometry and dock layout as the user left them, then clamped to the screen this runs on.
void MainWindow::restore_layout() {
  QSettings settings;
  const bool restored = restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  workspace_->set_tabbed(settings.value("window/tabbed", true).toBool());
  if (!restored) {
    // First start: most of the screen for the views; the panels as narrow as their content allows.
    resize(1400, 900);
    resizeDocks({findChild<QDockWidget*>("project_panel")}, {300}, Qt::Horizontal);
    resizeDocks({findChild<QDockWidget*>("project_panel"), properties_dock_}, {300, 400}, Qt::Vertical);
    resizeDocks({findChild<QDockWidget*>("jobs_panel")}, {150}, Qt::Vertical);
  }
  fit_to_screen();
}

void MainWindow::fit_to_screen() {
  const QScreen* screen = this->screen() ? this->screen() : QApplication::primaryScreen();
  if (!screen) return;
  const QRect available = screen->availableGeometry();
  const QSize size = this->size().boundedTo(available.size() * 0.95);
  resize(size);
  QRect frame(pos(), size);
  if (!available.contains(frame)) move(available.topLeft() + QPoint((available.width() - size.width()) / 2,
                                                                   (available.height() - size.height()) / 2));
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (modified_ && isVisible() && !qEnvironmentVariableIsSet("AMBSTUDIO_NO_PROMPTS")) {
    const auto answer = QMessageBox::question(this, "AMB Studio", "Save the project before closing?",
                                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (answer == QMessageBox::Cancel) return event->ignore();
    if (answer == QMessageBox::Save) {
      if (project_path_.isEmpty()) save_as_dialog();
      else save_project(project_path_);
      if (modified_) return event->ignore();
    }
  }
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  settings.setValue("window/tabbed", workspace_->tabbed());
  jobs_->cancel_all();
  QFile::remove(autosave_path());  // a clean exit: nothing to recover
  event->accept();
}

void MainWindow::add_bundled_systems() {
  for (const auto& name : amb::bundled_system_names()) {
    ProjectEntry e;
    e.kind = EntryKind::System;
    e.name = e.source = QString::fromStdString(name);
    project_->add(std::move(e));
  }
}

int MainWindow::selected_id() const { return project_->id_at(tree_->currentIndex()); }

void MainWindow::show_properties(int id) {
  properties_id_ = id;
  const ProjectEntry* e = project_->entry(id);
  QWidget* widget = nullptr;
  if (!e) widget = new QLabel("Select an entry in the project");
  else if (e->kind == EntryKind::System) widget = new SystemEditor(project_, id, undo_);
  else if (e->kind == EntryKind::Model) widget = new ModelPropertiesView(*e->model);
  else if (e->kind == EntryKind::DataSet) widget = record_properties(*e);
  else if (e->kind == EntryKind::Analysis) widget = json_tree(analysis_properties(e->summary), "result");
  else widget = json_tree(e->summary, "summary");
  delete properties_dock_->widget();
  properties_dock_->setWidget(widget);
}

void MainWindow::open_entry(int id) {
  const ProjectEntry* e = project_->entry(id);
  if (!e) return;
  if (e->kind == EntryKind::System) {
    show_properties(id);
    properties_dock_->show();
    properties_dock_->raise();
    return;
  }
  workspace_->open_view(view_key(id), e->name, [this, e]() -> QWidget* {
    if (e->kind == EntryKind::Model && e->identification) return new IdentificationView(*e);
    if (e->kind == EntryKind::Model) return new BodeView({{e->name, e->model}});
    if (e->kind == EntryKind::DataSet) return new RecordView(e->record);
    if (e->kind == EntryKind::Graph) return graph_view(GraphView::of_graph(e->summary), e->source);
    if (e->kind == EntryKind::Analysis) return AnalysisView::of(e->summary, e->name.toStdString());
    return new SimulationView(*e);
  });
  show_properties(id);
}

bool MainWindow::open_force_surface(int id) {
  const ProjectEntry* e = project_->entry(id);
  if (!e || e->kind != EntryKind::System) return false;
  try {
    amb::ForceSurface surface = amb::force_surface(amb::load_system(e->source.toStdString(), e->overrides));
    workspace_->open_view(force_key(id), "Force surface: " + e->name,
                          [&surface] { return new ForceSurfaceResult(std::move(surface)); });
    return true;
  } catch (const std::exception& error) {
    log("Cannot compute the force surface: " + QString::fromUtf8(error.what()));
    return false;
  }
}

void MainWindow::open_overlay(const std::vector<int>& ids) {
  std::vector<BodeView::Curve> curves;
  QStringList names, keys;
  for (int id : ids)
    if (const ProjectEntry* e = project_->entry(id); e && e->model) {
      curves.push_back({e->name, e->model});
      names << e->name;
      keys << QString::number(id);
    }
  if (curves.empty()) return;
  workspace_->open_view("overlay:" + keys.join(','), "Bode: " + names.join(", "),
                        [&curves] { return new BodeView(curves); });
}

void MainWindow::delete_entry(int id) { project_->remove(id); }

// An entry of `kind` read from `path` already, or 0: opening a file again shows what is there.
int MainWindow::entry_from(EntryKind kind, const QString& path) const {
  for (int id : project_->ids(kind))
    if (project_->entry(id)->source == path) return id;
  return 0;
}

bool MainWindow::open_model(const QString& path) {
  if (const int id = entry_from(EntryKind::Model, path)) return open_entry(id), true;
  try {
    ProjectEntry e;
    e.kind = EntryKind::Model;
    e.source = path;
    e.name = QFileInfo(path).completeBaseName();
    e.model = std::make_shared<lti::StateSpace>(io::read_model(path.toStdString()));
    const int id = project_->add(std::move(e));
    set_modified(true);
    open_entry(id);
    log("Opened model " + path);
    return true;
  } catch (const std::exception& error) {
    log(QString("Cannot open model: ") + QString::fromUtf8(error.what()));
    return false;
  }
}

bool MainWindow::import_data(const QString& path, double rate_hz) {
  if (const int id = entry_from(EntryKind::DataSet, path)) return open_entry(id), true;
  try {
    io::ReadOptions options;
    options.rate_hz = rate_hz;
    add_data_set(path, io::read_time_series(path.toStdString(), options), {}, {});
    return true;
  } catch (const std::exception& error) {
    log(QString("Cannot import data: ") + QString::fromUtf8(error.what()));
    return false;
  }
}

int MainWindow::add_data_set(const QString& source, io::TimeSeries record, std::vector<std::string> inputs,
                             std::vector<std::string> outputs) {
  ProjectEntry e;
  e.kind = EntryKind::DataSet;
  e.source = source;
  e.name = QFileInfo(source).completeBaseName();
  e.record = std::make_shared<io::TimeSeries>(std::move(record));
  e.inputs = std::move(inputs);
  e.outputs = std::move(outputs);
  const int id = project_->add(std::move(e));
  set_modified(true);
  open_entry(id);
  log("Imported data " + source);
  return id;
}

int MainWindow::data_set_from_simulation(int id) {
  const ProjectEntry* s = project_->entry(id);
  if (!s || s->kind != EntryKind::Simulation || !s->record) return 0;
  ProjectEntry e;
  e.kind = EntryKind::DataSet;
  e.name = s->name + " record";
  e.source = s->name;
  e.record = s->record;
  // The loop's inputs (injection points 1 and 2 of figure 3.14) and outputs, where the record has them.
  for (const char* name : {"ref_x", "ref_y", "u_x", "u_y"})
    if (std::count(e.record->names.begin(), e.record->names.end(), name)) e.inputs.push_back(name);
  for (const char* name : {"x", "y"})
    if (std::count(e.record->names.begin(), e.record->names.end(), name)) e.outputs.push_back(name);
  const int data = project_->add(std::move(e));
  set_modified(true);
  open_entry(data);
  return data;
}

int MainWindow::run_simulation(const amb::SimulationRequest& request_in) {
  amb::SimulationRequest request = request_in;
  request.record_in_memory = true;  // the views plot the whole record
  const QString name = QString("%1 run %2").arg(QString::fromStdString(request.system)).arg(++simulations_);
  // The position traces, live, until the result's own view replaces them (live_trace.hpp).
  const QString live_key = "live:" + name;
  const std::vector<std::string> traced = {"x", "y", "ref_y"};
  workspace_->open_view(live_key, name + " (running)", [&traced] {
    return new LiveTraceView(traced, 1e6, widgets::display_scale_of("m").axis_label());
  });
  const QPointer<MainWindow> self(this);
  const int id = jobs_->start("simulation " + name, [this, self, request, name, live_key, traced](
                                                        const jobs::ProgressCallback& progress,
                                                        const jobs::CancellationToken& cancel) {
    amb::PreparedSimulation run = amb::prepare(request);
    run.options.progress = progress;
    run.options.cancel = cancel;
    StreamingSink sink(traced, [self, live_key](TraceChunk chunk) {
      QMetaObject::invokeMethod(self.data(), [self, live_key, chunk = std::move(chunk)] {
        if (!self) return;
        if (auto* live = qobject_cast<LiveTraceView*>(self->workspace_->view(live_key))) live->append(chunk);
      }, Qt::QueuedConnection);
    });
    const amb::SimulationSummary s = amb::simulate(run.system, run.options, sink);
    auto entry = std::make_shared<ProjectEntry>();
    entry->kind = EntryKind::Simulation;
    entry->name = name;
    entry->source = QString::fromStdString(request.system);
    entry->record = std::make_shared<io::TimeSeries>(sink.take_record());
    entry->request = amb::to_json(request);
    entry->summary = amb::summary_to_json(s, run.system);
    entry->retainer_clearance_m = run.system.retainer_clearance;
    const QString message = s.levitated ? QString("%1 levitated, %2\u00d7 faster than real time").arg(name).arg(s.realtime_factor, 0, 'f', 2)
                                        : QString("%1 delevitated at %2 s").arg(name).arg(s.delevitation_time);
    return result_completion(message, entry, live_key);
  });
  live_views_[id] = live_key;
  return id;
}

// A job's result, delivered on the GUI thread: its live view (if any) gives way to the new entry's view.
JobRunner::Completion MainWindow::result_completion(const QString& message, std::shared_ptr<ProjectEntry> entry,
                                                    const QString& live_key) {
  return {message, [this, entry, live_key] {
            if (!live_key.isEmpty()) workspace_->close_view(live_key);
            const int id = project_->add(std::move(*entry));
            set_modified(true);
            open_entry(id);
          }};
}

// A live view of a job that ended without a result says how it ended.
void MainWindow::end_live_view(int job, const QString& how) {
  const auto it = live_views_.find(job);
  if (it == live_views_.end()) return;
  QWidget* view = workspace_->view(it->second);
  if (auto* live = qobject_cast<LiveTraceView*>(view)) live->set_status(how);
  if (auto* graph = qobject_cast<GraphView*>(view)) graph->set_status(how);
  if (view)
    workspace_->set_title(it->second, view->parentWidget()->windowTitle().replace("(running)", "(" + how.section(':', 0, 0) + ")"));
  live_views_.erase(it);
}

// A graph view whose designed excitation goes to the simulation dialog, for the graph's system.
GraphView* MainWindow::graph_view(GraphView* view, const QString& system) {
  connect(view, &GraphView::simulate_with, this, [this, system](const QString& spec, int point) {
    SimulationDialog dialog(this);
    dialog.set_system(system, {});
    dialog.set_excitation(spec, point);
    if (dialog.exec() == QDialog::Accepted) run_simulation(dialog.request());
  });
  return view;
}

int MainWindow::run_fagraph(int system_id, fagraph::GraphOptions options) {
  const ProjectEntry* system = project_->entry(system_id);
  if (!system || system->kind != EntryKind::System) return 0;
  const QString name = QString("%1 graph %2").arg(system->name).arg(++graphs_);
  const QString live_key = "live:" + name;
  const int point = int(options.point);
  workspace_->open_view(live_key, name + " (running)", [point] { return new GraphView(point); });
  // Rows as they finish, kept on the GUI thread and drawn in amplitude order.
  auto rows = std::make_shared<std::map<std::size_t, fagraph::BoundaryRow>>();
  const QPointer<MainWindow> self(this);
  options.on_row = [self, live_key, rows](std::size_t index, const fagraph::GraphRow& row) {
    const fagraph::BoundaryRow boundary = fagraph::boundary_rows({row}).front();
    QMetaObject::invokeMethod(self.data(), [self, live_key, rows, index, boundary] {
      if (!self) return;
      (*rows)[index] = boundary;
      std::vector<fagraph::BoundaryRow> sorted;
      for (const auto& [k, r] : *rows) sorted.push_back(r);
      if (auto* view = qobject_cast<GraphView*>(self->workspace_->view(live_key))) view->set_rows(sorted, false);
    }, Qt::QueuedConnection);
  };
  const std::string source = system->source.toStdString();
  const auto overrides = system->overrides;
  const QString source_name = system->source;
  const int id = jobs_->start("frequency-amplitude graph " + name,
                              [this, options, source, overrides, source_name, name, live_key](
                                  const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel) {
    fagraph::GraphOptions o = options;
    o.progress = progress;
    o.cancel = cancel;
    jobs::ThreadPool pool;  // the sweeps on every core, beside the job's own thread
    const fagraph::FrequencyAmplitudeGraph graph = fagraph::compute_graph(amb::load_system(source, overrides), o, pool);
    auto entry = std::make_shared<ProjectEntry>();
    entry->kind = EntryKind::Graph;
    entry->name = name;
    entry->source = source_name;
    entry->summary = fagraph::graph_to_json(graph);
    const QString message = QString("%1: %2 rows, %3").arg(name).arg(graph.rows.size())
                                .arg(graph.consistency.consistent ? "consistent" : "not consistent");
    return result_completion(message, entry, live_key);
  });
  live_views_[id] = live_key;
  return id;
}

int MainWindow::run_identification(const IdentificationTask& task) {
  const ProjectEntry* data = project_->entry(task.data_id);
  if (!data || !data->record) return 0;
  const std::shared_ptr<const io::TimeSeries> record = data->record;
  const QString data_name = data->name;
  return jobs_->start("identification of " + data_name, [this, task, record, data_name](
                                                          const jobs::ProgressCallback& progress,
                                                          const jobs::CancellationToken& cancel) {
    const ident::IdentificationData all = ident::data_from_record(*record, task.inputs, task.outputs);
    const ident::DataSplit split = ident::split_by_fraction(all.samples(), task.estimation_fraction);
    ident::IdentificationRequest request = task.request;
    request.progress = progress;
    request.cancel = cancel;
    ident::IdentificationData validation = all.slice(split.validation.begin, split.validation.end);
    ident::IdentificationResult result = ident::identify(all.slice(split.estimation.begin, split.estimation.end), validation, request);
    ident::IdentificationDiagnostics diagnostics = ident::identification_diagnostics(result, validation, double(split.validation.begin) * all.Ts);
    for (std::size_t i = 0; i < task.outputs.size(); ++i) diagnostics.output_units[i] = record->unit(task.outputs[i]);
    const auto outcome = std::make_shared<const IdentificationOutcome>(
        IdentificationOutcome{std::move(result), std::move(validation), std::move(diagnostics)});
    auto entry = std::make_shared<ProjectEntry>();
    entry->kind = EntryKind::Model;
    entry->name = QString("%1 %2 order %3").arg(data_name, QString::fromStdString(outcome->result.method)).arg(outcome->result.order);
    entry->source = data_name;
    lti::StateSpace model = outcome->result.model.plant;
    model.set_input_names(task.inputs);
    model.set_output_names(task.outputs);
    model.meta = {{"data", data_name.toStdString()}, {"estimation", ident::sample_range_text(split.estimation)},
                  {"validation", ident::sample_range_text(split.validation)}, {"method", outcome->result.method},
                  {"order", std::to_string(outcome->result.order)}, {"description", outcome->result.description}};
    entry->model = std::make_shared<lti::StateSpace>(std::move(model));
    entry->summary = ident::summary_to_json(outcome->result);
    entry->summary["estimation"] = ident::sample_range_text(split.estimation);
    entry->summary["validation"] = ident::sample_range_text(split.validation);
    entry->identification = outcome;
    const QString message = QString("%1: %2").arg(entry->name, outcome->result.stable ? "stable" : "unstable");
    return result_completion(message, entry, {});
  });
}

int MainWindow::quick_start() {
  amb::SimulationRequest r;
  r.system = "self_sensing";
  r.duration_s = 0.3;
  r.rate_hz = 20000;
  r.excitation = "sweep:amplitude=20e-6,f0=5,f1=200,duration=0.3";
  return run_simulation(r);
}

void MainWindow::set_modified(bool modified) {
  modified_ = modified;
  update_title();
}

void MainWindow::update_title() {
  const QString name = project_path_.isEmpty() ? "untitled" : QFileInfo(project_path_).fileName();
  setWindowTitle(QString("%1%2 \u2014 AMB Studio %3").arg(name, modified_ ? "*" : "", AMBSTUDIO_VERSION));
}

}  // namespace ambstudio::gui
