// Residual → effect on the application side (issue 12): the figures of a report (`figure discrepancy-…`), the
// HTML report (`discrepancy --report`), the linear part of an augmented model, and the dock, on a record built
// here whose input is delayed against a correct model: the dock runs the engine as a job and shows `delay`,
// a rejected effect is left out of the next run, the linear part joins Models, the report exports.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QImage>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QTreeWidget>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <unistd.h>

#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include "app/common/discrepancy_page.hpp"
#include "app/common/discrepancy_task.hpp"
#include "app/gui/analysis_tasks.hpp"
#include "app/gui/analysis_views.hpp"
#include "app/gui/discrepancy_panel.hpp"
#include "app/gui/jobs_panel.hpp"
#include "app/gui/main_window.hpp"
#include "app/gui/workspace.hpp"
#include "core/errors.hpp"
#include "discrepancy/augmented_model.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/model_file.hpp"
#include "lti/simulate.hpp"
#include "qt/qt_test_support.hpp"
#include "widgets/discrepancy_plots.hpp"

using namespace ambstudio;
using qt_tests::CliRun;
using qt_tests::process_events_until;
using qt_tests::run_cli_args;
namespace fs = std::filesystem;

namespace {

constexpr int kDelay = 4;
constexpr double kRate = 100;

struct Folder {
  fs::path path;
  explicit Folder(const std::string& name)
      : path(fs::temp_directory_path() / ("ambstudio_disc_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

// The model the data lacks nothing of but its input delay: y[k+1] = 0.9 y[k] + 0.2 u[k], Ts = 10 ms.
lti::StateSpace first_order(const std::string& output = "y") {
  lti::StateSpace m(Eigen::MatrixXd::Constant(1, 1, 0.9), Eigen::MatrixXd::Constant(1, 1, 0.2), Eigen::MatrixXd::Ones(1, 1),
                    Eigen::MatrixXd::Zero(1, 1), 1 / kRate);
  m.set_inputs({{"u", "V"}});
  m.set_outputs({{output, "V"}});
  return m;
}

// The same system with the input `delay` samples late, white input, 1 % white output noise.
io::TimeSeries delayed_record(Eigen::Index n, int delay, const std::string& output = "y") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  io::TimeSeries ts = io::layout_of({"u", output}, {"V", "V"}, kRate);
  ts.values.resize(n, 2);
  Eigen::VectorXd u(n);
  for (Eigen::Index k = 0; k < n; ++k) u(k) = g(rng);
  double x = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    ts.values(k, 0) = u(k);
    ts.values(k, 1) = x + 0.01 * g(rng);
    x = 0.9 * x + 0.2 * (k >= delay ? u(k - delay) : 0.0);
  }
  return ts;
}

reports::DiscrepancyTask delay_task(const std::string& output = "y") {
  reports::DiscrepancyTask t;
  t.record = std::make_shared<const io::TimeSeries>(delayed_record(4000, kDelay, output));
  t.data_name = "delayed.csv";
  t.inputs = {"u"};
  t.outputs = {output};
  t.model = std::make_shared<const lti::StateSpace>(first_order(output));
  t.model_name = "first_order.json";
  return t;
}

// One report for the figure and page tests (the analysis takes seconds).
const nlohmann::json& delay_report() {
  static const nlohmann::json report = reports::run_discrepancy(delay_task(), {}, {}).report;
  return report;
}

/// The same scored from x = 0, its start-up skipped (which the traces figure shades).
const nlohmann::json& zero_state_report() {
  static const nlohmann::json report = [] {
    reports::DiscrepancyTask t = delay_task();
    t.options.estimate_initial_state = false;
    return reports::run_discrepancy(t, {}, {}).report;
  }();
  return report;
}

std::string text_of(const std::string& path) { return (std::stringstream() << std::ifstream(path).rdbuf()).str(); }

int colours_in(const QImage& image) {
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3) colours.insert(image.pixel(x, y));
  return int(colours.size());
}

std::string pct(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100 * fraction);
  return buf;
}

}  // namespace

