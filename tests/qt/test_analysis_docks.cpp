// The robustness docks (issue 13): μ, uncertainty weights and Monte Carlo run as jobs from their docks and
// give the engine's numbers when it is called directly; their results are Analysis entries whose views
// follow re-fits and which save and reopen with the project; bad input disables Run with a named problem.
#include <gtest/gtest.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_intervalcurve.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <algorithm>
#include <filesystem>
#include <unistd.h>

#include "app/gui/analysis_tasks.hpp"
#include "app/gui/analysis_views.hpp"
#include "app/gui/identify_amb_panel.hpp"
#include "pipeline/augmented_sweep.hpp"
#include "pipeline/dynamic_uncertainty.hpp"
#include "pipeline/position_information.hpp"
#include "app/gui/jobs_panel.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/montecarlo_panel.hpp"
#include "app/gui/mu_panel.hpp"
#include "app/gui/weights_panel.hpp"
#include "app/gui/workspace.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"
#include "mu/appendix_c.hpp"
#include "mu/exact_margin.hpp"
#include "mu/mu_sweep.hpp"
#include "pipeline/controller_uncertainty.hpp"
#include "pipeline/subsystem_identification.hpp"
#include "qt/qt_test_support.hpp"
#include "stats/binomial_interval.hpp"
#include "uncertainty/weight_fit.hpp"
#include "validate/monte_carlo.hpp"
#include "validate/monte_carlo_json.hpp"
#include "widgets/mu_plot.hpp"
#include "widgets/running_estimate_plot.hpp"

using namespace ambstudio;
using qt_tests::process_events_until;
namespace fs = std::filesystem;

