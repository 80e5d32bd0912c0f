// The application shell (issue 11): the window fits the screen, one view per entry, projects round-trip,
// parameter edits undo, jobs cancel alone and free their memory, verdicts show in the view, views export.
#include <gtest/gtest.h>

#include <qwt_plot.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QGuiApplication>
#include <QImage>
#include "widgets/force_surface_view.hpp"
#include <QLineEdit>
#include <QPushButton>
#include <QScreen>
#include <QUndoStack>
#include <cmath>
#include <filesystem>
#include <random>
#include <unistd.h>

#include "ident/diagnostics.hpp"
#include "amb/system_parameters.hpp"
#include "app/gui/data_import_dialog.hpp"
#include "app/gui/fagraph_panel.hpp"
#include "app/gui/identify_panel.hpp"
#include "app/gui/job_runner.hpp"
#include "app/gui/jobs_panel.hpp"
#include "app/gui/live_trace.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/project_model.hpp"
#include "app/gui/result_views.hpp"
#include "app/gui/system_editor.hpp"
#include "app/gui/workspace.hpp"
#include "fagraph/graph_json.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/model_file.hpp"
#include "lti/analysis.hpp"
#include "lti/simulate.hpp"
#include "lti/transfer_function.hpp"
#include "widgets/bode_plot.hpp"
#include "qt/qt_test_support.hpp"

using namespace ambstudio;
using qt_tests::process_events_until;
namespace fs = std::filesystem;

