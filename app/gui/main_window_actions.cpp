// MainWindow's menus, context menu, dialogs, project files and exports.
#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QInputDialog>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QToolBar>
#include <QTreeView>
#include <QUndoCommand>
#include <QUndoStack>
#include <tuple>
#include <vector>

#include "app/gui/data_import_dialog.hpp"
#include "app/gui/job_runner.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/project_file.hpp"
#include "app/gui/project_model.hpp"
#include "app/gui/result_views.hpp"
#include "app/gui/simulation_dialog.hpp"
#include "app/gui/workspace.hpp"
#include "core/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"

namespace ambstudio::gui {
namespace {

constexpr int kMaxRecent = 8;
constexpr const char* kReference =
    "<i>Robustness estimation of self-sensing active magnetic bearings via system identification</i> (thesis). "
    "Section, equation and figure numbers in tool tips and documentation refer to it";

// A file name made from a view's title: letters, digits, '-', '_' and '.', others as '_'.
QString file_name_of(const QString& title) {
  QString out;
  for (QChar c : title) out += c.isLetterOrNumber() || c == '-' || c == '_' || c == '.' ? c : QChar('_');
  return out;
}

// Width, height and resolution of a figure export, with the defaults of `ambstudio-cli figure`.
bool ask_figure_size(QWidget* parent, widgets::FigureSize& size) {
  QDialog dialog(parent);
  dialog.setWindowTitle("Figure size");
  auto* width = new QSpinBox, *height = new QSpinBox, *dpi = new QSpinBox;
  width->setRange(50, 20000), width->setValue(size.width), width->setSuffix(" px");
  height->setRange(50, 20000), height->setValue(size.height), height->setSuffix(" px");
  dpi->setRange(10, 2400), dpi->setValue(size.dpi);
  auto* form = new QFormLayout(&dialog);
  form->addRow("Width", width);
  form->addRow("Height", height);
  form->addRow("Resolution [dpi]", dpi);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  form->addRow(buttons);
  if (dialog.exec() != QDialog::Accepted) return false;
  size = {width->value(), height->value(), dpi->value()};
  return true;
}

// A file name from a save dialog, with the extension of the chosen filter ("PNG (*.png)") when none was typed.
QString ask_save_path(QWidget* parent, const QString& title, const QString& start, const QString& filters) {
  QString filter;
  QString path = QFileDialog::getSaveFileName(parent, title, start, filters, &filter);
  if (path.isEmpty() || !QFileInfo(path).suffix().isEmpty()) return path;
  const int star = filter.indexOf("*.");
  if (star >= 0) path += filter.mid(star + 1, filter.indexOf(')', star) - star - 1);
  return path;
}

// One renaming, undoable: a project entry's name before and after.
class RenameEntry : public QUndoCommand {
 public:
  RenameEntry(ProjectModel* project, int id, QString name)
      : project_(project), id_(id), before_(project->entry(id)->name), after_(std::move(name)) {
    setText("rename " + before_ + " to " + after_);
  }
  void redo() override { project_->rename(id_, after_); }
  void undo() override { project_->rename(id_, before_); }