namespace {

const std::string kExamples = std::string(AMBSTUDIO_SOURCE_DIR) + "/resources/examples/";

struct Folder {
  fs::path path;
  explicit Folder(const std::string& name) : path(fs::temp_directory_path() / ("ambstudio_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
  QString file(const std::string& name) const { return QString::fromStdString((path / name).string()); }
};

// Waits for every job, then returns the Analysis entries.
std::vector<int> analyses_after_jobs(gui::MainWindow& w, int timeout_ms = 120000) {
  process_events_until([&] { return w.jobs()->running() == 0; }, timeout_ms);
  QCoreApplication::processEvents();
  return w.project()->ids(gui::EntryKind::Analysis);
}

// The appendix C loop with K = 2 + δ (resources/examples/appendix_c_gain_uncertainty.json) in the Monte Carlo
// dock, ready to run `trials` trials with `seed`.
void set_up_appendix_c_study(gui::MainWindow& w, int trials, int seed) {
  ASSERT_TRUE(w.open_model(QString::fromStdString(kExamples + "appendix_c_gain_uncertainty.json")));
  gui::MonteCarloPanel* panel = w.montecarlo_panel();
  panel->blocks_edit()->setText("r1");
  panel->trials_box()->setValue(trials);
  panel->seed_box()->setValue(seed);
  ASSERT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
}

// The same study run by the engine directly, on `trials` trials: trial i depends on (seed, i) alone, so its
// first n trials are those of any longer study with that seed.
validate::MonteCarloResult appendix_c_direct(std::int64_t trials, std::uint64_t seed) {
  validate::LtiStudy study;
  study.model = io::read_model(kExamples + "appendix_c_gain_uncertainty.json");
  study.blocks = mu::BlockStructure::parse("r1");
  validate::MonteCarloOptions o;
  o.trials = trials;
  o.seed = seed;
  jobs::ThreadPool pool(2);
  return validate::run_lti_monte_carlo(study, o, pool);
}

// Every point of the live plot is the estimate over the first n of `trials` (index order): its counts against
// the outcomes counted here, its interval against stats::clopper_pearson of those counts; n grows.
void expect_prefix_points(const std::vector<validate::ProbabilityEstimate>& points,
                          const std::vector<validate::Trial>& trials) {
  std::uint64_t previous = 0;
  for (const validate::ProbabilityEstimate& e : points) {
    ASSERT_GT(e.trials, previous);
    ASSERT_LE(e.trials, trials.size());
    previous = e.trials;
    const auto unstable =
        std::count_if(trials.begin(), trials.begin() + std::ptrdiff_t(e.trials),
                      [](const validate::Trial& t) { return validate::counts_as_unstable(t.outcome); });
    EXPECT_EQ(e.unstable, std::uint64_t(unstable)) << "n = " << e.trials;
    const stats::BinomialInterval ci = stats::clopper_pearson((long long)unstable, (long long)e.trials);
    EXPECT_EQ(e.ci95.lower, ci.lower) << "n = " << e.trials;
    EXPECT_EQ(e.ci95.upper, ci.upper) << "n = " << e.trials;
  }
}

// The curve and band as drawn end at `last`.
void expect_drawn_to(const widgets::RunningEstimatePlot& plot, const validate::ProbabilityEstimate& last) {
  const QwtPlotItemList curves = plot.plot()->itemList(QwtPlotItem::Rtti_PlotCurve);
  const QwtPlotItemList bands = plot.plot()->itemList(QwtPlotItem::Rtti_PlotIntervalCurve);
  ASSERT_EQ(curves.size(), 1);
  ASSERT_EQ(bands.size(), 1);
  const auto* curve = static_cast<const QwtPlotCurve*>(curves[0]);
  const auto* band = static_cast<const QwtPlotIntervalCurve*>(bands[0]);
  ASSERT_EQ(curve->dataSize(), plot.estimates().size());
  const QPointF end = curve->sample(int(curve->dataSize()) - 1);
  EXPECT_EQ(end.x(), double(last.trials));
  EXPECT_EQ(end.y(), last.p);
  const QwtIntervalSample interval = band->sample(int(band->dataSize()) - 1);
  EXPECT_EQ(interval.value, double(last.trials));
  EXPECT_EQ(interval.interval.minValue(), last.ci95.lower);
  EXPECT_EQ(interval.interval.maxValue(), last.ci95.upper);
}

}  // namespace

// Appendix C from the dock: μ's peak 1 and the exact margin 1 (K may vary ±100 % about 1.195), the numbers of
// mu_sweep and exact_real_margin called directly with the same grid.
TEST(MuPanel, RunsTheAppendixCStudyAsAJobWithTheEnginesNumbers) {
  gui::MainWindow w;
  gui::MuPanel* panel = w.mu_panel();
  EXPECT_EQ(panel->source_box()->currentText(), "Appendix C study");
  panel->grid_box()->setValue(200);
  ASSERT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->run_button()->click();
  const auto ids = analyses_after_jobs(w);
  ASSERT_EQ(ids.size(), 1u) << w.log_text().toStdString();
  const nlohmann::json& r = w.project()->entry(ids[0])->summary;
  EXPECT_EQ(r["format"], "ambstudio.mu/1");

  const mu::ParametricStudy study = mu::appendix_c_study();
  mu::MuSweepOptions o;
  o.points = 200;
  o.fmin_hz = 1e-4, o.fmax_hz = 0.5;
  const mu::MuSweep direct = mu::mu_sweep(study.M, study.blocks, o);
  const mu::ExactMargin exact = mu::exact_real_margin(study.M, study.blocks);
  EXPECT_EQ(r["mu_upper_peak"].get<double>(), direct.peak_upper);
  EXPECT_EQ(r["margin"].get<double>(), direct.margin);
  EXPECT_EQ(r["exact_margin"].get<double>(), exact.value);
  EXPECT_NEAR(direct.peak_upper, 1.0, 1e-3);
  EXPECT_NEAR(exact.value, 1.0, 1e-6);

  auto* view = qobject_cast<gui::MuView*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->text().contains("exact real-parameter margin")) << view->text().toStdString();
  EXPECT_TRUE(view->text().contains("K may vary")) << view->text().toStdString();
  EXPECT_EQ(view->figure_plots().size(), 1u);