namespace {

// A folder of its own for one test, removed with everything in it.
struct TempFolder {
  fs::path path;
  explicit TempFolder(const std::string& name)
      : path(fs::temp_directory_path() / ("ambstudio_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempFolder() { fs::remove_all(path); }
  QString file(const std::string& name) const { return QString::fromStdString((path / name).string()); }
};

QString write_first_order(const TempFolder& dir, const std::string& name, double pole) {
  const QString path = dir.file(name + ".json");
  io::write_model(path.toStdString(), lti::to_state_space(lti::TransferFunction{{pole}, {1.0, pole}, 0.0}));
  return path;
}

amb::SimulationRequest short_run() {
  amb::SimulationRequest r;
  r.duration_s = 0.02;
  r.excitation = "multisine:amplitude=10e-6,f0=5,f1=100";
  return r;
}

// Runs a simulation and waits until its result is in the project; returns the result's id.
int simulate(gui::MainWindow& w, const amb::SimulationRequest& r) {
  const std::size_t before = w.project()->ids(gui::EntryKind::Simulation).size();
  w.run_simulation(r);
  process_events_until([&] { return w.project()->ids(gui::EntryKind::Simulation).size() > before; }, 60000);
  const auto ids = w.project()->ids(gui::EntryKind::Simulation);
  return ids.size() > before ? ids.back() : 0;
}

}  // namespace

// The issue measured 1200×2014 px with three models on a 1280×800 screen: docks raised the minimum height.
TEST(MainWindow, StaysWithinTheScreenWithThreeModelsAndTwoSimulations) {
  TempFolder dir("fit");
  gui::MainWindow w;
  w.show();
  for (int k = 1; k <= 3; ++k) ASSERT_TRUE(w.open_model(write_first_order(dir, "m" + std::to_string(k), k)));
  ASSERT_NE(simulate(w, short_run()), 0);
  ASSERT_NE(simulate(w, short_run()), 0);
  QCoreApplication::processEvents();
  const QRect available = w.screen()->availableGeometry();
  EXPECT_EQ(w.workspace()->view_count(), 5);
  EXPECT_LE(w.frameGeometry().width(), available.width());
  EXPECT_LE(w.frameGeometry().height(), available.height());
  EXPECT_LE(w.minimumSizeHint().height(), available.height());
  EXPECT_TRUE(available.contains(w.geometry()));
}

TEST(MainWindow, OpeningAnEntryTwiceGivesOneView) {
  TempFolder dir("once");
  gui::MainWindow w;
  const QString path = write_first_order(dir, "plant", 2);
  ASSERT_TRUE(w.open_model(path));
  ASSERT_TRUE(w.open_model(path));  // the same file: the same entry
  const auto models = w.project()->ids(gui::EntryKind::Model);
  ASSERT_EQ(models.size(), 1u);
  w.open_entry(models[0]);
  w.open_entry(models[0]);
  EXPECT_EQ(w.workspace()->view_count(), 1);
  EXPECT_FALSE(w.open_model(dir.file("missing.json")));
  EXPECT_TRUE(w.log_text().contains("missing.json"));
  EXPECT_EQ(w.workspace()->view_count(), 1);
}

// Overlaid models: one view, every model's curves; the channel selector picks one output ← input pair.
TEST(MainWindow, OverlaysModelsInOneBodeViewWithAChannelSelector) {
  TempFolder dir("overlay");
  gui::MainWindow w;
  ASSERT_TRUE(w.open_model(write_first_order(dir, "a", 1)));
  ASSERT_TRUE(w.open_model(write_first_order(dir, "b", 10)));
  const lti::StateSpace mimo(Eigen::MatrixXd::Identity(2, 2) * -1.0, Eigen::MatrixXd::Identity(2, 2),
                             Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2));
  const QString mimo_path = dir.file("mimo.json");
  io::write_model(mimo_path.toStdString(), mimo);
  ASSERT_TRUE(w.open_model(mimo_path));
  w.open_overlay(w.project()->ids(gui::EntryKind::Model));
  auto* view = qobject_cast<gui::BodeView*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(view->plot()->curve_count(), 1 + 1 + 4);
  ASSERT_EQ(view->channel_box()->count(), 1 + 4);  // all, then the MIMO model's four pairs (u1→y1 shared)
  view->channel_box()->setCurrentIndex(1);         // the first pair, which the SISO models have too
  EXPECT_EQ(view->plot()->curve_count(), 3);
}

// The verdict is in the view itself: a banner stating the delevitation time from the run's summary.
TEST(SimulationView, ShowsDelevitationAsABannerInTheView) {
  gui::ProjectEntry e;
  e.kind = gui::EntryKind::Simulation;
  e.summary = {{"levitated", false}, {"delevitation_time", 0.0123}, {"max_radial_m", 2.6e-4}};
  gui::SimulationView down(e);
  EXPECT_TRUE(down.delevitated());
  EXPECT_TRUE(down.banner_text().startsWith("Delevitated at 0.0123 s")) << down.banner_text().toStdString();
  EXPECT_TRUE(down.banner_text().contains("260.0 µm"));
  e.summary = {{"levitated", true}, {"max_radial_m", 1.5e-5}, {"realtime_factor", 2.5}};
  gui::SimulationView up(e);
  EXPECT_FALSE(up.delevitated());
  EXPECT_TRUE(up.banner_text().startsWith("Levitated throughout")) << up.banner_text().toStdString();
}

TEST(MainWindow, UndoesAndRedoesAParameterEdit) {
  gui::MainWindow w;
  const int system = w.project()->ids(gui::EntryKind::System).front();
  w.open_entry(system);
  auto* editor = qobject_cast<gui::SystemEditor*>(w.properties_widget());
  ASSERT_NE(editor, nullptr);
  const QString before = editor->value_text("mass");
  ASSERT_TRUE(editor->edit("mass", "3.5"));
  EXPECT_EQ(w.project()->entry(system)->overrides.at("mass"), "3.5");
  EXPECT_EQ(editor->value_text("mass"), "3.5");
  EXPECT_TRUE(w.is_modified());
  w.undo_stack()->undo();
  EXPECT_EQ(w.project()->entry(system)->overrides.count("mass"), 0u);
  EXPECT_EQ(editor->value_text("mass"), before);
  w.undo_stack()->redo();
  EXPECT_EQ(editor->value_text("mass"), "3.5");
  // Out of the key's range (engine/amb/README.md): refused with the parameter named, nothing to undo.
  const int steps = w.undo_stack()->count();
  EXPECT_FALSE(editor->edit("mass", "-1"));
  EXPECT_TRUE(editor->problem_text().startsWith("Mass:")) << editor->problem_text().toStdString();
  EXPECT_EQ(w.undo_stack()->count(), steps);
  EXPECT_EQ(editor->value_text("mass"), "3.5");
}

// A project saved, closed and reopened has every entry back: the system's edits, the model (exactly), the
// simulation's record (bit for bit, through .mat) and summary, and the views that were open.
TEST(MainWindow, SavesClosesAndReopensAProjectWithEverythingBack) {
  TempFolder dir("project");
  const QString project = dir.file("study.ambproj");
  const QString model_path = write_first_order(dir, "plant", 3);
  Eigen::MatrixXd model_a;
  io::TimeSeries record;
  nlohmann::json summary;
  {
    gui::MainWindow w;
    const int system = w.project()->ids(gui::EntryKind::System).front();
    w.project()->set_overrides(system, {{"mass", "2.5"}});
    ASSERT_TRUE(w.open_model(model_path));
    const int run = simulate(w, short_run());
    ASSERT_NE(run, 0);
    record = *w.project()->entry(run)->record;
    summary = w.project()->entry(run)->summary;
    model_a = w.project()->entry(w.project()->ids(gui::EntryKind::Model)[0])->model->A();
    w.workspace()->close_view(gui::view_key(w.project()->ids(gui::EntryKind::Model)[0]));
    ASSERT_TRUE(w.save_project(project));
    EXPECT_FALSE(w.is_modified());
  }
  fs::remove(model_path.toStdString());  // the project holds the model itself
  gui::MainWindow w;
  ASSERT_TRUE(w.open_project(project)) << w.log_text().toStdString();
  EXPECT_EQ(w.project_path(), project);
  const auto systems = w.project()->ids(gui::EntryKind::System);
  ASSERT_EQ(systems.size(), amb::bundled_system_names().size());
  EXPECT_EQ(w.project()->entry(systems[0])->overrides.at("mass"), "2.5");
  const auto models = w.project()->ids(gui::EntryKind::Model);
  ASSERT_EQ(models.size(), 1u);
  EXPECT_TRUE(w.project()->entry(models[0])->model->A() == model_a);
  const auto runs = w.project()->ids(gui::EntryKind::Simulation);
  ASSERT_EQ(runs.size(), 1u);
  const io::TimeSeries& back = *w.project()->entry(runs[0])->record;
  EXPECT_EQ(back.names, record.names);
  EXPECT_EQ(back.units, record.units);
  EXPECT_EQ(back.sample_rate_hz, record.sample_rate_hz);
  EXPECT_TRUE(back.values == record.values);
  EXPECT_EQ(w.project()->entry(runs[0])->summary, summary);
  // The simulation's view was open, the model's was closed.
  EXPECT_EQ(w.workspace()->open_keys(), QStringList{gui::view_key(runs[0])});
  // A file that is not a project is refused with its name, and the project stays as it was.
  const QString bad = dir.file("bad.ambproj");
  io::write_text_atomically(bad.toStdString(), "{\"format\": \"something else\"}");
  EXPECT_FALSE(w.open_project(bad));
  EXPECT_TRUE(w.log_text().contains("not an AMB Studio project"));
  EXPECT_EQ(w.project()->ids(gui::EntryKind::Simulation).size(), 1u);
}

TEST(MainWindow, AutosavesACopyThatRecoversTheProject) {
  const QString autosave = gui::MainWindow::autosave_path();
  {
    gui::MainWindow w;
    w.project()->set_overrides(w.project()->ids(gui::EntryKind::System).front(), {{"kp", "9000"}});
    w.autosave_now();
    EXPECT_TRUE(w.is_modified());  // an autosave is no save
  }
  ASSERT_TRUE(QFileInfo::exists(autosave));
  gui::MainWindow recovered;
  ASSERT_TRUE(recovered.open_project(autosave));
  EXPECT_EQ(recovered.project()->entry(recovered.project()->ids(gui::EntryKind::System).front())->overrides.at("kp"), "9000");
  EXPECT_TRUE(recovered.project_path().isEmpty());  // saved nowhere yet
  QFile::remove(autosave);
}

// Cancel in the jobs panel stops that job: it is shown as cancelled (not failed), delivers nothing, and
// what it had recorded is gone. Deleting a result frees its record and closes its view.
TEST(MainWindow, ACancelledJobIsShownAsCancelledAndItsMemoryIsFreed) {
  gui::MainWindow w;
  amb::SimulationRequest r;
  r.duration_s = 20;  // minutes of work: it can only end by the cancel
  r.rate_hz = 10000;
  const int job = w.run_simulation(r);
  process_events_until([&] { return w.jobs_panel()->state_text(job).startsWith("running:"); }, 30000);
  QPushButton* cancel = w.jobs_panel()->cancel_button(job);
  ASSERT_NE(cancel, nullptr);
  cancel->click();
  process_events_until([&] { return w.jobs_panel()->state_text(job) == "cancelled"; }, 30000);
  EXPECT_EQ(w.jobs_panel()->state_text(job), "cancelled");
  EXPECT_EQ(w.jobs_panel()->cancel_button(job), nullptr);
  EXPECT_EQ(w.jobs()->running(), 0);
  EXPECT_TRUE(w.project()->ids(gui::EntryKind::Simulation).empty());
  EXPECT_EQ(w.project()->held_bytes(), 0u);
  // Its live traces stay, saying how it ended, until the user closes them.
  ASSERT_EQ(w.workspace()->view_count(), 1);
  auto* live = qobject_cast<gui::LiveTraceView*>(w.workspace()->current_view());
  ASSERT_NE(live, nullptr);
  EXPECT_TRUE(w.workspace()->current_view()->parentWidget()->windowTitle().endsWith("(cancelled)"));
  w.workspace()->close_view(w.workspace()->current_key());

  const int run = simulate(w, short_run());
  ASSERT_NE(run, 0);
  const auto* record = w.project()->entry(run)->record.get();
  EXPECT_EQ(w.project()->held_bytes(), sizeof(double) * std::size_t(record->values.size()));
  std::weak_ptr<const io::TimeSeries> watch = w.project()->entry(run)->record;
  EXPECT_EQ(w.workspace()->view_count(), 1);
  w.delete_entry(run);
  EXPECT_EQ(w.project()->held_bytes(), 0u);
  EXPECT_EQ(w.workspace()->view_count(), 0);
  EXPECT_TRUE(watch.expired());  // no view or handler keeps a copy alive
}

TEST(MainWindow, AFailedJobShowsItsFullMessageAndOpensNothing) {
  gui::MainWindow w;
  amb::SimulationRequest r = short_run();
  r.overrides["no_such_key"] = "1";
  const int job = w.run_simulation(r);
  process_events_until([&] { return w.jobs_panel()->state_text(job).startsWith("failed"); }, 10000);
  EXPECT_TRUE(w.jobs_panel()->state_text(job).contains("unknown key 'no_such_key'")) << w.jobs_panel()->state_text(job).toStdString();
  EXPECT_TRUE(w.project()->ids(gui::EntryKind::Simulation).empty());
  // Only its live view is there, and it says the run failed, with the message.
  ASSERT_EQ(w.workspace()->view_count(), 1);
  auto* live = qobject_cast<gui::LiveTraceView*>(w.workspace()->current_view());
  ASSERT_NE(live, nullptr);
  EXPECT_TRUE(live->status_text().contains("unknown key 'no_such_key'"));
  EXPECT_TRUE(live->parentWidget()->windowTitle().endsWith("(failed)"));
}

// Export from the GUI: the view as an image, and its data. Reference for the data: |1/(jω + 1)| in dB,
// −10 log10(1 + ω²), at the exported frequencies.
TEST(MainWindow, ExportsTheCurrentViewAndItsData) {
  TempFolder dir("export");
  gui::MainWindow w;
  ASSERT_TRUE(w.open_model(write_first_order(dir, "lowpass", 1)));
  const QString png = dir.file("bode.png");
  ASSERT_TRUE(w.export_current_view(png, {640, 480, 100}));
  const QImage image(png);
  EXPECT_EQ(image.size(), QSize(640, 480));
  int dark = 0;
  for (int y = 0; y < image.height(); y += 2)
    for (int x = 0; x < image.width(); x += 2) dark += qGray(image.pixel(x, y)) < 128;
  EXPECT_GT(dark, 200);  // axes, labels and curves drawn
  const QString csv = dir.file("bode.csv");
  ASSERT_TRUE(w.export_view_data(csv)) << w.log_text().toStdString();
  io::ReadOptions no_time;  // the first column is the frequency, not a time
  no_time.rate_hz = 1.0;
  no_time.time_column = "";
  const io::TimeSeries data = io::read_csv(csv.toStdString(), no_time);
  ASSERT_EQ(data.names.size(), 3u);
  for (Eigen::Index k = 0; k < data.samples(); k += 97) {
    const double w_rad = 2 * M_PI * data.values(k, 0);
    EXPECT_NEAR(data.values(k, 1), -10 * std::log10(1 + w_rad * w_rad), 1e-9);
  }
  EXPECT_FALSE(w.export_current_view(dir.file("bode.gif")));
  EXPECT_TRUE(w.log_text().contains(".gif"));
  EXPECT_EQ(w.export_all_views(dir.file(""), "svg"), 1);
}

TEST(JobsPanel, DurationsReadAsAPersonWouldSayThem) {
  EXPECT_EQ(gui::duration_text(12.4), "12 s");
  EXPECT_EQ(gui::duration_text(65), "1 min 05 s");
  EXPECT_EQ(gui::duration_text(3720), "1 h 02 min");
}

namespace {
std::string shared_data(const std::string& name) { return std::string(AMBSTUDIO_SHARED_DATA) + "/" + name; }
}  // namespace

// Real measured data (Silverbox, ../shared/data/README.md: V1 input, V2 output, fs = 1e7/2^14 Hz, no time
// column). Second path: the engine's CSV reader with the same rate gives the same numbers.
TEST(DataImportDialog, ImportsSilverboxWithTheRolesAndRateChosen) {
  const std::string path = shared_data("silverbox/SNLS80mV.csv");
  if (!fs::exists(path)) GTEST_SKIP() << "no ../shared/data (see tests/CMakeLists.txt)";
  gui::DataImportDialog dialog(QString::fromStdString(path));
  EXPECT_EQ(dialog.preview()->columnCount(), 2);
  EXPECT_EQ(dialog.role(0), gui::DataImportDialog::Role::Input);   // the first guess
  EXPECT_EQ(dialog.role(1), gui::DataImportDialog::Role::Output);
  EXPECT_TRUE(dialog.rate_box()->isEnabled());  // no time column
  dialog.rate_box()->setValue(1e7 / 16384);
  ASSERT_TRUE(dialog.ok_button()->isEnabled()) << dialog.problems_text().toStdString();
  gui::MainWindow w;
  const int id = w.add_data_set(QString::fromStdString(path), dialog.data_set(), dialog.inputs(), dialog.outputs());
  const gui::ProjectEntry* e = w.project()->entry(id);
  io::ReadOptions options;
  options.rate_hz = 1e7 / 16384;
  const io::TimeSeries reference = io::read_csv(path, options);
  EXPECT_EQ(e->record->samples(), 131072);
  EXPECT_TRUE(e->record->values == reference.values);
  EXPECT_DOUBLE_EQ(e->record->sample_rate_hz, 610.3515625);
  EXPECT_EQ(e->inputs, std::vector<std::string>{"V1"});
  EXPECT_EQ(e->outputs, std::vector<std::string>{"V2"});
  dialog.set_role(1, gui::DataImportDialog::Role::Ignore);  // no output left
  EXPECT_FALSE(dialog.ok_button()->isEnabled());
  EXPECT_TRUE(dialog.problems_text().contains("output"));
}

// The maglev rig's time column is not uniformly sampled (README: steps of 20.6 ± 10 ms): choosing it as the
// time keeps OK disabled and says why.
TEST(DataImportDialog, RefusesANonUniformTimeColumnWithTheReason) {
  const std::string path = shared_data("maglev_upc/Classic_PID.mat");
  if (!fs::exists(path)) GTEST_SKIP() << "no ../shared/data (see tests/CMakeLists.txt)";
  gui::DataImportDialog dialog(QString::fromStdString(path));
  ASSERT_GE(dialog.preview()->columnCount(), 2);
  dialog.set_role(0, gui::DataImportDialog::Role::Time);
  dialog.set_role(1, gui::DataImportDialog::Role::Output);
  EXPECT_FALSE(dialog.rate_box()->isEnabled());
  EXPECT_FALSE(dialog.ok_button()->isEnabled());
  EXPECT_TRUE(dialog.problems_text().contains("uniform")) << dialog.problems_text().toStdString();
}

// While a run goes on its position traces grow in a live view, which the result's view replaces at the end.
TEST(MainWindow, StreamsTheTracesOfARunningSimulationIntoALiveView) {
  gui::MainWindow w;
  amb::SimulationRequest r;
  r.duration_s = 2;
  r.excitation = "sweep:amplitude=10e-6,f0=5,f1=50";
  const int job = w.run_simulation(r);
  auto* live = qobject_cast<gui::LiveTraceView*>(w.workspace()->current_view());
  ASSERT_NE(live, nullptr);
  process_events_until([&] { return live->points() > 0 || w.jobs()->running() == 0; }, 60000);
  EXPECT_GT(live->points(), 0u);
  EXPECT_EQ(w.jobs()->running(), 1) << "the run ended before any trace arrived";
  process_events_until([&] { return w.jobs()->running() == 0; }, 120000);
  EXPECT_TRUE(w.jobs_panel()->state_text(job).startsWith("finished"));
  ASSERT_EQ(w.workspace()->view_count(), 1);
  EXPECT_NE(qobject_cast<gui::SimulationView*>(w.workspace()->current_view()), nullptr);
}

// Reference: the record itself. The traced pieces, joined, are every k-th row of the traced columns, k the
// smallest keeping at most the given rate, and they arrive every 10 ms of simulated time.
TEST(StreamingSink, DeliversEveryKthRowOfTheTracedColumnsInPieces) {
  io::TimeSeries layout = io::layout_of({"a", "y", "b", "x"}, {"", "m", "", "m"}, 10000);
  std::vector<gui::TraceChunk> chunks;
  gui::StreamingSink sink({"x", "y", "missing"}, [&](gui::TraceChunk c) { chunks.push_back(std::move(c)); }, 2500);
  sink.begin(layout);
  EXPECT_EQ(sink.traced(), (std::vector<std::string>{"x", "y"}));
  for (int k = 0; k < 1005; ++k) {
    const double row[4] = {double(k), 1e-6 * k, -1.0 * k, 2e-6 * k};
    sink.write(row);
  }
  sink.end();
  const io::TimeSeries record = sink.take_record();
  ASSERT_EQ(record.samples(), 1005);
  EXPECT_EQ(chunks.size(), 11u);  // ten of 100 rows, then the last 5
  std::vector<double> t, x, y;
  for (const auto& c : chunks) {
    t.insert(t.end(), c.t.begin(), c.t.end());
    x.insert(x.end(), c.values[0].begin(), c.values[0].end());
    y.insert(y.end(), c.values[1].begin(), c.values[1].end());
  }
  ASSERT_EQ(t.size(), 252u);  // rows 0, 4, 8, …, 1004
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_DOUBLE_EQ(t[i], 4.0 * double(i) / 10000);
    EXPECT_EQ(x[i], record.values(Eigen::Index(4 * i), 3));
    EXPECT_EQ(y[i], record.values(Eigen::Index(4 * i), 1));
  }
}

