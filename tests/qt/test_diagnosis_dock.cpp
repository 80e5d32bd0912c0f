// "Is this data LTI?" in the GUI and as a figure (section 3.1): the dock runs the diagnosis as a job whose
// result is the engine's (called directly on the same data), shows the verdicts, opens an Analysis view,
// cancels, and refuses bad input with a named problem; DiagnosisPlot draws what the report holds.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QImage>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <filesystem>
#include <random>
#include <unistd.h>

#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include "app/gui/analysis_views.hpp"
#include "app/gui/diagnosis_panel.hpp"
#include "app/gui/jobs_panel.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/workspace.hpp"
#include "ident/data_diagnosis.hpp"
#include "qt/qt_test_support.hpp"
#include "widgets/diagnosis_plot.hpp"

using namespace ambstudio;
using qt_tests::process_events_until;

namespace {

// y[k+1] = 0.8 y[k] + 0.5 u[k] with white u, the gain times `step` over the second half.
io::TimeSeries first_order_record(Eigen::Index n, double step = 1.0) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  io::TimeSeries ts = io::layout_of({"u", "y"}, {"N", "m"}, 1000);
  ts.values.resize(n, 2);
  double s = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double u = g(rng);
    ts.values(k, 0) = u;
    ts.values(k, 1) = (k < n / 2 ? 1.0 : step) * s + 0.01 * g(rng);
    s = 0.8 * s + 0.5 * u;
  }
  return ts;
}

ident::IdentificationData data_of(const io::TimeSeries& ts) {
  return {ts.columns({"u"}), ts.columns({"y"}), 1.0 / ts.sample_rate_hz, {"u"}, {"y"}};
}

int visible_curves(QwtPlot* p) {
  int n = 0;
  for (QwtPlotItem* item : p->itemList(QwtPlotItem::Rtti_PlotCurve)) n += item->isVisible();
  return n;
}

}  // namespace

// Reference: the engine called directly with the same record (a first-order LTI system driven by white
// noise): the dock's job gives the same numbers and verdicts, and the view and dock show them.
TEST(DiagnosisPanel, RunsTheDiagnosisAsAJobWithTheEnginesNumbers) {
  gui::MainWindow w;
  const io::TimeSeries record = first_order_record(12000);
  const int data = w.add_data_set("first_order.csv", record, {"u"}, {"y"});
  gui::DiagnosisPanel* panel = w.diagnosis_panel();
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(data));
  EXPECT_EQ(panel->inputs_edit()->text(), "u");
  EXPECT_EQ(panel->model_box()->currentData().toInt(), 0);  // none: fitted
  ASSERT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->run_button()->click();
  process_events_until([&] { return w.jobs()->running() == 0; }, 60000);
  QCoreApplication::processEvents();
  const auto ids = w.project()->ids(gui::EntryKind::Analysis);
  ASSERT_EQ(ids.size(), 1u) << w.log_text().toStdString();
  const nlohmann::json& r = w.project()->entry(ids[0])->summary;
  EXPECT_EQ(r["format"], ident::kDiagnosisFormat);

  const ident::DataDiagnosis direct = ident::diagnose(data_of(record), std::nullopt);
  EXPECT_TRUE(direct.stationary);
  EXPECT_TRUE(direct.linear);
  EXPECT_EQ(r["stationary"].get<bool>(), direct.stationary);
  EXPECT_EQ(r["linear"].get<bool>(), direct.linear);
  EXPECT_EQ(r["linearity"]["r2_all"].get<double>(), direct.linearity.r2_all);
  EXPECT_EQ(r["windowed_gain"]["tracks"][0]["gain"][7].get<double>(), direct.gains[0].gain(7));

  auto* view = qobject_cast<gui::DiagnosisView*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->text().startsWith("stationary: yes")) << view->text().toStdString();
  EXPECT_EQ(view->figure_plots().size(), 2u);
  EXPECT_TRUE(panel->verdict_text().startsWith("stationary: yes \u00b7 linear: yes")) << panel->verdict_text().toStdString();
  EXPECT_TRUE(panel->plot()->isVisibleTo(panel));
}

