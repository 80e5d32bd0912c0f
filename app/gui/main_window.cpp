#include "app/gui/main_window.hpp"

#include <QAction>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QProgressBar>
#include <QSplitter>
#include <QStandardItem>
#include <QStatusBar>
#include <QTreeView>

#include "app/gui/job_runner.hpp"
#include "app/gui/model_properties.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"
#include "io/model_file.hpp"
#include "amb/simulation_request.hpp"
#include "widgets/bode_plot.hpp"
#include "widgets/display_units.hpp"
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
    // The model's LTI properties (the `ambstudio-cli lti` numbers) beside its Bode plot, in the same dock.
    auto* split = new QSplitter(Qt::Horizontal);
    split->addWidget(plot);
    split->addWidget(new ModelPropertiesView(model));
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 1);
    dock->setWidget(split);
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

// The job's outcome, handed from the engine's thread to the GUI's finished handler, which takes it.
struct SimulationOutcome {
  io::TimeSeries record;
  double retainer_clearance_m = 0;
  nlohmann::json summary;
};

void MainWindow::run_simulation(const amb::SimulationRequest& request) {
  const QString label = QString("simulation %1 (%2)").arg(++simulations_).arg(QString::fromStdString(request.system));
  auto outcome = std::make_shared<SimulationOutcome>();
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = connect(jobs_, &JobRunner::finished, this, [this, label, outcome, connection](const QString& done, const QString&) {
    if (done != label) return;
    disconnect(*connection);
    const io::TimeSeries& record = outcome->record;
    auto column = [&](const char* name) {
      const Eigen::VectorXd c = record.signal(name);
      return std::vector<double>(c.data(), c.data() + c.size());
    };
    // Axis labels and scales from the record's units (widgets/display_units.hpp), as the figures have them.
    const widgets::DisplayScale length = widgets::display_scale_of(record.unit("y"));
    const widgets::DisplayScale current = widgets::display_scale_of(record.unit("i1"));
    auto* position = new widgets::TimeSeriesPlot("Rotor position", length.axis_label());
    position->add_series("x", column("x"), record.sample_rate_hz, 0, length.factor);
    position->add_series("y", column("y"), record.sample_rate_hz, 0, length.factor);
    position->add_series("reference y", column("ref_y"), record.sample_rate_hz, 0, length.factor);
    auto* currents = new widgets::TimeSeriesPlot("Coil currents", current.axis_label());
    for (const char* c : {"i1", "i2", "i3", "i4"}) currents->add_series(c, column(c), record.sample_rate_hz, 0, current.factor);
    auto* orbit = new widgets::OrbitPlot(column("x"), column("y"), outcome->retainer_clearance_m);
    for (auto [title, widget] : {std::pair<QString, QWidget*>{"Position", position}, {"Currents", currents}, {"Orbit", orbit}}) {
      auto* dock = new QDockWidget(label + ": " + title, this);
      dock->setObjectName(label + title);
      dock->setWidget(widget);
      addDockWidget(Qt::RightDockWidgetArea, dock);
    }
    QStandardItem* entry = project_->add_entry(ProjectModel::Category::Results, label, "");
    entry->setToolTip(QString::fromStdString(outcome->summary.dump(2)));
    outcome->record = io::TimeSeries();  // the plots hold their copies
    tree_->expandAll();
  });
  jobs_->start(label, [request, outcome](const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel) {
    amb::PreparedSimulation run = amb::prepare(request);
    run.options.progress = progress;
    run.options.cancel = cancel;
    amb::TimeSeriesSink sink;
    const amb::SimulationSummary s = amb::simulate(run.system, run.options, sink);
    outcome->record = sink.take_record();
    outcome->retainer_clearance_m = run.system.retainer_clearance;
    outcome->summary = amb::summary_to_json(s, run.system);
    return s.levitated ? QString("levitated, %1x real time").arg(s.realtime_factor, 0, 'f', 2)
                       : QString("delevitated at %1 s").arg(s.delevitation_time);
  });
}

}  // namespace ambstudio::gui