// The force surface of a project system follows its parameter edits. Reference for the numbers: the
// linearisation F ≈ k_i·i + k_s·y of the surface's own report, which the CSV's points near the centre obey.
TEST(MainWindow, OpensASystemsForceSurfaceThatFollowsItsEdits) {
  TempFolder dir("force");
  gui::MainWindow w;
  int sensed = 0;
  for (int id : w.project()->ids(gui::EntryKind::System))
    if (w.project()->entry(id)->source == "sensed") sensed = id;
  ASSERT_NE(sensed, 0);
  ASSERT_TRUE(w.open_force_surface(sensed));
  auto* view = qobject_cast<gui::ForceSurfaceResult*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  const double ki = view->view()->surface().current_stiffness;
  const QString csv = dir.file("force.csv");
  ASSERT_TRUE(w.export_view_data(csv));
  io::ReadOptions no_time;
  no_time.rate_hz = 1.0;
  no_time.time_column = "";
  const io::TimeSeries grid = io::read_csv(csv.toStdString(), no_time);
  ASSERT_EQ(grid.samples(), 41 * 41);
  const Eigen::Index centre = 20 * 41 + 20, next = centre + 1;  // y = 0; i = 0 and one current step up
  EXPECT_NEAR(grid.values(centre, 2), 0.0, 1e-6);
  EXPECT_NEAR(grid.values(next, 2) / grid.values(next, 1), ki, 0.01 * ki);
  EXPECT_TRUE(w.export_current_view(dir.file("force.png"), {400, 300, 100}));
  EXPECT_EQ(QImage(dir.file("force.png")).size(), QSize(400, 300));
  // A larger bias current stiffens the bearing: the view is recomputed with the edit.
  w.project()->set_overrides(sensed, {{"bias_current", "4"}});
  view = qobject_cast<gui::ForceSurfaceResult*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_GT(view->view()->surface().current_stiffness, 1.1 * ki);
  EXPECT_EQ(w.workspace()->view_count(), 1);
}