// The engine's own result on the case the dock test uses: the delay found first, at its true value, and the
// error cut to the noise. (If this fails, the application tests below test nothing.)
TEST(DiscrepancyTask, FindsTheInputDelayAgainstTheCorrectModel) {
  const nlohmann::json& r = delay_report();
  ASSERT_FALSE(r["effects"].empty()) << r["stop_reason"];
  EXPECT_EQ(r["effects"][0]["name"], "delay");
  EXPECT_EQ(r["effects"][0]["params"]["samples"], kDelay) << r["effects"][0]["params"];
  EXPECT_GT(r["baseline"]["nrmse"]["y"].get<double>(), 0.5);
  EXPECT_LT(r["final"]["nrmse"]["y"].get<double>(), 0.1);
  EXPECT_EQ(r["data"], "delayed.csv");
  EXPECT_EQ(r["model_file"], "first_order.json");
  EXPECT_EQ(r["units"]["y"], "V");
  const nlohmann::json s = reports::discrepancy_summary(r);
  EXPECT_FALSE(s.contains("signature_before"));
  EXPECT_FALSE(s.contains("validation_traces"));
  EXPECT_EQ(s["effects"], r["effects"]);
}

// Reference: the augmented model's own simulation. Its linear part (the delay as a shift register, the output
// lag as a state) gives the same response to an input that starts at 0 from x = 0; bias and the clip are left
// out and listed.
TEST(DiscrepancyTask, LinearPartFoldsDelaysAndLagsAndListsWhatItLeavesOut) {
  discrepancy::AugmentedModel m = discrepancy::AugmentedModel::of(first_order());
  m.inputs[0].delay = 3;
  m.inputs[0].polynomial = Eigen::VectorXd::Constant(1, 1.5);
  m.outputs[0].lag_pole = 0.6;
  std::vector<std::string> left_out;
  const lti::StateSpace lin = reports::linear_part(m, &left_out);
  EXPECT_EQ(lin.num_states(), 1 + 3 + 1);
  EXPECT_TRUE(left_out.empty());
  EXPECT_EQ(lin.meta.at("left_out"), "nothing (the augmented model is linear)");
  Eigen::MatrixXd u(60, 1);
  for (Eigen::Index k = 0; k < u.rows(); ++k) u(k, 0) = k == 0 ? 0.0 : std::sin(0.3 * double(k)) + (k % 7 == 0);
  const Eigen::MatrixXd expected = discrepancy::simulate(m, u);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lin.num_states());
  for (Eigen::Index k = 0; k < u.rows(); ++k) {
    const double y = (lin.C() * x + lin.D() * u.row(k).transpose())(0);
    EXPECT_NEAR(y, expected(k, 0), 1e-12) << "sample " << k;
    x = lin.A() * x + lin.B() * u.row(k).transpose();
  }
  m.outputs[0].bias = 0.1;
  m.outputs[0].clip.upper = 2;
  reports::linear_part(m, &left_out);
  EXPECT_EQ(left_out, (std::vector<std::string>{"output y: saturation", "output y: bias"}));
}

// Reference: the augmented model's own simulation, as above. A parallel path (resonance, cross-coupling) is
// linear and folded in as states; backlash, output hysteresis and a time-varying gain are listed as left out.
TEST(DiscrepancyTask, LinearPartFoldsParallelPathsAndListsPlayAndGainRate) {
  discrepancy::AugmentedModel m = discrepancy::AugmentedModel::of(first_order());
  Eigen::Matrix2d A;
  A << 1.2, 1, -0.5, 0;  // poles 0.6 ± 0.37i
  m.paths.push_back({0, 0, lti::StateSpace(A, Eigen::Vector2d(0.1, 0.05), Eigen::RowVector2d(1, 0), Eigen::MatrixXd::Zero(1, 1),
                                           first_order().Ts())});
  m.inputs[0].delay = 2;
  std::vector<std::string> left_out;
  const lti::StateSpace lin = reports::linear_part(m, &left_out);
  EXPECT_EQ(lin.num_states(), 1 + 2 + 2);
  EXPECT_TRUE(left_out.empty());
  Eigen::MatrixXd u(60, 1);
  for (Eigen::Index k = 0; k < u.rows(); ++k) u(k, 0) = k == 0 ? 0.0 : std::sin(0.3 * double(k)) + (k % 7 == 0);
  const Eigen::MatrixXd expected = discrepancy::simulate(m, u), got = lti::lsim(lin, u).y;
  EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12);
  m.inputs[0].play = 0.1, m.outputs[0].play = 0.1, m.outputs[0].gain_rate = 0.01;
  reports::linear_part(m, &left_out);
  EXPECT_EQ(left_out, (std::vector<std::string>{"input u: backlash", "output y: hysteresis", "output y: time-varying gain"}));
}