 private:
  ProjectModel* project_;
  int id_;
  QString before_, after_;
};

}  // namespace

void MainWindow::build_menus() {
  auto* file = menuBar()->addMenu("&File");
  connect(file->addAction("&New project"), &QAction::triggered, this, &MainWindow::new_project);
  auto* open = file->addAction("&Open project…");
  open->setShortcut(QKeySequence::Open);
  connect(open, &QAction::triggered, this, &MainWindow::open_project_dialog);
  recent_menu_ = file->addMenu("Open &recent");
  rebuild_recent_menu();
  auto* save = file->addAction("&Save project");
  save->setShortcut(QKeySequence::Save);
  connect(save, &QAction::triggered, this, [this] {
    if (project_path_.isEmpty()) save_as_dialog();
    else save_project(project_path_);
  });
  auto* save_as = file->addAction("Save project &as…");
  save_as->setShortcut(QKeySequence::SaveAs);
  connect(save_as, &QAction::triggered, this, &MainWindow::save_as_dialog);
  file->addSeparator();
  auto* open_model_action = file->addAction("Open &model…");
  connect(open_model_action, &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Open state-space model", {}, "Models (*.json)");
    if (!path.isEmpty()) open_model(path);
  });
  auto* import = file->addAction("&Import data…");
  connect(import, &QAction::triggered, this, &MainWindow::import_data_dialog);
  file->addSeparator();
  connect(file->addAction("&Export view…"), &QAction::triggered, this, &MainWindow::export_view_dialog);
  connect(file->addAction("Export &all views…"), &QAction::triggered, this, [this] {
    const QString folder = QFileDialog::getExistingDirectory(this, "Export all views into");
    widgets::FigureSize size;
    if (!folder.isEmpty() && ask_figure_size(this, size)) export_all_views(folder, "png", size);
  });
  connect(file->addAction("Export view &data…"), &QAction::triggered, this, [this] {
    const QString path = ask_save_path(this, "Export the data of the view", {}, "CSV (*.csv);;MATLAB (*.mat)");
    if (!path.isEmpty() && !export_view_data(path)) warn("Export failed");
  });
  file->addSeparator();
  auto* quit = file->addAction("&Quit");
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);

  auto* edit = menuBar()->addMenu("&Edit");
  QAction* undo = undo_->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undo_->createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);

  build_view_menu(menuBar()->addMenu("&View"));

  auto* sim = menuBar()->addMenu("&Simulation");
  auto* simulate = sim->addAction("&Simulate AMB…");
  simulate->setToolTip("Nonlinear simulation of the 2-DOF 8-pole AMB with switching amplifiers (chapter 2)");
  connect(simulate, &QAction::triggered, this, [this] { simulate_dialog(selected_id()); });
  auto* quick = sim->addAction("&Quick start: self-sensing bearing");
  quick->setToolTip("A 0.3 s sweep of 20 µm, 5 → 200 Hz, at the reference of the bundled self-sensing bearing");
  connect(quick, &QAction::triggered, this, &MainWindow::quick_start);
  auto* analysis = menuBar()->addMenu("&Analysis");
  // Each item shows its dock; a null dock is the separator between the data/model tools and robustness.
  const std::vector<std::tuple<const char*, const char*, QDockWidget*>> docks = {
      {"&Frequency-amplitude graph\u2026", "Where the bearing behaves linearly: sweeps over amplitudes, regions A–D (section 3.2.3)",
       fagraph_dock_},
      {"&Identification\u2026", "MIMO state-space models from input/output data: N4SID, MOESP, PEM, ARX (sections 3.3–3.7)",
       identify_dock_},
      {"AMB subsystem &chain\u2026", "Amplifier, plant and DCM models from one closed-loop experiment, their loop with the PID, "
                                     "and its R\u00b2 against the simulator (sections 3.4, 5.1)", amb_chain_dock_},
      {"Is this data &LTI?\u2026", "Run test (stationarity), R\u00b2 and gain measures (linearity) of a data set, before "
                                   "identifying anything (section 3.1)", diagnosis_dock_},
      {"&Residual \u2192 effect\u2026", "Trace the residual between a model and measured data to the effects the model "
                                       "lacks, and the error before and after (issue 12)", discrepancy_dock_},
      {"", "", nullptr},
      {"&\u03bc analysis\u2026", "Mixed \u03bc bounds, stability margin and exact real-parameter margin of an uncertain loop "
                                 "(appendix C, chapter 5)", mu_dock_},
      {"Uncertainty &weights\u2026", "Weights over-bounding an ETFE's magnitude, both fitters (section 4.4.3)", weights_dock_},
      {"&Monte Carlo\u2026", "Probability of instability or delevitation under drawn perturbations (section 4.5)",
       montecarlo_dock_}};
  for (const auto& [title, tip, dock] : docks) {
    if (!dock) {
      analysis->addSeparator();
      continue;
    }
    auto* action = analysis->addAction(QString::fromUtf8(title));
    action->setToolTip(tip);
    connect(action, &QAction::triggered, this, [dock = dock] {
      dock->show();
      dock->raise();
    });
  }
  auto* jobs_menu = menuBar()->addMenu("&Jobs");
  connect(jobs_menu->addAction("&Cancel all"), &QAction::triggered, jobs_, &JobRunner::cancel_all);

  auto* help = menuBar()->addMenu("&Help");
  connect(help->addAction("&About AMB Studio"), &QAction::triggered, this, [this] {
    QMessageBox::about(this, "About AMB Studio",
                       QString("<b>AMB Studio %1</b><p>Robustness estimation of (self-sensing) active magnetic "
                               "bearings: nonlinear simulation, identification, uncertainty and \u03bc-analysis.</p>"
                               "<p>Reference: %2.</p>")
                           .arg(AMBSTUDIO_VERSION, kReference));
  });

  auto* tools = addToolBar("Main");
  tools->setObjectName("main_toolbar");
  tools->addAction(quick);
  tools->addAction(simulate);
  tools->addAction(open_model_action);
  tools->addAction(save);
}