// A simulation's record becomes a data set without a copy: its bytes are held once, and they are freed only
// when neither entry needs them any more.
TEST(MainWindow, ASimulationRecordBecomesADataSetSharingItsSamples) {
  gui::MainWindow w;
  const int run = simulate(w, short_run());
  ASSERT_NE(run, 0);
  const std::size_t bytes = w.project()->held_bytes();
  const int data = w.data_set_from_simulation(run);
  ASSERT_NE(data, 0);
  const gui::ProjectEntry* e = w.project()->entry(data);
  EXPECT_EQ(e->record.get(), w.project()->entry(run)->record.get());
  EXPECT_EQ(e->inputs, (std::vector<std::string>{"ref_x", "ref_y", "u_x", "u_y"}));
  EXPECT_EQ(e->outputs, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(w.project()->held_bytes(), bytes);
  w.delete_entry(run);
  EXPECT_EQ(w.project()->held_bytes(), bytes);
  w.delete_entry(data);
  EXPECT_EQ(w.project()->held_bytes(), 0u);
  EXPECT_EQ(w.data_set_from_simulation(run), 0);  // gone
}

// As a user types into the table (the newcomer's report: an edit typed there was shown but never applied).
TEST(SystemEditor, AValueTypedIntoTheTableIsAppliedAndUndoable) {
  gui::MainWindow w;
  const int system = w.project()->ids(gui::EntryKind::System).front();
  w.open_entry(system);
  auto* editor = qobject_cast<gui::SystemEditor*>(w.properties_widget());
  ASSERT_NE(editor, nullptr);
  QTableWidget* table = editor->table();
  int ki_row = -1, gravity_row = -1;
  for (int r = 0; r < table->rowCount(); ++r) {
    if (table->item(r, 0)->text().startsWith("Ki ")) ki_row = r;
    if (table->item(r, 0)->text() == "Gravity") gravity_row = r;
  }
  ASSERT_GE(ki_row, 0);
  ASSERT_GE(gravity_row, 0);
  EXPECT_TRUE(table->item(ki_row, 0)->text().contains("[A/(m s)]"));  // the unit beside the name
  ASSERT_NE(table->item(ki_row, 1)->text(), "123456");
  table->item(ki_row, 1)->setText("123456");
  ASSERT_EQ(w.project()->entry(system)->overrides.count("ki"), 1u) << editor->problem_text().toStdString();
  EXPECT_EQ(w.project()->entry(system)->overrides.at("ki"), "123456");
  EXPECT_EQ(w.undo_stack()->count(), 1);
  table->item(gravity_row, 1)->setCheckState(table->item(gravity_row, 1)->checkState() == Qt::Checked ? Qt::Unchecked : Qt::Checked);
  EXPECT_EQ(w.undo_stack()->count(), 2);
  table->item(ki_row, 1)->setText("123456.0");  // the same value again: no step
  EXPECT_EQ(w.undo_stack()->count(), 2);
  // Shown again after another entry was selected, it has the edit.
  w.open_entry(w.project()->ids(gui::EntryKind::System).back());
  w.open_entry(system);
  editor = qobject_cast<gui::SystemEditor*>(w.properties_widget());
  EXPECT_EQ(editor->value_text("ki"), "123456");
  w.undo_stack()->undo();
  w.undo_stack()->undo();
  EXPECT_TRUE(w.project()->entry(system)->overrides.empty());
}

TEST(MainWindow, RenamingIsUndoable) {
  TempFolder dir("rename");
  gui::MainWindow w;
  ASSERT_TRUE(w.open_model(write_first_order(dir, "plant", 1)));
  const int id = w.project()->ids(gui::EntryKind::Model)[0];
  w.rename_entry(id, "amplifier model");
  EXPECT_EQ(w.project()->entry(id)->name, "amplifier model");
  EXPECT_EQ(w.workspace()->current_view()->parentWidget()->windowTitle(), "amplifier model");
  w.undo_stack()->undo();
  EXPECT_EQ(w.project()->entry(id)->name, "plant");
  w.undo_stack()->redo();
  EXPECT_EQ(w.project()->entry(id)->name, "amplifier model");
}

// The newcomer's report: tiling seven views made the window 1400×3044 px.
TEST(MainWindow, TilingManyViewsKeepsTheWindowOnTheScreen) {
  TempFolder dir("tile");
  gui::MainWindow w;
  w.show();
  for (int k = 1; k <= 7; ++k) ASSERT_TRUE(w.open_model(write_first_order(dir, "m" + std::to_string(k), k)));
  w.workspace()->set_tabbed(false);
  QCoreApplication::processEvents();
  const QRect available = w.screen()->availableGeometry();
  EXPECT_LE(w.frameGeometry().height(), available.height());
  EXPECT_LE(w.minimumSizeHint().height(), available.height());
  w.workspace()->set_tabbed(true);
  QCoreApplication::processEvents();
  EXPECT_LE(w.frameGeometry().height(), available.height());
}

TEST(MainWindow, ThePropertiesFollowTheViewInFront) {
  TempFolder dir("front");
  gui::MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_model(write_first_order(dir, "a", 1)));
  ASSERT_TRUE(w.open_model(write_first_order(dir, "b", 2)));
  const auto models = w.project()->ids(gui::EntryKind::Model);
  EXPECT_EQ(w.properties_entry(), models[1]);
  w.workspace()->activatePreviousSubWindow();
  EXPECT_EQ(w.workspace()->current_key(), gui::view_key(models[0]));
  EXPECT_EQ(w.properties_entry(), models[0]);
}