// Each kind draws from the report (the curves and labels it holds) to PNG, SVG and PDF; a file of another
// format exits 3 naming the format, and leaves no file.
TEST(DiscrepancyFigures, EachKindWritesItsFileAndRefusesAnotherFormat) {
  Folder d("figures");
  const std::string report = d.file("report.json");
  io::write_text_atomically(report, zero_state_report().dump());
  const std::string final_pct = pct(zero_state_report()["final"]["nrmse"]["y"].get<double>());
  const std::vector<std::pair<std::string, std::vector<std::string>>> kinds = {
      {"discrepancy-spectrum", {"residual spectrum", "Frequency [Hz]", "PSD [dB re 1 V", "before: baseline model",
                                "after: augmented model", final_pct}},
      {"discrepancy-correlations", {"residual autocorrelation", "99 % band", "before \u2190 u: correlated", "after \u2190 u",
                                    "Lag ", "samples]"}},
      {"discrepancy-traces", {"measured", "baseline model", "final model (delay)", "y [V]", "start-up, not scored", "detail about the largest baseline error"}}};
  for (const auto& [kind, texts] : kinds) {
    const std::string png = d.file(kind + ".png"), svg = d.file(kind + ".svg"), pdf = d.file(kind + ".pdf");
    const CliRun r = run_cli_args({"--json", "figure", kind, "--from", report, "--out", png, "--width", "800", "--height", "600"});
    ASSERT_EQ(r.code, 0) << kind << ": " << r.err << r.out;
    const auto s = nlohmann::json::parse(r.out);
    EXPECT_EQ(s["kind"], kind);
    EXPECT_EQ(s["effects"], nlohmann::json::array({"delay"}));
    const QImage image(QString::fromStdString(png));
    ASSERT_EQ(image.size(), QSize(800, 600)) << kind;
    EXPECT_GT(colours_in(image), 20) << kind << ": a blank image";
    ASSERT_EQ(run_cli_args({"figure", kind, "--from", report, "--out", svg}).code, 0) << kind;
    const std::string text = text_of(svg);
    for (const auto& t : texts) EXPECT_NE(text.find(t), std::string::npos) << kind << " lacks \"" << t << "\"";
    ASSERT_EQ(run_cli_args({"figure", kind, "--from", report, "--out", pdf}).code, 0) << kind;
    EXPECT_GT(fs::file_size(pdf), 1000u) << kind;
  }

  const std::string model = d.file("model.json"), out = d.file("refused.png");
  io::write_model(model, first_order());
  for (const char* kind : {"discrepancy-spectrum", "discrepancy-correlations", "discrepancy-traces"}) {
    const CliRun r = run_cli_args({"--json", "figure", kind, "--from", model, "--out", out});
    EXPECT_EQ(r.code, 3) << kind << ": " << r.out;
    EXPECT_NE(r.out.find("format: expected \\\"ambstudio.discrepancy/1\\\""), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out));
  }
  // A report whose traces were cut short is refused by name, too.
  nlohmann::json cut = delay_report();
  cut["validation_traces"]["final"]["y"].erase(0);
  io::write_text_atomically(report, cut.dump());
  const CliRun r = run_cli_args({"--json", "figure", "discrepancy-traces", "--from", report, "--out", out});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("validation_traces"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

// The plots hold what the report holds: per output two PSD curves and the peak markers, the correlations'
// band 2.5758/√N, the three traces of the validation part's length.
TEST(DiscrepancyFigures, PlotsDrawTheReportsNumbers) {
  const reports::DiscrepancyReport r = reports::read_discrepancy_report(delay_report(), "report");
  const widgets::DiscrepancyFigureData& d = r.figures;
  ASSERT_EQ(d.outputs.size(), 1u);
  widgets::ResidualCorrelationPlot correlations(d);
  ASSERT_EQ(correlations.plots().size(), 2u);
  EXPECT_NEAR(correlations.band(), 2.5758 / std::sqrt(double(d.outputs[0].before.samples)), 1e-12);
  widgets::DiscrepancyTracePlot traces(d);
  ASSERT_EQ(traces.plots().size(), 2u);  // the whole part and the detail
  const std::size_t n = d.outputs[0].measured.size();
  const std::size_t lengths[2] = {n, std::min<std::size_t>(300, n - std::size_t(d.skipped_start_up))};
  for (int p = 0; p < 2; ++p) {
    int curves = 0;
    for (QwtPlotItem* item : traces.plots()[std::size_t(p)]->itemList(QwtPlotItem::Rtti_PlotCurve)) {
      EXPECT_EQ(static_cast<QwtPlotCurve*>(item)->dataSize(), lengths[p]);
      ++curves;
    }
    EXPECT_EQ(curves, 3);
  }
  widgets::ResidualSpectrumPlot spectrum(d);
  std::size_t peaks = 0;
  for (const auto& o : d.outputs) peaks += o.before.peaks.size() + o.after.peaks.size();
  EXPECT_EQ(std::size_t(spectrum.peak_marks()), peaks);
}

// The page: the model, the split, the errors as the summary has them, the effect with its evidence and
// parameter, every hypothesis with its verdict, the stop reason, three embedded PNGs and no external file;
// a signal name with markup in it is escaped everywhere.
TEST(DiscrepancyReport, HtmlHasTheErrorsEffectsAndHypothesesAndEscapesNames) {
  const nlohmann::json& r = delay_report();
  const std::string html = reports::discrepancy_html(r);
  for (const std::string& t :
       {std::string("<!DOCTYPE html>"), std::string("first_order.json"), std::string("samples ") + r["estimate"].get<std::string>(),
        std::string("samples ") + r["validate"].get<std::string>(), pct(r["baseline"]["nrmse"]["y"].get<double>()),
        pct(r["final"]["nrmse"]["y"].get<double>()), std::string("samples = 4"), std::string("Round 1"),
        reports::html_escape(r["stop_reason"].get<std::string>()),
        reports::html_escape(r["effects"][0]["evidence"][0].get<std::string>())})
    EXPECT_NE(html.find(t), std::string::npos) << "lacks \"" << t << "\"";
  for (const auto& round : r["rounds"])
    for (const auto& h : round["hypotheses"]) {
      EXPECT_NE(html.find("<td>" + h["name"].get<std::string>() + "</td>"), std::string::npos) << h["name"];
      EXPECT_NE(html.find(reports::html_escape(h["verdict"].get<std::string>())), std::string::npos) << h["verdict"];
    }
  std::size_t images = 0;
  for (std::size_t at = html.find("src=\"data:image/png;base64,"); at != std::string::npos;
       at = html.find("src=\"data:image/png;base64,", at + 1))
    ++images;
  EXPECT_EQ(images, 3u);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  // The first image decodes as a PNG of the page's size.
  const std::size_t b = html.find("base64,") + 7, e = html.find('"', b);
  const QImage png = QImage::fromData(QByteArray::fromBase64(QByteArray::fromStdString(html.substr(b, e - b))), "PNG");
  EXPECT_EQ(png.width(), 1000);

  const std::string evil = "y<script>\"&'";
  const nlohmann::json escaped = reports::run_discrepancy(delay_task(evil), {}, {}).report;
  const std::string page = reports::discrepancy_html(escaped);
  EXPECT_EQ(page.find(evil), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_NE(page.find("y&lt;script&gt;&quot;&amp;&#39;"), std::string::npos);
}

// `discrepancy --report` writes the page beside --out; a failure (an unstable model, a folder that is not
// there, a name that is no .html) writes neither.
TEST(DiscrepancyReport, CliWritesThePageAndNothingOnFailure) {
  Folder d("cli");
  const std::string data = d.file("delayed.csv"), model = d.file("model.json"), html = d.file("report.html"),
                    out = d.file("report.json");
  io::write_csv(data, delayed_record(4000, kDelay));
  io::write_model(model, first_order());
  const CliRun r = run_cli_args({"--json", "discrepancy", "--data", data, "--inputs", "u", "--outputs", "y", "--model", model,
                                 "--out", out, "--report", html});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["report"], html);
  EXPECT_EQ(s["effects"][0]["name"], "delay");
  const std::string page = text_of(html);
  EXPECT_NE(page.find("<td>delay</td>"), std::string::npos);
  EXPECT_NE(page.find(pct(s["baseline"]["nrmse"]["y"].get<double>())), std::string::npos);
  EXPECT_NE(page.find(pct(s["final"]["nrmse"]["y"].get<double>())), std::string::npos);
  EXPECT_NE(page.find(reports::html_escape(model)), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(text_of(out))["format"], "ambstudio.discrepancy/1");
  fs::remove(html), fs::remove(out);

  // A failure (exit 4) writes nothing: an unstable mode the output does not see, which no predictor corrects.
  const lti::StateSpace f = first_order();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2), B(2, 1), C = Eigen::MatrixXd::Zero(1, 2);
  A(0, 0) = f.A()(0, 0), A(1, 1) = 1.05, B << f.B()(0, 0), 1, C(0, 0) = f.C()(0, 0);
  lti::StateSpace unstable(A, B, C, f.D(), f.Ts());
  unstable.set_inputs({{"u", "V"}}), unstable.set_outputs({{"y", "V"}});
  io::write_model(model, unstable);
  const CliRun u = run_cli_args({"--json", "discrepancy", "--data", data, "--inputs", "u", "--outputs", "y", "--model", model,
                                 "--out", out, "--report", html});
  EXPECT_EQ(u.code, 4) << u.out;
  const CliRun missing = run_cli_args({"--json", "discrepancy", "--data", data, "--inputs", "u", "--outputs", "y", "--out", out,
                                       "--report", d.file("nowhere/report.html")});
  EXPECT_EQ(missing.code, 3) << missing.out;
  const CliRun txt = run_cli_args({"--json", "discrepancy", "--data", data, "--inputs", "u", "--outputs", "y", "--report",
                                   d.file("report.txt")});
  EXPECT_EQ(txt.code, 2) << txt.out;
  EXPECT_NE(txt.out.find(".html"), std::string::npos) << txt.out;
  EXPECT_FALSE(fs::exists(html));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(d.file("report.txt")));
}

