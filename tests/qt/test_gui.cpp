// GUI: the main window opens a model into a Bode dock; jobs run without blocking the event loop.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSpinBox>
#include <QElapsedTimer>
#include <QStatusBar>
#include <QTimer>
#include <QTreeWidget>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "app/cli/cli_app.hpp"
#include "app/common/lti_report.hpp"
#include "app/gui/job_runner.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/model_properties.hpp"
#include "app/gui/project_model.hpp"
#include "app/gui/simulation_dialog.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "io/csv.hpp"
#include "io/model_file.hpp"
#include "lti/transfer_function.hpp"

using namespace ambstudio;

namespace {
// Turns the event loop until `done()` holds or `timeout_ms` have passed.
template <class Done>
void process_events_until(Done done, int timeout_ms) {
  QElapsedTimer clock;
  clock.start();
  while (!done() && clock.elapsed() < timeout_ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
}
}  // namespace

TEST(MainWindow, OpensAModelIntoABodeDockAndRefusesABadOne) {
  gui::MainWindow w;
  w.show();
  const int docks = w.dock_count();
  EXPECT_EQ(docks, 1);  // the project tree
  const auto path = std::filesystem::temp_directory_path() / ("ambstudio_gui_" + std::to_string(::getpid()) + ".json");
  io::write_model(path.string(), lti::to_state_space(lti::TransferFunction{{1.0}, {1.0, 1.0}, 0.0}));
  EXPECT_TRUE(w.open_model(QString::fromStdString(path.string())));
  EXPECT_EQ(w.dock_count(), docks + 1);
  EXPECT_EQ(w.project()->category_item(gui::ProjectModel::Category::Models)->rowCount(), 1);
  EXPECT_FALSE(w.open_model("/nonexistent/model.json"));
  EXPECT_EQ(w.dock_count(), docks + 1);
  std::filesystem::remove(path);
}

namespace {
// The value column of the row at `path` (keys from the root, e.g. {"hinf", "value"}); empty if absent.
QString property_text(const QTreeWidget* tree, const QStringList& path) {
  const QTreeWidgetItem* item = tree->invisibleRootItem();
  for (const QString& key : path) {
    const QTreeWidgetItem* next = nullptr;
    for (int i = 0; i < item->childCount() && !next; ++i)
      if (item->child(i)->text(0) == key) next = item->child(i);
    if (!next) return {};
    item = next;
  }
  return item->text(1);
}
}  // namespace

// Reference: the lowpass 100/(s² + 4s + 100) (ω = 10, ζ = 0.2) peaks at 1/(2ζ√(1−ζ²)) = 2.5516 (textbook
// resonance), and the panel shows the numbers of reports::lti_report, the JSON of `ambstudio-cli lti`.
TEST(ModelPropertiesView, ShowsTheLtiReportOfTheModel) {
  const lti::StateSpace model = lti::to_state_space(lti::TransferFunction{{100.0}, {1.0, 4.0, 100.0}, 0.0});
  gui::ModelPropertiesView view(model);
  view.show();
  const QTreeWidget* tree = view.tree();
  EXPECT_EQ(property_text(tree, {"stable"}), "yes");
  const QString hinf = property_text(tree, {"hinf", "value"});
  EXPECT_NEAR(hinf.toDouble(), 1 / (2 * 0.2 * std::sqrt(1 - 0.04)), 1e-5) << hinf.toStdString();
  const nlohmann::json report = reports::lti_report(model);
  EXPECT_EQ(hinf, QString::number(report["hinf"]["value"].get<double>(), 'g', 6));
  EXPECT_EQ(property_text(tree, {"margins", "gain_margin"}), "—");  // never −180°: infinite gain margin
  EXPECT_EQ(property_text(tree, {"poles", "1"}).count('j'), 1);

  gui::ModelPropertiesView unstable(lti::to_state_space(lti::TransferFunction{{1.0}, {1.0, -1.0}, 0.0}));
  EXPECT_EQ(property_text(unstable.tree(), {"stable"}), "no");
  EXPECT_EQ(property_text(unstable.tree(), {"hinf", "reason"}), "unstable");
}

TEST(JobRunner, EventLoopKeepsTurningWhileAJobRuns) {
  gui::JobRunner runner(2);
  int ticks = 0, progress_calls = 0;
  bool done = false;
  QString message;
  QObject::connect(&runner, &gui::JobRunner::progress, [&](const QString&, double, const QString&) { ++progress_calls; });
  QObject::connect(&runner, &gui::JobRunner::finished, [&](const QString&, const QString& m) { done = true, message = m; });
  QTimer timer;
  QObject::connect(&timer, &QTimer::timeout, [&] { ++ticks; });
  timer.start(10);
  runner.start("sleepy", [](const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel) {
    for (int i = 0; i < 10; ++i) {
      cancel.throw_if_cancelled();
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      progress((i + 1) / 10.0, "step");
    }
    return QString("ok");
  });
  process_events_until([&] { return done; }, 10000);
  ASSERT_TRUE(done);
  EXPECT_EQ(message, "ok");
  EXPECT_EQ(progress_calls, 10);
  EXPECT_GE(ticks, 10);  // the GUI thread handled timer events during the 300 ms job
  EXPECT_EQ(runner.running(), 0);
}

TEST(JobRunner, CancellationAndFailureAreReported) {
  gui::JobRunner runner(1);
  QString error;
  QObject::connect(&runner, &gui::JobRunner::failed, [&](const QString&, const QString& e) { error = e; });
  runner.start("failing", [](const jobs::ProgressCallback&, const jobs::CancellationToken&) -> QString {
    throw std::runtime_error("boom");
  });
  process_events_until([&] { return !error.isEmpty(); }, 10000);
  EXPECT_EQ(error, "boom");
}

TEST(MainWindow, RunsASimulationInTheBackgroundAndOpensItsPlots) {
  gui::MainWindow w;
  const int docks = w.dock_count();
  amb::SimulationRequest r;
  r.duration_s = 0.02;
  r.excitation = "multisine:amplitude=10e-6,f0=5,f1=100";
  w.run_simulation(r);
  EXPECT_EQ(w.dock_count(), docks);  // returned at once; the job runs on the engine's pool
  process_events_until([&] { return w.dock_count() >= docks + 3; }, 30000);
  EXPECT_EQ(w.dock_count(), docks + 3);  // position, currents, orbit
  EXPECT_EQ(w.project()->category_item(gui::ProjectModel::Category::Results)->rowCount(), 1);
}

TEST(SimulationDialog, ShowsTheSystemsEffectSwitchesAndPassesOverrides) {
  gui::SimulationDialog dialog;
  ASSERT_NE(dialog.switch_box("saturation"), nullptr);
  ASSERT_NE(dialog.switch_box("eddy_currents"), nullptr);
  // As the system files have them: the sensed AMB without eddy currents, the self-sensing one with them.
  dialog.system_box()->setCurrentText("sensed");
  EXPECT_FALSE(dialog.switch_box("eddy_currents")->isChecked());
  dialog.system_box()->setCurrentText("self_sensing");
  EXPECT_TRUE(dialog.switch_box("eddy_currents")->isChecked());
  EXPECT_TRUE(dialog.switch_box("dcm_self_sensing")->isChecked());
  dialog.switch_box("saturation")->setChecked(true);
  dialog.other_keys_edit()->setText("amplifier_current_limit=4.5, sensor_noise=1e-7");
  const auto o = dialog.request().overrides;
  EXPECT_EQ(o.at("saturation"), "true");
  EXPECT_EQ(o.at("gravity"), "true");
  EXPECT_EQ(o.at("amplifier_current_limit"), "4.5");
  EXPECT_EQ(o.at("sensor_noise"), "1e-7");
  dialog.other_keys_edit()->setText("amplifier_current_limit");
  EXPECT_THROW(dialog.request(), InvalidInput);
}

TEST(SimulationDialog, OkWithAProblemKeepsTheDialogOpenAndSaysWhatIsWrong) {
  gui::SimulationDialog dialog;
  dialog.other_keys_edit()->setText("mass=-2");
  dialog.excitation_edit()->setText("sweep:amplitude=1e-6,f0=5,f1=50");
  dialog.accept();
  EXPECT_EQ(dialog.result(), QDialog::Rejected);  // not accepted
  EXPECT_TRUE(dialog.problems_text().contains("mass")) << dialog.problems_text().toStdString();
  dialog.other_keys_edit()->setText("");
  dialog.accept();
  EXPECT_EQ(dialog.result(), QDialog::Accepted);
  EXPECT_TRUE(dialog.problems_text().isEmpty());
}

// The window keeps the whole record: 100 s at 1 MHz of all signals is 8 B × 1e8 samples × (signals + time),
// 28 GB for the sensed system, more than half the memory of any machine this runs on (the issue measured a
// 3 s run at 1.46 GB). The dialog says so with the estimate before anything runs.
TEST(SimulationDialog, ARecordTooLargeForMemoryIsRefusedWithTheEstimate) {
  gui::SimulationDialog dialog;
  dialog.duration_box()->setValue(100);
  dialog.rate_box()->setValue(1e6);
  dialog.accept();
  EXPECT_EQ(dialog.result(), QDialog::Rejected);
  EXPECT_TRUE(dialog.problems_text().contains("resources: the run needs about")) << dialog.problems_text().toStdString();
  const double columns = double(amb::recorded_signal_names(amb::load_system("sensed")).size() + 1);
  const QString record = QString::fromStdString("record " + format_number(8 * 1e8 * columns / 1e9, 3) + " GB");
  EXPECT_TRUE(dialog.problems_text().contains(record)) << dialog.problems_text().toStdString();
}

TEST(MainWindow, ASimulationWithABadKeyReportsTheErrorAndOpensNoPlots) {
  gui::MainWindow w;
  const int docks = w.dock_count();
  amb::SimulationRequest r;
  r.duration_s = 0.01;
  r.overrides["no_such_key"] = "1";
  w.run_simulation(r);
  process_events_until([&] { return w.statusBar()->currentMessage().contains("failed"); }, 10000);
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("unknown key 'no_such_key'")) << w.statusBar()->currentMessage().toStdString();
  EXPECT_EQ(w.dock_count(), docks);
  EXPECT_EQ(w.project()->category_item(gui::ProjectModel::Category::Results)->rowCount(), 0);
}