TEST(FagraphPanel, ChecksTheAmplitudesAsTheyAreTypedAndScalesThemToSi) {
  gui::ProjectModel project;
  gui::FagraphPanel panel(&project);
  EXPECT_FALSE(panel.run_button()->isEnabled());  // no system in the project yet
  EXPECT_TRUE(panel.problems_text().contains("system"));
  gui::ProjectEntry sensed;
  sensed.kind = gui::EntryKind::System;
  sensed.name = sensed.source = "sensed";
  project.add(sensed);
  EXPECT_TRUE(panel.run_button()->isEnabled()) << panel.problems_text().toStdString();
  panel.amplitudes_edit()->setText("20, abc");
  EXPECT_FALSE(panel.run_button()->isEnabled());
  EXPECT_TRUE(panel.problems_text().contains("item 2")) << panel.problems_text().toStdString();
  panel.amplitudes_edit()->setText("20, 20");
  EXPECT_TRUE(panel.problems_text().contains("repeats")) << panel.problems_text().toStdString();
  panel.amplitudes_edit()->setText("20, 50");
  EXPECT_EQ(panel.options().amplitudes, (std::vector<double>{20e-6, 50e-6}));  // µm at the reference
  EXPECT_EQ(panel.options().detection.zeta_m, 2e-8);                            // section 3.2.3's value
  panel.zeta_edit()->setText("-1e-8");
  EXPECT_FALSE(panel.run_button()->isEnabled());
  EXPECT_TRUE(panel.problems_text().startsWith("\u03b6")) << panel.problems_text().toStdString();
  panel.zeta_edit()->setText("5e-8");
  EXPECT_EQ(panel.options().detection.zeta_m, 5e-8);
  panel.point_box()->setCurrentIndex(1);
  EXPECT_EQ(panel.options().amplitudes, (std::vector<double>{20e-3, 50e-3}));  // mA at the controller output
  EXPECT_EQ(panel.options().point, amb::InjectionPoint::ControllerOutput);
}