// The dock on the delayed record against the correct model: the job's result is the engine's (the same task
// run directly), the dock shows `delay` first with its verdict and the errors, the view opens; the linear part
// joins Models with the delay's states; the report exports; rejecting `delay` runs again without it.
TEST(DiscrepancyPanel, RunsAsAJobShowsTheDelayAndRerunsWithoutARejectedEffect) {
  Folder dir("panel");
  gui::MainWindow w;
  const reports::DiscrepancyTask direct = delay_task();
  const int data = w.add_data_set("delayed.csv", *direct.record, {"u"}, {"y"});
  gui::ProjectEntry m;
  m.kind = gui::EntryKind::Model;
  m.name = "first order";
  m.model = direct.model;
  const int model = w.project()->add(std::move(m));
  gui::DiscrepancyPanel* panel = w.discrepancy_panel();
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(data));
  panel->model_box()->setCurrentIndex(panel->model_box()->findData(model));
  EXPECT_EQ(panel->inputs_edit()->text(), "u");
  EXPECT_EQ(panel->outputs_edit()->text(), "y");
  EXPECT_EQ(panel->chosen_effects(), discrepancy::effect_names());
  // The initial-state choice is the command's --initial-state: estimated by default, zero when unticked.
  ASSERT_TRUE(panel->initial_state_box()->isChecked());
  EXPECT_TRUE(panel->task().options.estimate_initial_state);
  panel->initial_state_box()->setChecked(false);
  EXPECT_FALSE(panel->task().options.estimate_initial_state);
  panel->initial_state_box()->setChecked(true);
  ASSERT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->run_button()->click();
  EXPECT_NE(panel->job(), 0);
  EXPECT_TRUE(panel->cancel_button()->isEnabled());
  process_events_until([&] { return w.jobs()->running() == 0; }, 120000);
  QCoreApplication::processEvents();
  EXPECT_EQ(panel->job(), 0);
  const auto ids = w.project()->ids(gui::EntryKind::Analysis);
  ASSERT_EQ(ids.size(), 1u) << w.log_text().toStdString();
  const nlohmann::json& result = w.project()->entry(ids[0])->summary;
  EXPECT_EQ(result["effects"], delay_report()["effects"]);
  EXPECT_EQ(result["final"], delay_report()["final"]);
  EXPECT_EQ(result["initial_state"], "estimated on the validation part");

  ASSERT_EQ(panel->found_effects(), std::vector<std::string>{"delay"});
  EXPECT_EQ(panel->effects_table()->item(0, 2)->text(), QString::fromStdString(reports::params_text(result["effects"][0]["params"])));
  EXPECT_TRUE(panel->errors_text().contains(QString::fromStdString(pct(result["final"]["nrmse"]["y"].get<double>()))))
      << panel->errors_text().toStdString();
  QTreeWidgetItem* round = panel->hypotheses_tree()->topLevelItem(0);
  ASSERT_NE(round, nullptr);
  bool accepted_delay = false;
  for (int k = 0; k < round->childCount(); ++k)
    if (round->child(k)->text(0) == "delay") accepted_delay = round->child(k)->font(0).bold() && round->child(k)->childCount() > 0;
  EXPECT_TRUE(accepted_delay);
  EXPECT_EQ(panel->result_tabs()->count(), 5);
  auto* view = qobject_cast<gui::DiscrepancyView*>(w.workspace()->current_view());
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->text().contains("delay")) << view->text().toStdString();
  EXPECT_EQ(view->tabs()->count(), 3);
  const std::string csv = dir.file("view.csv");
  view->export_data(csv);
  EXPECT_GT(fs::file_size(csv), 1000u);

  const std::size_t models = w.project()->ids(gui::EntryKind::Model).size();
  ASSERT_TRUE(panel->add_model_button()->isEnabled());
  panel->add_model_button()->click();
  const auto model_ids = w.project()->ids(gui::EntryKind::Model);
  ASSERT_EQ(model_ids.size(), models + 1);
  const gui::ProjectEntry* lin = w.project()->entry(model_ids.back());
  EXPECT_EQ(lin->model->num_states(), 1 + kDelay);
  EXPECT_EQ(lin->name, "linear part of delayed") << lin->name.toStdString();

  const std::string html = dir.file("dock.html");
  panel->export_report(html);
  EXPECT_NE(text_of(html).find("<td>delay</td>"), std::string::npos);
  EXPECT_THROW(panel->export_report(dir.file("dock.txt")), InvalidInput);

  panel->reject_effect(0);
  const std::vector<std::string> chosen = panel->chosen_effects();
  EXPECT_EQ(std::count(chosen.begin(), chosen.end(), "delay"), 0);
  EXPECT_EQ(chosen.size(), discrepancy::effect_names().size() - 1);
  process_events_until([&] { return w.jobs()->running() == 0; }, 120000);
  QCoreApplication::processEvents();
  ASSERT_EQ(w.project()->ids(gui::EntryKind::Analysis).size(), 2u) << w.log_text().toStdString();
  const nlohmann::json& again = w.project()->entry(w.project()->ids(gui::EntryKind::Analysis).back())->summary;
  for (const auto& e : again["effects"]) EXPECT_NE(e["name"], "delay");
  for (const auto& h : again["rounds"][0]["hypotheses"]) EXPECT_NE(h["name"], "delay");
  for (const std::string& e : panel->found_effects()) EXPECT_NE(e, "delay");
}