  // Dithered by the reference's 5 %: the dock's dithered and real bounds are mu_sweep's with the same ε.
  panel->dither_box()->setValue(0.05);
  panel->run_button()->click();
  const auto both = analyses_after_jobs(w);
  ASSERT_EQ(both.size(), 2u) << w.log_text().toStdString();
  const nlohmann::json& d = w.project()->entry(both[1])->summary;
  o.lower.dither = 0.05;
  const mu::MuSweep dithered = mu::mu_sweep(study.M, study.blocks, o);
  EXPECT_EQ(d.value("dither", 0.0), 0.05);
  EXPECT_EQ(d.value("mu_dithered_lower_peak", 0.0), dithered.peak_dithered_lower);
  EXPECT_EQ(d.value("dithered_lower_peak_frequency_hz", 0.0), dithered.peak_dithered_lower_frequency_hz);
  EXPECT_EQ(d.value("mu_upper_peak", 0.0), dithered.peak_upper);
  EXPECT_EQ(d.value("mu_lower_peak", 0.0), dithered.peak_lower);
  // At DC M is real (−1): the dithered μ there is 1 + ε exactly (engine/mu/README.md), a floor for the peak.
  EXPECT_GE(dithered.peak_dithered_lower, 1.05 * (1 - 1e-9));
  auto* dithered_view = qobject_cast<gui::MuView*>(w.workspace()->current_view());
  ASSERT_NE(dithered_view, nullptr);
  EXPECT_TRUE(dithered_view->text().contains("Dithered by 0.05")) << dithered_view->text().toStdString();
}

// The model must read and the blocks must parse and fit it; each problem is named and Run is off.
TEST(MuPanel, BadInputDisablesRunWithANamedProblem) {
  gui::MainWindow w;
  gui::MuPanel* panel = w.mu_panel();
  panel->source_box()->setCurrentIndex(panel->source_box()->findText("Model file"));
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Model file")) << panel->problems_text().toStdString();
  panel->file_edit()->setText("/nonexistent/model.json");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Model file")) << panel->problems_text().toStdString();

  // The appendix C loop with its reference channel is 2 × 2: one real block does not fit it as an N11 system.
  ASSERT_TRUE(w.open_model(QString::fromStdString(kExamples + "appendix_c_gain_uncertainty.json")));
  panel->source_box()->setCurrentIndex(panel->source_box()->findText("appendix_c_gain_uncertainty"));
  panel->blocks_edit()->setText("r1");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Blocks")) << panel->problems_text().toStdString();
  panel->blocks_edit()->setText("r1,q2");
  EXPECT_TRUE(panel->problems_text().startsWith("Blocks")) << panel->problems_text().toStdString();
  panel->blocks_edit()->setText("c2");
  panel->dither_box()->setValue(0.05);  // dithering needs a real block
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Dither")) << panel->problems_text().toStdString();
  panel->blocks_edit()->setText("r2");
  EXPECT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->fmin_edit()->setText("abc");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Lowest frequency")) << panel->problems_text().toStdString();
}

// Both fitters on the example ETFE from the dock: the orders and bounds of fit_weight; a new tolerance re-fits
// the same entry live and its open view redraws.
TEST(WeightsPanel, FitsBothWeightsAsAJobAndReFitsWhenTheToleranceChanges) {
  gui::MainWindow w;
  gui::WeightsPanel* panel = w.weights_panel();
  const std::string etfe = kExamples + "additive_weight_etfe.csv";
  panel->etfe_edit()->setText(QString::fromStdString(etfe));
  EXPECT_EQ(panel->method_box()->currentText(), "both");
  ASSERT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->run_button()->click();
  const auto ids = analyses_after_jobs(w);
  ASSERT_EQ(ids.size(), 1u) << w.log_text().toStdString();

  const uncertainty::MagnitudeData data = uncertainty::read_magnitude_data(etfe);
  auto expect_fits = [&](const nlohmann::json& r, double tol_db) {
    ASSERT_EQ(r["fits"].size(), 2u);
    EXPECT_EQ(r["tol_db"].get<double>(), tol_db);
    uncertainty::WeightFitOptions o;
    o.tol_db = tol_db;
    int k = 0;
    for (const auto method : {uncertainty::WeightFitMethod::Thesis, uncertainty::WeightFitMethod::LowestOrder}) {
      o.method = method;
      const uncertainty::WeightFit fit = uncertainty::fit_weight(data, o);
      const nlohmann::json& f = r["fits"][k++];
      EXPECT_EQ(f["method"], uncertainty::to_string(method));
      EXPECT_EQ(f["order_num"].get<int>(), fit.order_num);
      EXPECT_EQ(f["order_den"].get<int>(), fit.order_den);
      EXPECT_EQ(f["max_over_db"].get<double>(), fit.deviation.max_over_db);
    }
  };
  expect_fits(w.project()->entry(ids[0])->summary, 3.0);
  auto* view = qobject_cast<gui::WeightsView*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->text().contains("tolerance 3 dB")) << view->text().toStdString();
  EXPECT_TRUE(view->text().contains("lowest-order:")) << view->text().toStdString();