// The GUI's graph is the engine's (second path: fagraph::compute_graph with the same options), delivered
// row by row into a live view, then kept as a project entry that saves, reopens and designs an excitation.
TEST(MainWindow, ComputesAFrequencyAmplitudeGraphAsAJob) {
  TempFolder dir("fagraph");
  gui::MainWindow w;
  int sensed = 0;
  for (int id : w.project()->ids(gui::EntryKind::System))
    if (w.project()->entry(id)->source == "sensed") sensed = id;
  fagraph::GraphOptions o;
  o.amplitudes = {20e-6, 100e-6};
  o.sweep.f_max_hz = 120;
  const int job = w.run_fagraph(sensed, o);
  ASSERT_NE(job, 0);
  auto* live = qobject_cast<gui::GraphView*>(w.workspace()->current_view());
  ASSERT_NE(live, nullptr);
  process_events_until([&] { return w.jobs()->running() == 0; }, 120000);
  ASSERT_TRUE(w.jobs_panel()->state_text(job).startsWith("finished")) << w.jobs_panel()->state_text(job).toStdString();
  const auto graphs = w.project()->ids(gui::EntryKind::Graph);
  ASSERT_EQ(graphs.size(), 1u);
  EXPECT_TRUE(w.project()->ids(gui::EntryKind::Simulation).empty());  // Results holds both kinds apart
  auto* view = qobject_cast<gui::GraphView*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(view->table()->rowCount(), 2);

  jobs::ThreadPool pool(1);
  const fagraph::FrequencyAmplitudeGraph direct = fagraph::compute_graph(amb::load_system("sensed"), o, pool);
  const auto rows = fagraph::graph_rows_from_json(w.project()->entry(graphs[0])->summary, "graph").rows;
  ASSERT_EQ(rows.size(), direct.rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].f_ab_hz, direct.rows[k].f_ab_hz);
    EXPECT_EQ(rows[k].f_bc_hz, direct.rows[k].f_bc_hz);
    EXPECT_EQ(rows[k].f_d_hz, direct.rows[k].f_d_hz);
  }
  EXPECT_EQ(view->banner_text().startsWith("Consistent"), direct.consistency.consistent) << view->banner_text().toStdString();

  // A designed excitation is one the simulator accepts.
  const QString spec = view->design_excitation(20e-6);
  ASSERT_FALSE(spec.isEmpty()) << view->design_text().toStdString();
  amb::SimulationRequest r;
  r.excitation = spec.toStdString();
  EXPECT_TRUE(r.problems().empty()) << spec.toStdString();

  // Exported, the graph is the CLI's file: `figure fagraph --from` reads it.
  const QString graph_file = dir.file("graph.json");
  ASSERT_TRUE(w.export_entry(graphs[0], graph_file));
  EXPECT_EQ(fagraph::graph_rows_from_json(nlohmann::json::parse(io::read_text_file(graph_file.toStdString())), "file").rows.size(), 2u);
  EXPECT_FALSE(w.export_entry(sensed, dir.file("system.json")));  // a system has no file of its own here

  const QString project = dir.file("graph.ambproj");
  ASSERT_TRUE(w.save_project(project));
  gui::MainWindow again;
  ASSERT_TRUE(again.open_project(project)) << again.log_text().toStdString();
  const auto reopened = again.project()->ids(gui::EntryKind::Graph);
  ASSERT_EQ(reopened.size(), 1u);
  EXPECT_EQ(again.project()->entry(reopened[0])->summary, w.project()->entry(graphs[0])->summary);
  EXPECT_NE(qobject_cast<gui::GraphView*>(again.workspace()->view(gui::view_key(reopened[0]))), nullptr);
}