// The dialog and the CLI fill the same engine request: the same settings and seed give the same record,
// bit for bit (second path: the CLI's streamed CSV, whose numbers read back exactly).
TEST(SimulationDialog, GivesTheSameRecordAsTheCliForTheSameRequestAndSeed) {
  gui::SimulationDialog dialog;
  dialog.system_box()->setCurrentText("sensed");
  dialog.duration_box()->setValue(0.02);
  dialog.rate_box()->setValue(20000);
  dialog.point_box()->setCurrentIndex(1);  // 2: controller output
  dialog.axis_box()->setCurrentText("x");
  dialog.seed_box()->setValue(11);
  dialog.excitation_edit()->setText("white:amplitude=0.05,f0=1,f1=500");  // random: takes the seed
  dialog.other_keys_edit()->setText("sensor_noise=2e-7");                  // seeded noise
  amb::PreparedSimulation run = amb::prepare(dialog.request());
  amb::TimeSeriesSink sink;
  amb::simulate(run.system, run.options, sink);

  const std::filesystem::path csv = std::filesystem::temp_directory_path() / ("ambstudio_gui_cli_" + std::to_string(::getpid()) + ".csv");
  std::vector<std::string> args = {"ambstudio-cli", "simulate", "--system", "sensed", "--duration", "0.02", "--rate", "20000",
                                   "--point", "2", "--axis", "x", "--seed", "11", "--excitation",
                                   "white:amplitude=0.05,f0=1,f1=500", "--set", "sensor_noise=2e-7", "--out", csv.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  ASSERT_EQ(cli::run_cli(static_cast<int>(argv.size()), argv.data(), out, err), 0) << err.str();
  const io::TimeSeries from_cli = io::read_csv(csv.string());
  std::filesystem::remove(csv);
  EXPECT_EQ(from_cli.names, sink.record().names);
  EXPECT_EQ(from_cli.units, sink.record().units);
  ASSERT_EQ(from_cli.values.rows(), sink.record().values.rows());
  EXPECT_TRUE(from_cli.values == sink.record().values);  // bit-identical
  EXPECT_GT(sink.record().signal("x").cwiseAbs().maxCoeff(), 1e-7);  // the excitation did something
}