  panel->tolerance_box()->setValue(6.0);
  process_events_until([&] { return w.project()->entry(ids[0])->summary["tol_db"] == 6.0; }, 60000);
  analyses_after_jobs(w);
  EXPECT_EQ(w.project()->ids(gui::EntryKind::Analysis).size(), 1u);  // the same entry, re-fitted
  expect_fits(w.project()->entry(ids[0])->summary, 6.0);
  EXPECT_TRUE(view->text().contains("tolerance 6 dB")) << view->text().toStdString();
}

TEST(WeightsPanel, AnEtfeThatDoesNotReadDisablesRun) {
  gui::WeightsPanel panel;
  EXPECT_FALSE(panel.run_button()->isEnabled());
  EXPECT_TRUE(panel.problems_text().startsWith("ETFE")) << panel.problems_text().toStdString();
  panel.etfe_edit()->setText("/nonexistent/etfe.csv");
  EXPECT_FALSE(panel.run_button()->isEnabled());
  EXPECT_TRUE(panel.problems_text().startsWith("ETFE: ")) << panel.problems_text().toStdString();
  panel.etfe_edit()->setText(QString::fromStdString(kExamples + "additive_weight_etfe.csv"));
  EXPECT_TRUE(panel.run_button()->isEnabled()) << panel.problems_text().toStdString();
}

// The LTI study of the appendix C loop with K = 2 + δ from the dock: the job's progress carries the running
// estimate, and the result is validate's for the same seed (every trial's outcome, p̂ and its interval).
TEST(MonteCarloPanel, RunsAnLtiStudyAsAJobWithTheRunningEstimateAndValidatesNumbers) {
  gui::MainWindow w;
  const std::string model = kExamples + "appendix_c_gain_uncertainty.json";
  ASSERT_TRUE(w.open_model(QString::fromStdString(model)));
  gui::MonteCarloPanel* panel = w.montecarlo_panel();
  panel->blocks_edit()->setText("r1");
  panel->trials_box()->setValue(400);
  panel->seed_box()->setValue(5);
  ASSERT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  QStringList messages;
  QObject::connect(w.jobs(), &gui::JobRunner::progress, [&](int, double, const QString& m) { messages << m; });
  panel->run_button()->click();
  const auto ids = analyses_after_jobs(w);
  ASSERT_EQ(ids.size(), 1u) << w.log_text().toStdString();
  ASSERT_FALSE(messages.isEmpty());
  EXPECT_TRUE(messages.last().startsWith("p = ")) << messages.last().toStdString();
  EXPECT_TRUE(messages.last().contains("of 400 trials), 95 % [")) << messages.last().toStdString();

  validate::LtiStudy study;
  study.model_file = model;
  study.model = io::read_model(model);
  study.blocks = mu::BlockStructure::parse("r1");
  validate::MonteCarloOptions o;
  o.trials = 400;
  o.seed = 5;
  jobs::ThreadPool pool(1);
  const validate::MonteCarloResult direct = validate::run_lti_monte_carlo(study, o, pool);
  const validate::MonteCarloResult gui_result = validate::result_from_json(w.project()->entry(ids[0])->summary, "entry");
  EXPECT_GT(direct.estimate.unstable, 0u);
  EXPECT_EQ(gui_result.estimate.unstable, direct.estimate.unstable);
  EXPECT_EQ(gui_result.estimate.ci95.lower, direct.estimate.ci95.lower);
  EXPECT_EQ(gui_result.estimate.ci95.upper, direct.estimate.ci95.upper);
  ASSERT_EQ(gui_result.trials.size(), direct.trials.size());
  for (std::size_t k = 0; k < direct.trials.size(); ++k) {
    EXPECT_EQ(gui_result.trials[k].draw, direct.trials[k].draw);
    EXPECT_EQ(gui_result.trials[k].outcome, direct.trials[k].outcome);
  }
  EXPECT_EQ(messages.last().toStdString(), gui::estimate_text(direct.estimate));
  auto* view = qobject_cast<gui::MonteCarloView*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->text().contains(QString::fromStdString(gui::estimate_text(direct.estimate)))) << view->text().toStdString();
}