namespace {
// y from u through the discrete system with poles 0.9 ± 0.2j (Ts = 1 ms), u seeded white noise, plus output
// noise of standard deviation `noise` (1 % of y by default): a data set whose true model is known.
io::TimeSeries known_system_record(double noise = 0.01) {
  const lti::StateSpace sys((Eigen::Matrix2d() << 1.8, -0.85, 1.0, 0.0).finished(), Eigen::Vector2d(1.0, 0.0),
                            Eigen::RowVector2d(0.5, 0.3), Eigen::MatrixXd::Zero(1, 1), 1e-3);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd u(4000, 1);
  for (Eigen::Index k = 0; k < u.rows(); ++k) u(k, 0) = n(rng);
  Eigen::MatrixXd y = lti::lsim(sys, u).y;
  for (Eigen::Index k = 0; k < y.rows(); ++k) y(k, 0) += noise * n(rng);  // measurement noise: a well-posed fit
  io::TimeSeries ts = io::layout_of({"u", "y"}, {"V", "V"}, 1000);
  ts.values.resize(u.rows(), 2);
  ts.values << u, y;
  return ts;
}
}  // namespace

// Reference: the data's own system (poles 0.9 ± 0.2j), and the engine called directly with the same data
// and split (second path): the GUI's job gives the same fit.
TEST(MainWindow, IdentifiesAModelFromADataSetAsAJob) {
  gui::MainWindow w;
  const io::TimeSeries record = known_system_record();
  const int data = w.add_data_set("known.csv", record, {"u"}, {"y"});
  gui::IdentifyPanel* panel = w.identify_panel();
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(data));
  EXPECT_EQ(panel->inputs_edit()->text(), "u");  // the data set's roles
  panel->outputs_edit()->setText("z");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().contains("\u201cz\u201d")) << panel->problems_text().toStdString();
  panel->outputs_edit()->setText("y");
  panel->order_box()->setValue(2);
  ASSERT_TRUE(panel->run_button()->isEnabled());
  const gui::IdentificationTask task = panel->task();
  const int job = w.run_identification(task);
  process_events_until([&] { return w.jobs()->running() == 0; }, 60000);
  ASSERT_TRUE(w.jobs_panel()->state_text(job).startsWith("finished")) << w.jobs_panel()->state_text(job).toStdString();
  const auto models = w.project()->ids(gui::EntryKind::Model);
  ASSERT_EQ(models.size(), 1u);
  const gui::ProjectEntry* m = w.project()->entry(models[0]);
  auto poles = lti::poles(*m->model);
  ASSERT_EQ(poles.size(), 2u);
  std::sort(poles.begin(), poles.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
  EXPECT_NEAR(std::abs(poles[0] - std::complex<double>(0.9, -0.2)), 0.0, 2e-3);
  EXPECT_NEAR(std::abs(poles[1] - std::complex<double>(0.9, 0.2)), 0.0, 2e-3);
  EXPECT_EQ(m->model->meta.at("method"), "n4sid");
  auto* view = qobject_cast<gui::IdentificationView*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(view->fit_table()->rowCount(), 1);
  EXPECT_EQ(view->tabs()->count(), 5);  // fit, singular values, compare, residuals, Bode

  ident::IdentificationData all;
  all.u = record.columns({"u"});
  all.y = record.columns({"y"});
  all.Ts = 1e-3;
  const ident::DataSplit split = ident::split_by_fraction(all.samples(), task.estimation_fraction);
  const ident::IdentificationResult direct = ident::identify(all.slice(split.estimation.begin, split.estimation.end),
                                                             all.slice(split.validation.begin, split.validation.end), task.request);
  EXPECT_NEAR(m->identification->result.validation.fit_percent(0), direct.validation.fit_percent(0), 1e-6);
  EXPECT_GT(direct.validation.fit_percent(0), 95.0);  // the noise alone limits the fit

  // The view's diagnostics are the ones `identify --diagnostics` writes for the same run (ident::diagnose of
  // the direct run), and its .json export is that file.
  const ident::IdentificationDiagnostics& shown = m->identification->diagnostics;
  const ident::IdentificationDiagnostics cli =
      ident::identification_diagnostics(direct, all.slice(split.validation.begin, split.validation.end), double(split.validation.begin) * all.Ts);
  EXPECT_DOUBLE_EQ(shown.time(0), cli.time(0));
  EXPECT_NEAR(shown.autocorrelation[0](1), cli.autocorrelation[0](1), 1e-9);
  EXPECT_EQ(shown.white, cli.white);
  EXPECT_EQ(shown.output_units, std::vector<std::string>{record.unit("y")});
  view->tabs()->setCurrentIndex(3);
  EXPECT_EQ(view->figure_plots().size(), 2u);  // autocorrelation and cross-correlation
  TempFolder dir("ident_diagnostics");
  const std::string exported = dir.file("d.json").toStdString();
  view->export_data(exported);
  EXPECT_EQ(ident::read_diagnostics(exported).fit_percent, shown.fit_percent);
}