TEST(DiscrepancyPanel, CancelStopsTheJobAndSaysSo) {
  gui::MainWindow w;
  const int data = w.add_data_set("long.csv", delayed_record(200000, kDelay), {"u"}, {"y"});
  gui::DiscrepancyPanel* panel = w.discrepancy_panel();
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(data));
  const int job = w.run_discrepancy(panel->task());
  EXPECT_FALSE(panel->run_button()->isEnabled());
  panel->cancel_button()->click();
  process_events_until([&] { return w.jobs()->running() == 0; }, 120000);
  QCoreApplication::processEvents();
  EXPECT_TRUE(w.jobs_panel()->state_text(job).startsWith("cancelled")) << w.jobs_panel()->state_text(job).toStdString();
  EXPECT_EQ(panel->status_text(), "Cancelled.");
  EXPECT_TRUE(w.project()->ids(gui::EntryKind::Analysis).empty());
  EXPECT_TRUE(panel->run_button()->isEnabled());
}

TEST(DiscrepancyPanel, BadInputDisablesRunWithANamedProblem) {
  gui::MainWindow w;
  gui::DiscrepancyPanel* panel = w.discrepancy_panel();
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().startsWith("Data")) << panel->problems_text().toStdString();
  const int data = w.add_data_set("short.csv", delayed_record(1500, kDelay), {"u"}, {"y"});
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(data));
  EXPECT_TRUE(panel->problems_text().startsWith("Split: the parts have 750 and 750 samples; each needs at least 1000"))
      << panel->problems_text().toStdString();
  const int longer = w.add_data_set("longer.csv", delayed_record(3000, kDelay), {"u"}, {"y"});
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(longer));
  EXPECT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  panel->estimate_edit()->setText("0:1500");
  EXPECT_TRUE(panel->problems_text().startsWith("Samples: give both ranges")) << panel->problems_text().toStdString();
  panel->validate_edit()->setText("1000:3000");
  EXPECT_TRUE(panel->problems_text().contains("overlap")) << panel->problems_text().toStdString();
  panel->validate_edit()->setText("1500:3000");
  EXPECT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  for (int k = 0; k < panel->effects_list()->count(); ++k) panel->effects_list()->item(k)->setCheckState(Qt::Unchecked);
  EXPECT_TRUE(panel->problems_text().startsWith("Effects")) << panel->problems_text().toStdString();
  panel->effects_list()->item(0)->setCheckState(Qt::Checked);
  EXPECT_TRUE(panel->run_button()->isEnabled());
  EXPECT_EQ(panel->task().options.effects, std::vector<std::string>{panel->effects_list()->item(0)->text().toStdString()});
  panel->outputs_edit()->setText("z");
  EXPECT_FALSE(panel->run_button()->isEnabled());
  EXPECT_TRUE(panel->problems_text().contains("\u201cz\u201d")) << panel->problems_text().toStdString();
}

