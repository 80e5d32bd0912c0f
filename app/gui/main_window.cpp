#include "app/gui/main_window.hpp"

#include <QAction>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QProgressBar>
#include <QStatusBar>
#include <QTreeView>

#include "app/gui/job_runner.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"
#include "io/model_file.hpp"
#include "amb/simulator.hpp"
#include "signals/excitation_spec.hpp"
#include "widgets/bode_plot.hpp"
#include "widgets/time_series_plot.hpp"

namespace ambstudio::gui {

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), project_(new ProjectModel(this)), tree_(new QTreeView), jobs_(new JobRunner(0, this)),
      progress_(new QProgressBar) {
  setWindowTitle(QString("AMB Studio %1").arg(AMBSTUDIO_VERSION));
  resize(1200, 800);
  setDockNestingEnabled(true);

  tree_->setModel(project_);
  tree_->expandAll();
  auto* tree_dock = new QDockWidget("Project", this);
  tree_dock->setObjectName("project_tree");
  tree_dock->setWidget(tree_);
  addDockWidget(Qt::LeftDockWidgetArea, tree_dock);
  connect(tree_, &QTreeView::doubleClicked, this, &MainWindow::open_selected);

  auto* centre = new QLabel("Open a model (File \u2192 Open model…) or double-click an item in the project tree.");
  centre->setAlignment(Qt::AlignCenter);
  setCentralWidget(centre);

  progress_->setRange(0, 1000);
  progress_->setMaximumWidth(240);
  progress_->hide();
  statusBar()->addPermanentWidget(progress_);
  connect(jobs_, &JobRunner::progress, this, [this](const QString& label, double f, const QString& msg) {
    progress_->show();
    progress_->setValue(int(f * 1000));
    statusBar()->showMessage(label + ": " + msg);
  });
  connect(jobs_, &JobRunner::finished, this, [this](const QString& label, const QString& msg) {
    progress_->hide();
    statusBar()->showMessage(label + " finished: " + msg, 10000);
  });
  connect(jobs_, &JobRunner::failed, this, [this](const QString& label, const QString& err) {
    progress_->hide();
    statusBar()->showMessage(label + " failed: " + err);
  });
  build_menus();
  statusBar()->showMessage("Ready");
}

void MainWindow::build_menus() {
  auto* file = menuBar()->addMenu("&File");
  auto* open = file->addAction("&Open model…");
  open->setShortcut(QKeySequence::Open);
  connect(open, &QAction::triggered, this, &MainWindow::open_model_dialog);
  file->addSeparator();
  auto* quit = file->addAction("&Quit");
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);
  auto* sim = menuBar()->addMenu("&Simulation");
  connect(sim->addAction("&Simulate AMB…"), &QAction::triggered, this, &MainWindow::simulation_dialog);
  auto* jobs = menuBar()->addMenu("&Jobs");
  connect(jobs->addAction("&Cancel all"), &QAction::triggered, jobs_, &JobRunner::cancel_all);
}

void MainWindow::open_model_dialog() {
  const QString path = QFileDialog::getOpenFileName(this, "Open state-space model", {}, "Models (*.json)");
  if (!path.isEmpty()) open_model(path);
}

void MainWindow::open_selected() {
  const QString path = tree_->currentIndex().data(ProjectModel::kPathRole).toString();
  if (!path.isEmpty()) open_model(path);
}

bool MainWindow::open_model(const QString& path) {
  try {
    const lti::StateSpace model = io::read_model(path.toStdString());
    const QString name = QFileInfo(path).completeBaseName();
    auto* plot = new widgets::BodePlot;
    const auto [fmin, fmax] = widgets::default_frequency_range(model);
    plot->add_model(name, model, fmin, fmax);
    auto* dock = new QDockWidget("Bode: " + name, this);
    dock->setObjectName("bode_" + name);
    dock->setWidget(plot);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    project_->add_entry(ProjectModel::Category::Models, name, path);
    tree_->expandAll();
    statusBar()->showMessage("Opened " + path, 5000);
    return true;
  } catch (const std::exception& e) {
    statusBar()->showMessage(QString("Cannot open model: ") + e.what());
    return false;
  }
}

int MainWindow::dock_count() const { return findChildren<QDockWidget*>().size(); }

void MainWindow::simulation_dialog() {
  SimulationDialog dialog(this);
  if (dialog.exec() == QDialog::Accepted) run_simulation(dialog.request());
}

void MainWindow::run_simulation(const SimulationRequest& request) {
  const QString label = QString("simulation %1 (%2)").arg(++simulations_).arg(request.system);
  auto record = std::make_shared<amb::MemorySink>();
  auto retainer = std::make_shared<double>(0.0);
  connect(jobs_, &JobRunner::finished, this, [this, label, record, retainer](const QString& done, const QString&) {
    if (done != label) return;
    auto column = [&](const char* name) {
      const Eigen::VectorXd c = record->column(name);
      return std::vector<double>(c.data(), c.data() + c.size());
    };
    auto* position = new widgets::TimeSeriesPlot("Rotor position", "Position [\u00b5m]");
    position->add_series("x", column("x"), record->rate_hz, 0, 1e6);
    position->add_series("y", column("y"), record->rate_hz, 0, 1e6);
    position->add_series("reference y", column("ref_y"), record->rate_hz, 0, 1e6);
    auto* currents = new widgets::TimeSeriesPlot("Coil currents", "Current [A]");
    for (const char* c : {"i1", "i2", "i3", "i4"}) currents->add_series(c, column(c), record->rate_hz);
    auto* orbit = new widgets::OrbitPlot(column("x"), column("y"), *retainer);
    for (auto [title, widget] : {std::pair<QString, QWidget*>{"Position", position}, {"Currents", currents}, {"Orbit", orbit}}) {
      auto* dock = new QDockWidget(label + ": " + title, this);
      dock->setObjectName(label + title);
      dock->setWidget(widget);
      addDockWidget(Qt::RightDockWidgetArea, dock);
    }
    project_->add_entry(ProjectModel::Category::Results, label, "");
    tree_->expandAll();
  });
  jobs_->start(label, [request, record, retainer](const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel) {
    const amb::SystemParameters p = amb::load_system(request.system.toStdString(), request.overrides());
    *retainer = p.retainer_clearance;
    amb::SimulationOptions o;
    o.duration = request.duration;
    o.output_rate_hz = request.rate_hz;
    o.point = static_cast<amb::InjectionPoint>(request.point);
    o.axis = request.axis == "x" ? amb::InjectionAxis::X : request.axis == "y" ? amb::InjectionAxis::Y : amb::InjectionAxis::XY;
    if (!request.excitation.isEmpty()) {
      const auto e = signals::excitation_from_spec(request.excitation.toStdString(), {request.duration, p.control_frequency});
      o.injection = e.values;
      o.injection_rate_hz = e.sample_rate_hz;
    }
    o.progress = progress;
    o.cancel = cancel;
    const amb::SimulationSummary s = amb::simulate(p, o, *record);
    return s.levitated ? QString("levitated, %1x real time").arg(s.realtime_factor, 0, 'f', 2)
                       : QString("delevitated at %1 s").arg(s.delevitation_time);
  });
}

}  // namespace ambstudio::gui
