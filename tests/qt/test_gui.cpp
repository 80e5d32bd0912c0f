// GUI pieces: the model properties, the job runner (jobs run without blocking the event loop, each with its
// own cancel) and the simulation dialog. The main window's tests are in test_main_window.cpp.
#include <gtest/gtest.h>

#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include <QCheckBox>
#include <QPushButton>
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
#include "qt/qt_test_support.hpp"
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
using qt_tests::process_events_until;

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
  bool done = false, delivered = false;
  QString message;
  QObject::connect(&runner, &gui::JobRunner::progress, [&](int, double, const QString&) { ++progress_calls; });
  QObject::connect(&runner, &gui::JobRunner::finished, [&](int, const QString& m) { done = true, message = m; });
  QTimer timer;
  QObject::connect(&timer, &QTimer::timeout, [&] { ++ticks; });
  timer.start(10);
  const int id = runner.start("sleepy", [&delivered](const jobs::ProgressCallback& progress, const jobs::CancellationToken& cancel) {
    for (int i = 0; i < 10; ++i) {
      cancel.throw_if_cancelled();
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      progress((i + 1) / 10.0, "step");
    }
    return gui::JobRunner::Completion{"ok", [&delivered] { delivered = true; }};
  });
  EXPECT_EQ(id, 1);
  EXPECT_EQ(runner.running(), 1);
  process_events_until([&] { return done; }, 10000);
  ASSERT_TRUE(done);
  EXPECT_TRUE(delivered);  // on the GUI thread, before `finished`
  EXPECT_EQ(message, "ok");
  EXPECT_EQ(progress_calls, 10);
  EXPECT_GE(ticks, 10);  // the GUI thread handled timer events during the 300 ms job
  EXPECT_EQ(runner.running(), 0);
}