// The dock's live plot while a 20 000-trial study runs: it gets the running estimate in many steps, redraws at
// most 10 times a second, and ends at the study's result (the entry's p̂ and interval, which the first test
// checks against validate); every point is the estimate of the result's first n trials.
TEST(MonteCarloPanel, LivePlotFollowsTheRunningEstimateToTheStudysValue) {
  gui::MainWindow w;
  set_up_appendix_c_study(w, 20000, 9);
  gui::MonteCarloPanel* panel = w.montecarlo_panel();
  QElapsedTimer clock;
  clock.start();
  panel->run_button()->click();
  EXPECT_FALSE(panel->run_button()->isEnabled());  // one study at a time in the dock
  EXPECT_TRUE(panel->cancel_button()->isEnabled());
  const auto ids = analyses_after_jobs(w);
  const qint64 elapsed_ms = clock.elapsed();
  ASSERT_EQ(ids.size(), 1u) << w.log_text().toStdString();
  const validate::MonteCarloResult r = validate::result_from_json(w.project()->entry(ids[0])->summary, "entry");

  const widgets::RunningEstimatePlot& plot = *panel->live_plot();
  const std::vector<validate::ProbabilityEstimate>& points = plot.estimates();
  ASSERT_GT(points.size(), 50u);  // 50 parts of 400 trials, each reporting as it goes
  expect_prefix_points(points, r.trials);
  EXPECT_EQ(points.back().trials, 20000u);
  EXPECT_EQ(points.back().unstable, r.estimate.unstable);
  EXPECT_EQ(points.back().p, r.estimate.p);
  EXPECT_EQ(points.back().ci95.lower, r.estimate.ci95.lower);
  EXPECT_EQ(points.back().ci95.upper, r.estimate.ci95.upper);
  expect_drawn_to(plot, points.back());
  // Throttled: the start, one redraw per 100 ms tick with news, and the last take at the end.
  EXPECT_GE(plot.redraws(), 2);
  EXPECT_LE(plot.redraws(), elapsed_ms / 100 + 3) << elapsed_ms << " ms";
  EXPECT_TRUE(plot.stop_text().isEmpty());
  EXPECT_TRUE(panel->status_text().startsWith(
      QString("Finished: 20000 of 20000 trials, %1 unstable\np = ").arg(r.estimate.unstable)))
      << panel->status_text().toStdString();
  EXPECT_TRUE(panel->run_button()->isEnabled());
  EXPECT_FALSE(panel->cancel_button()->isEnabled());
}