// A discrepancy result saves with the project and reopens into its view.
TEST(DiscrepancyPanel, ResultSavesAndReopensWithTheProject) {
  Folder dir("project");
  const std::string project = dir.file("disc.ambproj");
  {
    gui::MainWindow w;
    gui::ProjectEntry e;
    e.kind = gui::EntryKind::Analysis;
    e.name = "residual";
    e.summary = delay_report();
    w.open_entry(w.project()->add(std::move(e)));
    ASSERT_TRUE(w.save_project(QString::fromStdString(project))) << w.log_text().toStdString();
  }
  gui::MainWindow again;
  ASSERT_TRUE(again.open_project(QString::fromStdString(project))) << again.log_text().toStdString();
  const auto ids = again.project()->ids(gui::EntryKind::Analysis);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(again.project()->entry(ids[0])->summary["effects"], delay_report()["effects"]);
  again.open_entry(ids[0]);
  EXPECT_NE(qobject_cast<gui::DiscrepancyView*>(again.workspace()->view(gui::view_key(ids[0]))), nullptr);
  EXPECT_FALSE(gui::analysis_properties(delay_report()).contains("signature_before"));
}

// The dock with a simulator system as the model (the simulator variant): a simulation's record with a sensor
// delay against the bundled sensed bearing, run as a job; the library lists the simulator's keys, the result
// shows the delay (2e-4 s, the `simulate --set` value) and the errors; a second run is cancelled.
TEST(DiscrepancyPanel, SimulatorSystemAsTheModelFindsTheSensorDelayAndCancels) {
  Folder dir("simulator");
  const std::string rec = dir.file("rec.csv");
  ASSERT_EQ(run_cli_args({"simulate", "--system", "sensed", "--set", "sensor_delay=2e-4", "--excitation",
                          "spiral:amplitude=20e-6,frequency=40", "--duration", "0.4", "--axis", "xy", "--out", rec}).code, 0);
  gui::MainWindow w;
  const int data = w.add_data_set("rec.csv", io::read_csv(rec), {"ref_x", "ref_y"}, {"x", "y"});
  gui::DiscrepancyPanel* panel = w.discrepancy_panel();
  panel->data_box()->setCurrentIndex(panel->data_box()->findData(data));
  const int sensed = panel->model_box()->findText("system: sensed");
  ASSERT_GE(sensed, 0);
  panel->model_box()->setCurrentIndex(sensed);
  EXPECT_TRUE(panel->system_chosen());
  EXPECT_TRUE(panel->point_box()->isEnabled());
  EXPECT_EQ(panel->chosen_effects(), pipeline::simulator_effect_names());
  panel->inputs_edit()->setText("ref_y");
  EXPECT_TRUE(panel->problems_text().startsWith("Inputs: a simulator system takes the two excitation channels"))
      << panel->problems_text().toStdString();
  panel->inputs_edit()->setText("ref_x, ref_y");
  for (int k = 0; k < panel->effects_list()->count(); ++k) {
    const QString n = panel->effects_list()->item(k)->text();
    panel->effects_list()->item(k)->setCheckState(n == "sensor_delay" || n == "sensor_gain_error" ? Qt::Checked : Qt::Unchecked);
  }
  ASSERT_TRUE(panel->run_button()->isEnabled()) << panel->problems_text().toStdString();
  const reports::DiscrepancyTask t = panel->task();
  ASSERT_TRUE(t.system.has_value());
  EXPECT_EQ(t.point, 1);
  panel->run_button()->click();
  EXPECT_NE(panel->job(), 0);
  EXPECT_TRUE(panel->cancel_button()->isEnabled());
  process_events_until([&] { return w.jobs()->running() == 0; }, 120000);
  QCoreApplication::processEvents();
  ASSERT_EQ(panel->found_effects(), std::vector<std::string>{"sensor_delay"}) << w.log_text().toStdString();
  const nlohmann::json& r = panel->result();
  EXPECT_EQ(r["format"], "ambstudio.simulator_discrepancy/1");
  EXPECT_NEAR(r["effects"][0]["params"]["sensor_delay"].get<double>(), 2e-4, 1e-9);
  EXPECT_GT(r["baseline"]["nrmse"]["x"].get<double>(), 0.05);
  EXPECT_LT(r["final"]["nrmse"]["x"].get<double>(), 1e-3);
  EXPECT_TRUE(panel->errors_text().contains(QString::fromStdString(pct(r["final"]["nrmse"]["y"].get<double>()))))
      << panel->errors_text().toStdString();
  EXPECT_EQ(panel->result_tabs()->count(), 2);  // hypotheses and effects; no figures without an LTI core
  EXPECT_FALSE(panel->export_button()->isEnabled());
  EXPECT_TRUE(w.project()->ids(gui::EntryKind::Analysis).empty());

  const int job = w.run_discrepancy(panel->task());
  panel->cancel_button()->click();
  process_events_until([&] { return w.jobs()->running() == 0; }, 120000);
  QCoreApplication::processEvents();
  EXPECT_TRUE(w.jobs_panel()->state_text(job).startsWith("cancelled")) << w.jobs_panel()->state_text(job).toStdString();
  EXPECT_EQ(panel->status_text(), "Cancelled.");
}