void MainWindow::build_view_menu(QMenu* view) {
  for (QDockWidget* dock : findChildren<QDockWidget*>()) view->addAction(dock->toggleViewAction());
  view->addSeparator();
  auto* tabbed = view->addAction("&Tabbed views");
  tabbed->setCheckable(true);
  tabbed->setChecked(true);
  connect(tabbed, &QAction::toggled, workspace_, &Workspace::set_tabbed);
  connect(view->addAction("T&ile views"), &QAction::triggered, this, [this, tabbed] {
    tabbed->setChecked(false);
    workspace_->tileSubWindows();
  });
  connect(view->addAction("&Reset layout"), &QAction::triggered, this, [this] {
    for (QDockWidget* dock : findChildren<QDockWidget*>()) dock->show();
    fit_to_screen();
  });
}

void MainWindow::tree_context_menu(const QPoint& at) {
  const int id = project_->id_at(tree_->indexAt(at));
  const ProjectEntry* e = project_->entry(id);
  if (!e) return;
  QMenu menu;
  if (e->kind == EntryKind::System) {
    connect(menu.addAction("Simulate…"), &QAction::triggered, this, [this, id] { simulate_dialog(id); });
    connect(menu.addAction("Edit parameters"), &QAction::triggered, this, [this, id] { open_entry(id); });
    auto* force = menu.addAction("Force surface");
    force->setToolTip("The bearing's force over rotor position and control current, from the reluctance network "
                      "(section 3.2.1, figure 3.3)");
    connect(force, &QAction::triggered, this, [this, id] { open_force_surface(id); });
  } else {
    connect(menu.addAction("Open"), &QAction::triggered, this, [this, id] { open_entry(id); });
  }
  if (e->kind == EntryKind::Simulation) {
    connect(menu.addAction("Re-run"), &QAction::triggered, this, [this, id] {
      if (const ProjectEntry* s = project_->entry(id))
        run_simulation(amb::simulation_request_from_json(s->request, s->name.toStdString()));
    });
    connect(menu.addAction("Use as data set"), &QAction::triggered, this, [this, id] { data_set_from_simulation(id); });
  }
  std::vector<int> models;
  for (const QModelIndex& i : tree_->selectionModel()->selectedIndexes())
    if (const ProjectEntry* m = project_->entry(project_->id_at(i)); m && m->kind == EntryKind::Model)
      models.push_back(project_->id_at(i));
  if (models.size() > 1)
    connect(menu.addAction("Overlay Bode of the selected models"), &QAction::triggered, this,
            [this, models] { open_overlay(models); });
  connect(menu.addAction("Rename…"), &QAction::triggered, this, [this, id] { rename_dialog(id); });
  if (e->kind != EntryKind::System)
    connect(menu.addAction("Export…"), &QAction::triggered, this, [this, id] { export_entry_dialog(id); });
  menu.addSeparator();
  connect(menu.addAction("Delete"), &QAction::triggered, this, [this, id] {
    const ProjectEntry* d = project_->entry(id);
    if (d && QMessageBox::question(this, "Delete", "Delete \u201c" + d->name + "\u201d and its data? This cannot be undone.") ==
                 QMessageBox::Yes)
      delete_entry(id);
  });
  menu.exec(tree_->viewport()->mapToGlobal(at));
}