// Cancelled from the dock once the plot shows 10 000 trials of a million: no result, and the plot ends at its
// last estimate, marked, which is the estimate of the study of that many trials run by the engine directly.
TEST(MonteCarloPanel, CancelMidRunLeavesThePlotEndingAtTheLastEstimate) {
  gui::MainWindow w;
  set_up_appendix_c_study(w, 1000000, 4);
  gui::MonteCarloPanel* panel = w.montecarlo_panel();
  panel->run_button()->click();
  const widgets::RunningEstimatePlot& plot = *panel->live_plot();
  process_events_until([&] { return !plot.estimates().empty() && plot.estimates().back().trials >= 10000; }, 60000);
  ASSERT_FALSE(plot.estimates().empty());
  panel->cancel_button()->click();
  process_events_until([&] { return panel->job() == 0; }, 60000);
  ASSERT_EQ(panel->job(), 0);
  EXPECT_TRUE(w.project()->ids(gui::EntryKind::Analysis).empty());
  const std::size_t points = plot.estimates().size();
  process_events_until([] { return false; }, 300);  // nothing arrives after the end
  ASSERT_EQ(plot.estimates().size(), points);

  const validate::ProbabilityEstimate last = plot.estimates().back();
  ASSERT_LT(last.trials, 1000000u);
  const validate::MonteCarloResult shorter = appendix_c_direct(std::int64_t(last.trials), 4);
  expect_prefix_points(plot.estimates(), shorter.trials);
  EXPECT_EQ(last.unstable, shorter.estimate.unstable);
  EXPECT_EQ(last.ci95.lower, shorter.estimate.ci95.lower);
  EXPECT_EQ(last.ci95.upper, shorter.estimate.ci95.upper);
  expect_drawn_to(plot, last);
  EXPECT_EQ(plot.stop_text(), QString("cancelled at %1 of 1000000 trials").arg(last.trials));
  EXPECT_TRUE(panel->status_text().startsWith(
      QString("Cancelled: %1 of 1000000 trials, %2 unstable\np = ").arg(last.trials).arg(shorter.estimate.unstable)))
      << panel->status_text().toStdString();
  EXPECT_TRUE(panel->run_button()->isEnabled());
}

TEST(MonteCarloPanel, BadInputDisablesRunWithANamedProblem) {
  gui::MainWindow w;
  gui::MonteCarloPanel* panel = w.montecarlo_panel();
  EXPECT_FALSE(panel->run_button()->isEnabled());  // no model in a new project
  EXPECT_TRUE(panel->problems_text().startsWith("Model")) << panel->problems_text().toStdString();
  ASSERT_TRUE(w.open_model(QString::fromStdString(kExamples + "appendix_c_gain_uncertainty.json")));
  panel->blocks_edit()->setText("c1");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Blocks: ")) << panel->problems_text().toStdString();
  panel->blocks_edit()->setText("r3");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Blocks: ")) << panel->problems_text().toStdString();
  panel->blocks_edit()->setText("r1");
  EXPECT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();

  panel->form_box()->setCurrentIndex(1);  // nonlinear, on a bundled system
  EXPECT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->vary_edit()->setText("kx=\u00b15%");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Vary: ")) << panel->problems_text().toStdString();
}