// Auto order on noise-free data in a job (a worker thread). Reference: the data's own order, 2. Noise-free data
// read from a CSV written elsewhere once gave order 1 here: the minimum-norm solve of the rank-deficient
// oblique projection (Eigen 3.4.0's CompleteOrthogonalDecomposition) read uninitialised memory, which valgrind
// showed and which is gone with the SVD solve (engine/ident/subspace.cpp). These data did not show it.
TEST(MainWindow, AutoOrderOnNoiseFreeDataInAJobFindsTheTrueOrder) {
  gui::MainWindow w;
  const int data = w.add_data_set("exact.csv", known_system_record(0.0), {"u"}, {"y"});
  gui::IdentificationTask task;
  task.data_id = data;
  task.inputs = {"u"};
  task.outputs = {"y"};
  const int job = w.run_identification(task);
  process_events_until([&] { return w.jobs()->running() == 0; }, 60000);
  ASSERT_TRUE(w.jobs_panel()->state_text(job).startsWith("finished")) << w.jobs_panel()->state_text(job).toStdString();
  const gui::ProjectEntry* m = w.project()->entry(w.project()->ids(gui::EntryKind::Model).at(0));
  EXPECT_EQ(m->identification->result.order, 2);
  EXPECT_TRUE(m->identification->result.stable);
  EXPECT_GT(m->identification->result.validation.fit_percent(0), 99.99);
}

// A measured response stays when the channel changes, lies under the models, and is not in the models' CSV
// (it has a grid of its own). Reference: the curves counted, and the CSV's columns.
TEST(BodeView, KeepsAMeasuredResponseAcrossChannelsAndExportsTheModelsOnly) {
  TempFolder dir("bode_etfe");
  const lti::StateSpace mimo(Eigen::MatrixXd::Identity(2, 2) * -1.0, Eigen::MatrixXd::Identity(2, 2),
                             Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 2));
  gui::BodeView view({{"plant", std::make_shared<lti::StateSpace>(mimo)}});
  view.add_response("ETFE", {0.1, 1.0, 10.0}, {{1.0, 0.0}, {0.5, -0.5}, {0.01, -0.1}});
  EXPECT_EQ(view.plot()->curve_count(), 1 + 4);
  view.channel_box()->setCurrentIndex(1);
  EXPECT_EQ(view.plot()->curve_count(), 1 + 1);
  ASSERT_NO_THROW(view.export_data(dir.file("bode.csv").toStdString()));
  io::ReadOptions no_time;
  no_time.rate_hz = 1.0;
  no_time.time_column = "";
  EXPECT_EQ(io::read_csv(dir.file("bode.csv").toStdString(), no_time).names.size(), 3u);  // f, dB, degrees
}