void MainWindow::simulate_dialog(int system_id) {
  SimulationDialog dialog(this);
  if (const ProjectEntry* e = project_->entry(system_id); e && e->kind == EntryKind::System)
    dialog.set_system(e->source, e->overrides);
  if (dialog.exec() == QDialog::Accepted) run_simulation(dialog.request());
}

void MainWindow::rename_dialog(int id) {
  const ProjectEntry* e = project_->entry(id);
  if (!e) return;
  bool ok = false;
  const QString name = QInputDialog::getText(this, "Rename", "Name", QLineEdit::Normal, e->name, &ok);
  if (ok) rename_entry(id, name);
}

void MainWindow::rename_entry(int id, const QString& name) {
  const ProjectEntry* e = project_->entry(id);
  if (e && !name.trimmed().isEmpty() && name.trimmed() != e->name) undo_->push(new RenameEntry(project_, id, name.trimmed()));
}

void MainWindow::export_entry_dialog(int id) {
  const ProjectEntry* e = project_->entry(id);
  if (!e) return;
  const bool records = e->kind == EntryKind::DataSet || e->kind == EntryKind::Simulation;
  const QString path = ask_save_path(this, "Export " + e->name, file_name_of(e->name),
                                     records ? "CSV (*.csv);;MATLAB (*.mat)" : "JSON (*.json)");
  if (!path.isEmpty() && !export_entry(id, path)) warn("Export failed");
}

bool MainWindow::export_entry(int id, const QString& path) {
  const ProjectEntry* e = project_->entry(id);
  if (!e || e->kind == EntryKind::System) return false;
  try {
    // A model as a model file, a graph or analysis as its result file (the CLI's `--out`, which `figure`
    // reads), a record as data.
    if (e->kind == EntryKind::Model) io::write_model(path.toStdString(), *e->model);
    else if (e->kind == EntryKind::Graph || e->kind == EntryKind::Analysis)
      io::write_text_atomically(path.toStdString(), e->summary.dump(1) + "\n");
    else io::write_time_series(path.toStdString(), *e->record);
  } catch (const std::exception& error) {
    log("Export failed: " + QString::fromUtf8(error.what()));
    return false;
  }
  log("Exported " + e->name + " to " + path);
  return true;
}

// The last message of the log in a dialog: for actions the user started from a dialog, a failure must not
// hide in the status bar.
void MainWindow::warn(const QString& title) { QMessageBox::warning(this, title, last_message_); }

void MainWindow::import_data_dialog() {
  const QString path = QFileDialog::getOpenFileName(this, "Import data", {}, "Time series (*.csv *.mat)");
  if (path.isEmpty()) return;
  try {
    DataImportDialog dialog(path, this);
    if (dialog.exec() == QDialog::Accepted) add_data_set(path, dialog.data_set(), dialog.inputs(), dialog.outputs());
  } catch (const std::exception& error) {
    log(QString("Cannot import data: ") + QString::fromUtf8(error.what()));
    warn("Cannot import data");
  }
}

// ---- project files

void MainWindow::new_project() {
  project_->clear_entries();
  undo_->clear();
  add_bundled_systems();
  project_path_.clear();
  set_modified(false);
}

bool MainWindow::save_project(const QString& path) {
  ProjectContents contents;
  const QStringList open = workspace_->open_keys();
  for (EntryKind kind : kAllEntryKinds)
    for (int id : project_->ids(kind)) {
      contents.entries.push_back(*project_->entry(id));
      contents.open.push_back(open.contains(view_key(id)));
    }
  try {
    gui::save_project(path.toStdString(), contents);
  } catch (const std::exception& error) {
    log("Cannot save the project: " + QString::fromUtf8(error.what()));
    return false;
  }
  if (path != autosave_path()) {
    project_path_ = path;
    set_modified(false);
    undo_->setClean();
    remember_recent(path);
    log("Saved " + path);
  }
  return true;
}