// The job stops at its next check when cancelled, and no entry is added.
TEST(DiagnosisPanel, CancelStopsTheJob) {
  gui::MainWindow w;
  const int data = w.add_data_set("first_order.csv", first_order_record(200000), {"u"}, {"y"});
  gui::DiagnosisPanel* panel = w.diagnosis_panel();
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(data));
  const int job = w.run_diagnosis(panel->task());
  w.jobs()->cancel(job);
  process_events_until([&] { return w.jobs()->running() == 0; }, 60000);
  EXPECT_TRUE(w.jobs_panel()->state_text(job).startsWith("cancelled")) << w.jobs_panel()->state_text(job).toStdString();
  EXPECT_TRUE(w.project()->ids(gui::EntryKind::Analysis).empty());
}

TEST(DiagnosisPanel, BadInputDisablesRunWithANamedProblem) {
  gui::MainWindow w;
  gui::DiagnosisPanel* panel = w.diagnosis_panel();
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Data")) << panel->problems_text().toStdString();
  const int data = w.add_data_set("short.csv", first_order_record(300), {"u"}, {"y"});
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(data));
  EXPECT_TRUE(panel->problems_text().startsWith("Segments")) << panel->problems_text().toStdString();  // 300 / 60 < 8
  panel->segments_box()->setValue(20);
  EXPECT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->segments_box()->setValue(21);
  EXPECT_TRUE(panel->problems_text().startsWith("Segments")) << panel->problems_text().toStdString();
  panel->segments_box()->setValue(20);
  panel->window_box()->setValue(100);  // 3 windows
  EXPECT_TRUE(panel->problems_text().startsWith("Gain window")) << panel->problems_text().toStdString();
  panel->window_box()->setValue(0);
  panel->outputs_edit()->setText("z");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().contains("\u201cz\u201d")) << panel->problems_text().toStdString();
}

// Reference: the report's own numbers — one gain curve (and its dashed whole-record line) per pair, four
// moment series, and one red marker per rejected moment; the gain step is named in the title.
TEST(DiagnosisPlot, DrawsTheGainTracksAndTheRunTestOfTheReport) {
  const io::TimeSeries record = first_order_record(30000, 1.5);
  const lti::StateSpace model(Eigen::MatrixXd::Constant(1, 1, 0.8), Eigen::MatrixXd::Constant(1, 1, 0.5),
                              Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1), 1e-3);
  const ident::DataDiagnosis d = ident::diagnose(data_of(record), model);
  ASSERT_FALSE(d.gain_steady);
  widgets::DiagnosisPlot plot;
  plot.set_diagnosis(d);
  EXPECT_EQ(visible_curves(plot.gain_plot()), 2);  // the track and its whole-record gain
  EXPECT_EQ(visible_curves(plot.runs_plot()), 5);  // four moments and the rejected markers
  int rejected = 0;
  for (const auto& s : d.signals)
    for (const auto& t : s.test.tests) rejected += !t.stationary;
  EXPECT_EQ(plot.rejected_moments(), rejected);
  EXPECT_GE(rejected, 1);  // the output's variance
  EXPECT_TRUE(plot.gain_plot()->title().text().startsWith("stationary: no (run test rejects y; gain not steady)"))
      << plot.gain_plot()->title().text().toStdString();

  const std::string png = (std::filesystem::temp_directory_path() / ("diagnosis_" + std::to_string(::getpid()) + ".png")).string();
  plot.resize(900, 600);
  plot.export_image(png, {900, 600, 100});
  const QImage image(QString::fromStdString(png));
  EXPECT_EQ(image.width(), 900);
  EXPECT_EQ(image.height(), 600);
  std::filesystem::remove(png);
}