// Two jobs at once: cancelling one leaves the other running to its end, and each reports its own outcome.
TEST(JobRunner, EachJobIsCancelledAloneAndFailuresAreReported) {
  gui::JobRunner runner(2);
  std::map<int, QString> outcome;
  QObject::connect(&runner, &gui::JobRunner::finished, [&](int id, const QString& m) { outcome[id] = "finished " + m; });
  QObject::connect(&runner, &gui::JobRunner::cancelled, [&](int id) { outcome[id] = "cancelled"; });
  QObject::connect(&runner, &gui::JobRunner::failed, [&](int id, const QString& e) { outcome[id] = "failed " + e; });
  auto slow = [](const jobs::ProgressCallback&, const jobs::CancellationToken& cancel) {
    for (int i = 0; i < 40; ++i) cancel.throw_if_cancelled(), std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return gui::JobRunner::Completion{"done", {}};
  };
  const int a = runner.start("a", slow), b = runner.start("b", slow);
  runner.cancel(a);
  process_events_until([&] { return outcome.size() == 2; }, 10000);
  EXPECT_EQ(outcome[a], "cancelled");
  EXPECT_EQ(outcome[b], "finished done");
  const int c = runner.start("failing", [](const jobs::ProgressCallback&, const jobs::CancellationToken&) -> gui::JobRunner::Completion {
    throw std::runtime_error("boom");
  });
  process_events_until([&] { return outcome.count(c) > 0; }, 10000);
  EXPECT_EQ(outcome[c], "failed boom");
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

// A bad value keeps OK disabled, says what is wrong in plain words and marks the field, as the user types
// (here: revalidate(), which the dialog runs 250 ms after the last change).
TEST(SimulationDialog, ABadValueKeepsOkDisabledWithTheFieldNamed) {
  gui::SimulationDialog dialog;
  EXPECT_TRUE(dialog.ok_button()->isEnabled());
  EXPECT_TRUE(dialog.marked_fields().empty());
  dialog.other_keys_edit()->setText("mass=-2");
  dialog.revalidate();
  EXPECT_FALSE(dialog.ok_button()->isEnabled());
  EXPECT_TRUE(dialog.problems_text().contains("'mass'")) << dialog.problems_text().toStdString();
  EXPECT_EQ(dialog.marked_fields(), std::vector<QWidget*>{dialog.other_keys_edit()});
  dialog.other_keys_edit()->setText("mass");  // no '=': said in the dialog's words, not the CLI's
  dialog.revalidate();
  EXPECT_TRUE(dialog.problems_text().startsWith("Other keys:")) << dialog.problems_text().toStdString();
  EXPECT_FALSE(dialog.problems_text().contains("--set"));
  dialog.other_keys_edit()->clear();
  dialog.excitation_edit()->setText("sweep:amplitude=abc");
  dialog.revalidate();
  EXPECT_FALSE(dialog.ok_button()->isEnabled());
  EXPECT_EQ(dialog.marked_fields(), std::vector<QWidget*>{dialog.excitation_edit()});
  dialog.excitation_edit()->clear();
  dialog.revalidate();
  EXPECT_TRUE(dialog.ok_button()->isEnabled());
  EXPECT_TRUE(dialog.marked_fields().empty());
}

TEST(SimulationDialog, RemembersItsSettingsPerSystem) {
  {
    gui::SimulationDialog dialog;
    dialog.system_box()->setCurrentText("sensed");
    dialog.duration_box()->setValue(0.5);
    dialog.excitation_edit()->setText("step:amplitude=1e-5");
    dialog.accept();
    ASSERT_EQ(dialog.result(), QDialog::Accepted) << dialog.problems_text().toStdString();
  }
  gui::SimulationDialog again;
  again.system_box()->setCurrentText("self_sensing");
  EXPECT_DOUBLE_EQ(again.duration_box()->value(), 0.2);  // nothing remembered for this one
  again.system_box()->setCurrentText("sensed");
  EXPECT_DOUBLE_EQ(again.duration_box()->value(), 0.5);
  EXPECT_EQ(again.excitation_edit()->text(), "step:amplitude=1e-5");
}

// Reference: a square wave of amplitude A has its fundamental at amplitude 4A/π (Fourier series). The preview
// covers 0.2 s at 10 kHz, 10 whole periods of 50 Hz, so the line falls on one DFT bin.
TEST(SimulationDialog, PreviewsTheExcitationsWaveformAndSpectrum) {
  gui::SimulationDialog dialog;
  dialog.duration_box()->setValue(0.2);
  dialog.rate_box()->setValue(10000);
  dialog.excitation_edit()->setText("rectangular:amplitude=2e-5,frequency=50");
  dialog.revalidate();
  const auto curves = dialog.spectrum_plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
  ASSERT_EQ(curves.size(), 1);
  const auto* spectrum = static_cast<const QwtPlotCurve*>(curves[0]);
  ASSERT_EQ(spectrum->dataSize(), 1000u);  // bins 1 … N/2 of N = 2000
  QPointF peak(0, 0);
  for (size_t k = 0; k < spectrum->dataSize(); ++k)
    if (spectrum->sample(int(k)).y() > peak.y()) peak = spectrum->sample(int(k));
  EXPECT_DOUBLE_EQ(peak.x(), 50.0);
  EXPECT_NEAR(peak.y(), 1e6 * 4 * 2e-5 / M_PI, 0.01 * 1e6 * 4 * 2e-5 / M_PI);  // shown in µm (point 1)
  const auto wave = dialog.waveform_plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
  ASSERT_EQ(wave.size(), 1);
  EXPECT_EQ(static_cast<const QwtPlotCurve*>(wave[0])->dataSize(), 2000u);
  dialog.excitation_edit()->clear();
  dialog.revalidate();
  EXPECT_TRUE(dialog.spectrum_plot()->itemList(QwtPlotItem::Rtti_PlotCurve).isEmpty());
}

// Every preset is an excitation the bundled systems accept as it stands (the request's own checks).
TEST(SimulationDialog, EveryExcitationPresetRunsOnBothBundledSystems) {
  gui::SimulationDialog dialog;
  ASSERT_GE(dialog.preset_box()->count(), 5);
  for (const char* system : {"sensed", "self_sensing"}) {
    dialog.system_box()->setCurrentText(system);
    for (int k = 1; k < dialog.preset_box()->count(); ++k) {
      const QString spec = dialog.preset_box()->itemData(k).toString();
      dialog.excitation_edit()->setText(spec);
      dialog.revalidate();
      EXPECT_TRUE(dialog.ok_button()->isEnabled()) << system << " " << spec.toStdString() << ": "
                                                   << dialog.problems_text().toStdString();
    }
  }
}