bool MainWindow::open_project(const QString& path) {
  ProjectContents contents;
  try {
    contents = load_project(path.toStdString());
  } catch (const std::exception& error) {
    log("Cannot open the project: " + QString::fromUtf8(error.what()));
    return false;
  }
  project_->clear_entries();
  undo_->clear();
  std::vector<int> to_open;
  for (std::size_t k = 0; k < contents.entries.size(); ++k) {
    const int id = project_->add(std::move(contents.entries[k]));
    if (contents.open[k]) to_open.push_back(id);
  }
  for (int id : to_open) open_entry(id);
  project_path_ = path == autosave_path() ? QString() : path;
  set_modified(path == autosave_path());  // a recovered project is not saved anywhere yet
  if (!project_path_.isEmpty()) remember_recent(path);
  log("Opened project " + path);
  return true;
}

void MainWindow::save_as_dialog() {
  QString path = ask_save_path(this, "Save project", project_path_, "AMB Studio projects (*.ambproj)");
  if (path.isEmpty()) return;
  if (!path.endsWith(".ambproj")) path += ".ambproj";
  if (!save_project(path)) warn("Cannot save the project");
}

void MainWindow::open_project_dialog() {
  const QString path = QFileDialog::getOpenFileName(this, "Open project", {}, "AMB Studio projects (*.ambproj)");
  if (!path.isEmpty()) open_project(path);
}

QString MainWindow::autosave_path() {
  const QString folder = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  QDir().mkpath(folder);
  return folder + "/autosave.ambproj";
}

void MainWindow::autosave_now() {
  const bool modified = modified_;
  if (save_project(autosave_path())) log("Autosaved to " + autosave_path());
  set_modified(modified);
}

void MainWindow::remember_recent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recent_projects").toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > kMaxRecent) recent.removeLast();
  settings.setValue("recent_projects", recent);
  rebuild_recent_menu();
}

void MainWindow::rebuild_recent_menu() {
  recent_menu_->clear();
  const QStringList recent = QSettings().value("recent_projects").toStringList();
  for (const QString& path : recent)
    connect(recent_menu_->addAction(QFileInfo(path).fileName()), &QAction::triggered, this,
            [this, path] { open_project(path); });
  recent_menu_->setEnabled(!recent.isEmpty());
}

// ---- exports

bool MainWindow::export_current_view(const QString& path, const widgets::FigureSize& size) {
  auto* view = qobject_cast<ResultView*>(workspace_->current_view());
  if (!view) {
    log("Nothing to export: open a view first");
    return false;
  }
  try {
    view->export_image(path.toStdString(), size);
  } catch (const std::exception& error) {
    log("Export failed: " + QString::fromUtf8(error.what()));
    return false;
  }
  log("Exported the view to " + path);
  return true;
}

int MainWindow::export_all_views(const QString& folder, const QString& format, const widgets::FigureSize& size) {
  int written = 0;
  for (const QString& key : workspace_->open_keys()) {
    auto* view = qobject_cast<ResultView*>(workspace_->view(key));
    if (!view || !view->has_figure()) continue;
    const QString title = view->parentWidget() ? view->parentWidget()->windowTitle() : key;
    const QString path = QDir(folder).filePath(file_name_of(title) + "." + format);
    try {
      view->export_image(path.toStdString(), size);
      ++written;
    } catch (const std::exception& error) {
      log("Export of " + title + " failed: " + QString::fromUtf8(error.what()));
    }
  }
  log(QString("Exported %1 views to %2").arg(written).arg(folder));
  return written;
}

bool MainWindow::export_view_data(const QString& path) {
  auto* view = qobject_cast<ResultView*>(workspace_->current_view());
  if (!view) {
    log("Nothing to export: open a view first");
    return false;
  }
  try {
    view->export_data(path.toStdString());
  } catch (const std::exception& error) {
    log("Export failed: " + QString::fromUtf8(error.what()));
    return false;
  }
  log("Exported the data of the view to " + path);
  return true;
}

void MainWindow::export_view_dialog() {
  const QString path = ask_save_path(this, "Export view", {}, "PNG (*.png);;SVG (*.svg);;PDF (*.pdf)");
  widgets::FigureSize size;
  if (!path.isEmpty() && ask_figure_size(this, size) && !export_current_view(path, size)) warn("Export failed");
}

}  // namespace ambstudio::gui