// One result of each kind saves with the project and reopens with the same JSON and its view; a result whose
// format no view draws is refused, naming the entry.
TEST(MainWindow, SavesAndReopensAnalysisResults) {
  Folder dir("analyses");
  gui::MuTask mu_task;
  mu_task.grid = 50;
  gui::WeightsTask weights_task;
  weights_task.etfe = kExamples + "additive_weight_etfe.csv";
  weights_task.data = std::make_shared<const uncertainty::MagnitudeData>(uncertainty::read_magnitude_data(weights_task.etfe));
  weights_task.methods = {uncertainty::WeightFitMethod::LowestOrder};
  gui::MonteCarloTask mc_task;
  mc_task.lti_study.model = io::read_model(kExamples + "appendix_c_gain_uncertainty.json");
  mc_task.lti_study.blocks = mu::BlockStructure::parse("r1");
  mc_task.trials = 50;
  jobs::ThreadPool pool(1);
  const std::vector<nlohmann::json> results = {gui::run_mu(mu_task, {}, {}), gui::run_weights(weights_task, {}),
                                               gui::run_montecarlo(mc_task, pool, {}, {})};
  const QString project = dir.file("analyses.ambproj");
  {
    gui::MainWindow w;
    for (const auto& r : results) {
      gui::ProjectEntry e;
      e.kind = gui::EntryKind::Analysis;
      e.name = QString::fromStdString(r["format"].get<std::string>());
      e.summary = r;
      w.open_entry(w.project()->add(std::move(e)));
    }
    ASSERT_TRUE(w.save_project(project)) << w.log_text().toStdString();
  }
  gui::MainWindow again;
  ASSERT_TRUE(again.open_project(project)) << again.log_text().toStdString();
  const auto ids = again.project()->ids(gui::EntryKind::Analysis);
  ASSERT_EQ(ids.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(again.project()->entry(ids[k])->summary, results[k]);
  EXPECT_NE(qobject_cast<gui::MuView*>(again.workspace()->view(gui::view_key(ids[0]))), nullptr);
  EXPECT_NE(qobject_cast<gui::WeightsView*>(again.workspace()->view(gui::view_key(ids[1]))), nullptr);
  EXPECT_NE(qobject_cast<gui::MonteCarloView*>(again.workspace()->view(gui::view_key(ids[2]))), nullptr);

  // Each view writes its data and its figure.
  for (std::size_t k = 0; k < 3; ++k) {
    auto* view = qobject_cast<gui::AnalysisView*>(again.workspace()->view(gui::view_key(ids[k])));
    ASSERT_NE(view, nullptr);
    const QString csv = dir.file("view" + std::to_string(k) + ".csv"), png = dir.file("view" + std::to_string(k) + ".png");
    view->export_data(csv.toStdString());
    view->export_image(png.toStdString(), {});
    EXPECT_GT(fs::file_size(csv.toStdString()), 30u);
    EXPECT_GT(fs::file_size(png.toStdString()), 1000u);
  }

  nlohmann::json doc = nlohmann::json::parse(io::read_text_file(project.toStdString()));
  for (auto& r : doc["results"])
    if (r["kind"] == "analysis") r["analysis"]["format"] = "ambstudio.unknown/1";
  io::write_text_atomically(project.toStdString(), doc.dump());
  gui::MainWindow refused;
  EXPECT_FALSE(refused.open_project(project));
  EXPECT_TRUE(refused.log_text().contains("results[0]: analysis: format")) << refused.log_text().toStdString();
}

// The AMB subsystem chain from its dock on the sensed bearing: the job adds the plant and the closed loop under
// Models and the three validation records under Data, with the numbers of pipeline::identify_amb called
// directly with the same options (the chain is deterministic).
TEST(AmbChainPanel, RunsTheChainAsAJobWithTheEnginesNumbers) {
  gui::MainWindow w;
  gui::AmbChainPanel* panel = w.amb_chain_panel();
  panel->system_box()->setCurrentText("sensed");
  panel->duration_box()->setValue(0.5);
  panel->validation_duration_box()->setValue(0.3);
  panel->selection_tolerance_box()->setValue(0.002);
  panel->vary_edit()->setText("K_D=\u00b180%");
  panel->dynamic_box()->setCurrentText("plant");
  panel->position_check_box()->setChecked(true);
  ASSERT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  const gui::AmbChainTask task = panel->task();
  EXPECT_EQ(task.options.selection_tolerance_percent, 0.002);  // the same rule as identify-amb --selection-tolerance
  panel->run_button()->click();
  process_events_until([&] { return w.jobs()->running() == 0; }, 120000);
  QCoreApplication::processEvents();
  const auto models = w.project()->ids(gui::EntryKind::Model);
  const auto data = w.project()->ids(gui::EntryKind::DataSet);
  // plant, uncertain loop and its N11, dynamic loop and its N11, closed loop
  ASSERT_EQ(models.size(), 6u) << w.log_text().toStdString();
  ASSERT_EQ(data.size(), 5u);  // the augmented-model sweep, the position information and the three checks
  const nlohmann::json& summary = w.project()->entry(models[5])->summary;
  const auto analyses = w.project()->ids(gui::EntryKind::Analysis);
  ASSERT_EQ(analyses.size(), 6u);  // μ of K_D, the weights of the four channels u_x, u_y → x, y, μ of the dynamic uncertainty
  EXPECT_EQ(w.project()->entry(analyses[0])->summary["format"], "ambstudio.mu/1");
  EXPECT_EQ(w.project()->entry(analyses[1])->summary["format"], gui::kWeightStudyFormat);
  EXPECT_EQ(w.project()->entry(analyses[1])->summary["fits"].size(), 2u);  // both fitters
  EXPECT_EQ(w.project()->entry(analyses[5])->summary["format"], "ambstudio.mu/1");
  EXPECT_NE(qobject_cast<gui::MuView*>(w.workspace()->current_view()), nullptr);  // the last μ study opens

  pipeline::AmbIdentificationOptions o = task.options;
  o.experiment.rate_hz = 10000;
  const pipeline::AmbIdentificationResult direct = pipeline::identify_amb(amb::load_system("sensed"), o);
  ASSERT_TRUE(direct.stable);
  EXPECT_EQ(summary["stable"], true);
  EXPECT_EQ(summary["closed_loop_r2"]["a"]["x"].get<double>(), *direct.checks[0].r2_x);
  EXPECT_EQ(summary["closed_loop_r2"]["c"]["y"].get<double>(), *direct.checks[2].r2_y);
  // μ of the varied K_D, as pipeline::controller_uncertainty_study gives it for the direct run's loop.
  const pipeline::ControllerUncertaintyStudy study = pipeline::controller_uncertainty_study(
      pipeline::loop_models(direct, amb::load_system("sensed")), {20000, 0, 38, 1e-4}, {{"kd", 0.8}}, "test", {});
  EXPECT_EQ(summary["controller_uncertainty"]["mu_upper_peak"].get<double>(), study.mu["mu_upper_peak"].get<double>());
  // Dynamic uncertainty in the plant, as pipeline::dynamic_uncertainty_study gives it for the direct run's loop.
  const pipeline::DynamicUncertaintyStudy dynamic = pipeline::dynamic_uncertainty_study(
      amb::load_system("sensed"), pipeline::loop_models(direct, amb::load_system("sensed")), pipeline::DynamicUncertaintyOptions{});
  EXPECT_EQ(summary["dynamic_uncertainty"]["mu_upper_peak"].get<double>(), dynamic.mu["mu_upper_peak"].get<double>());
  EXPECT_EQ(summary["dynamic_uncertainty"]["scale_factor"].get<double>(), dynamic.scale_factor);
  EXPECT_EQ(w.project()->entry(data[0])->record->names.back(), "y_augmented");  // the sweep, then the checks
  EXPECT_EQ(w.project()->entry(data[1])->record->names.back(), "env_i4_model");
  EXPECT_EQ(w.project()->entry(data[2])->record->names.back(), "y_model");
  EXPECT_EQ(summary["position_information"]["coils"][0]["slope_simulator"].get<double>(),
            pipeline::position_information_check(amb::load_system("sensed"), {}).coils[0].slope_simulator);
  EXPECT_EQ(summary["augmented_sweep"]["stable_up_to_scale"].get<double>(),
            *pipeline::augmented_sweep(amb::load_system("sensed"), pipeline::loop_models(direct, amb::load_system("sensed")), dynamic, {})
                 .stable_up_to_scale);
}

TEST(AmbChainPanel, ASystemThatDoesNotLoadOrGainsThatAreNotItsDisableRun) {
  gui::MainWindow w;
  gui::AmbChainPanel* panel = w.amb_chain_panel();
  EXPECT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->system_box()->setCurrentText("/nonexistent/system.json");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("System")) << panel->problems_text().toStdString();
  panel->system_box()->setCurrentText("sensed");
  panel->vary_edit()->setText("K_I=\u00b110%");  // the sensed bearing's PD has no integral gain
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().contains("PD")) << panel->problems_text().toStdString();
  panel->vary_edit()->setText("K_D=\u00b180%");
  EXPECT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->dynamic_box()->setCurrentText("self_sensing");  // a sensed bearing has no DCM module
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().contains("one model, the plant")) << panel->problems_text().toStdString();
}
