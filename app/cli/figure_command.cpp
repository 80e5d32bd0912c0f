// `ambstudio-cli figure KIND --from RESULT.json --out FILE.png|svg|pdf [--width --height --dpi]`.
// Kinds: bode (from a state-space model file), timeseries and orbit (from a simulation record, .csv/.mat);
// force-surface (from a system, `--system NAME|FILE`, not `--from`: an OpenGL render, PNG only);
// fagraph (from a graph file of `ambstudio-cli fagraph`, optionally with an excitation's spectrum);
// montecarlo (from a result file of `ambstudio-cli montecarlo --out`); mu (from `ambstudio-cli mu --out`);
// weights (from an ETFE file: its magnitude, the peak curve and the weights of both fitters, figures 4.6–4.8);
// diagnose (from a report of `ambstudio-cli diagnose --out`: windowed gain (3.9) and run test, section 3.1).
// singular-values, compare, residuals (from a diagnostics file of `ambstudio-cli identify --diagnostics`).
// discrepancy-spectrum, discrepancy-correlations, discrepancy-traces (from a report of `ambstudio-cli
// discrepancy --out`: the residual before and after the effects found, app/common/discrepancy_page.hpp).
#include <CLI/CLI.hpp>
#include <memory>

#include "app/cli/cli_app.hpp"
#include "app/cli/option_checks.hpp"
#include "app/common/discrepancy_page.hpp"
#include "core/errors.hpp"
#include "amb/force_surface.hpp"
#include "fagraph/excitation_evaluation.hpp"
#include "fagraph/graph_json.hpp"
#include "ident/diagnostics.hpp"
#include "io/atomic_file.hpp"
#include "io/json_text.hpp"
#include "signals/excitation_spec.hpp"
#include "mu/mu_json.hpp"
#include "validate/monte_carlo_json.hpp"
#include "ident/data_diagnosis.hpp"
#include "io/model_file.hpp"
#include "lti/frequency_response.hpp"
#include "uncertainty/weight_fit.hpp"
#include "widgets/bode_plot.hpp"
#include "widgets/diagnosis_plot.hpp"
#include "widgets/display_units.hpp"
#include "widgets/figure_export.hpp"
#include "widgets/force_surface_view.hpp"
#include "widgets/frequency_amplitude_plot.hpp"
#include "widgets/headless_application.hpp"
#include "widgets/identification_plots.hpp"
#include "widgets/monte_carlo_plot.hpp"
#include "widgets/mu_plot.hpp"
#include "widgets/time_series_plot.hpp"
#include "widgets/weight_plot.hpp"
#include "io/time_series.hpp"

namespace ambstudio::cli {
namespace {

struct FigureArgs {
  std::string kind, from, out;
  widgets::FigureSize size;
  double fmin = 0, fmax = 0;
  int points = 1000;
  std::vector<std::string> signals = {"x", "y"};
  double scale = 0;  // 0: from the signals' unit (widgets/display_units.hpp)
  std::string ylabel;
  double retainer = 250e-6;
  // force-surface
  std::string system;
  std::vector<std::string> sets;
  std::string saturation;  // on | off; empty: the system's
  widgets::SurfaceAngles angles;
  amb::ForceSurfaceOptions surface;
  // fagraph
  std::string excitation;
  // weights
  uncertainty::WeightFitOptions weights;
  double weight_scale = 0;  // 0: no scaled weight
};

std::vector<double> column_of(const io::TimeSeries& ts, const std::string& name) {
  const Eigen::VectorXd c = ts.signal(name);
  return {c.data(), c.data() + c.size()};
}

// The display of the signals to draw: from their common unit, unless --scale and --ylabel say otherwise.
widgets::DisplayScale display_of(const io::TimeSeries& ts, const FigureArgs& a) {
  std::string unit = ts.unit(a.signals.front()), listing;
  bool common = true;
  for (const auto& n : a.signals) {
    common = common && ts.unit(n) == unit;
    listing += (listing.empty() ? "" : ", ") + n + ": " + (ts.unit(n).empty() ? "unknown" : ts.unit(n));
  }
  require(common || (a.scale > 0 && !a.ylabel.empty()), "--signals",
          "the signals have different units (" + listing + "); draw them in separate figures or give --scale and --ylabel");
  widgets::DisplayScale d = widgets::display_scale_of(unit);
  if (a.scale > 0) d.factor = a.scale, d.unit.clear();
  if (!a.ylabel.empty()) d.quantity = QString::fromStdString(a.ylabel), d.unit.clear();
  return d;
}

CommandResult record_figure(const FigureArgs& a) {
  const io::TimeSeries ts = io::read_time_series(a.from);
  if (a.kind == "orbit") {
    widgets::OrbitPlot plot(column_of(ts, "x"), column_of(ts, "y"), a.retainer);
    plot.resize(a.size.width, a.size.height);
    widgets::export_figure({plot.plot()}, a.out, a.size);
  } else {
    const widgets::DisplayScale display = display_of(ts, a);
    widgets::TimeSeriesPlot plot(QString::fromStdString(a.from.substr(a.from.find_last_of('/') + 1)), display.axis_label());
    plot.resize(a.size.width, a.size.height);
    for (const auto& n : a.signals)
      plot.add_series(QString::fromStdString(n), column_of(ts, n), ts.sample_rate_hz, ts.start_time, display.factor);
    widgets::export_figure({plot.plot()}, a.out, a.size);
  }
  CommandResult r;
  r.summary = {{"out", a.out}, {"width", a.size.width}, {"height", a.size.height}, {"kind", a.kind}, {"samples", ts.samples()}};
  r.text = "wrote " + a.out;
  return r;
}

// The excitation's evaluation against the graph (section 5.1.1): where its power falls, at its amplitude.
nlohmann::json evaluation_json(const fagraph::ExcitationEvaluation& v) {
  return {{"peak_amplitude", v.peak_amplitude}, {"row_amplitude", v.row.amplitude}, {"share_a", v.share_a},
          {"share_b", v.share_b}, {"share_c", v.share_c}, {"share_d", v.share_d}, {"share_unknown", v.share_unknown}};
}

CommandResult fagraph_figure(const FigureArgs& a) {
  const fagraph::GraphFileRows graph = fagraph::graph_rows_from_json(io::parse_json_text(io::read_text_file(a.from), a.from), a.from);
  widgets::FrequencyAmplitudePlot plot(graph.point == 1 ? "m" : "A");
  plot.resize(a.size.width, a.size.height);
  plot.set_rows(graph.rows);
  CommandResult r;
  r.summary = {{"out", a.out}, {"width", a.size.width}, {"height", a.size.height}, {"kind", "fagraph"},
               {"rows", graph.rows.size()}};
  if (!a.excitation.empty()) {
    const signals::Excitation e = signals::excitation_from_spec(a.excitation, {});
    const fagraph::ExcitationEvaluation v = fagraph::evaluate_excitation(graph.rows, e);
    const fagraph::AmplitudeSpectrum s = fagraph::amplitude_spectrum(e);
    plot.set_excitation_spectrum(s.frequency_hz, s.amplitude, v.peak_amplitude);
    r.summary["excitation"] = evaluation_json(v);
  }
  widgets::export_figure({plot.plot()}, a.out, a.size);
  r.text = "wrote " + a.out;
  return r;
}

// μ bounds over frequency from a result file of `ambstudio-cli mu --out` (figure C.5).
CommandResult mu_figure(const FigureArgs& a) {
  const mu::MuCurves curves = mu::read_mu_curves(io::parse_json_text(io::read_text_file(a.from), a.from), a.from);
  widgets::MuPlot plot;
  plot.resize(a.size.width, a.size.height);
  plot.set_curves(curves);
  widgets::export_figure(plot.plots(), a.out, a.size);
  CommandResult r;
  r.summary = {{"out", a.out}, {"width", a.size.width}, {"height", a.size.height}, {"kind", "mu"},
               {"points", curves.frequency_hz.size()}, {"mu_upper_peak", curves.peak_upper}};
  r.text = "wrote " + a.out;
  return r;
}

CommandResult montecarlo_figure(const FigureArgs& a) {
  const validate::MonteCarloResult result =
      validate::result_from_json(io::parse_json_text(io::read_text_file(a.from), a.from), a.from);
  widgets::MonteCarloPlot plot;
  plot.resize(a.size.width, a.size.height);
  plot.set_result(result);
  widgets::export_figure(plot.plots(), a.out, a.size);
  CommandResult r;
  r.summary = validate::estimate_to_json(result.estimate);
  r.summary.update({{"out", a.out}, {"width", a.size.width}, {"height", a.size.height}, {"kind", "montecarlo"}});
  r.text = "wrote " + a.out;
  return r;
}

std::vector<double> std_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Figures 4.6(b)–4.8: the ETFE, the peak curve of section 4.4.3's preprocessing, the weights of both fitters
// (and the lowest-order one scaled by --weight-scale), on a log grid over the ETFE's range.
CommandResult weights_figure(const FigureArgs& a) {
  const uncertainty::MagnitudeData data = uncertainty::read_magnitude_data(a.from);
  const Eigen::VectorXd& f = data.frequency_hz;
  const std::vector<double> grid = lti::logspace_hz(f(0), f(f.size() - 1), a.points);
  const Eigen::VectorXd grid_hz = Eigen::Map<const Eigen::VectorXd>(grid.data(), static_cast<Eigen::Index>(grid.size()));
  widgets::WeightPlot plot;
  plot.resize(a.size.width, a.size.height);
  plot.add_curve("ETFE", std_vector(f), std_vector(uncertainty::magnitude_db(data)), widgets::WeightPlot::Style::Measured);
  plot.add_curve("peak curve", std_vector(f), std_vector(uncertainty::peak_envelope(data, a.weights.peaks).db),
                 widgets::WeightPlot::Style::Envelope);
  CommandResult r;
  r.summary = {{"out", a.out}, {"width", a.size.width}, {"height", a.size.height}, {"kind", "weights"}, {"samples", f.size()}};
  uncertainty::WeightFitOptions options = a.weights;
  lti::ZeroPoleGain lowest;
  for (const auto method : {uncertainty::WeightFitMethod::Thesis, uncertainty::WeightFitMethod::LowestOrder}) {
    options.method = method;
    const uncertainty::WeightFit fit = uncertainty::fit_weight(data, options);
    std::string name = uncertainty::to_string(method);
    name += ": ";
    name += std::to_string(fit.order_num);
    name += " zeros, ";
    name += std::to_string(fit.order_den);
    name += " poles";
    plot.add_curve(QString::fromStdString(name), grid, std_vector(uncertainty::weight_magnitude_db(fit.weight, grid_hz)),
                   widgets::WeightPlot::Style::Weight);
    r.summary[uncertainty::to_string(method)] = {{"order_num", fit.order_num},
                                                 {"order_den", fit.order_den},
                                                 {"max_under_db", fit.deviation.max_under_db},
                                                 {"max_over_db", fit.deviation.max_over_db},
                                                 {"within_tolerance", fit.within_tolerance}};
    lowest = fit.weight;
  }
  if (a.weight_scale > 0) {
    lowest.gain *= a.weight_scale;
    plot.add_curve(QString("lowest-order \u00d7 %1").arg(a.weight_scale), grid,
                   std_vector(uncertainty::weight_magnitude_db(lowest, grid_hz)), widgets::WeightPlot::Style::Scaled);
    r.summary["weight_scale"] = a.weight_scale;
  }
  widgets::export_figure({plot.plot()}, a.out, a.size);
  r.text = "wrote " + a.out;
  return r;
}

// Section 3.1: the windowed gain over time with the verdicts, and the run test of every signal.
CommandResult diagnose_figure(const FigureArgs& a) {
  const ident::DataDiagnosis d = ident::diagnosis_from_json(io::parse_json_text(io::read_text_file(a.from), a.from), a.from);
  widgets::DiagnosisPlot plot;
  plot.resize(a.size.width, a.size.height);
  plot.set_diagnosis(d);
  widgets::export_figure(plot.plots(), a.out, a.size, plot.plot_weights());
  CommandResult r;
  r.summary = {{"out", a.out},           {"width", a.size.width},          {"height", a.size.height},
               {"kind", "diagnose"},      {"stationary", d.stationary},     {"linear", d.linear},
               {"tracks", d.gains.size()}, {"rejected_moments", plot.rejected_moments()}};
  r.text = "wrote " + a.out;
  return r;
}

// The plots of an identification's diagnostics (widgets/identification_plots.hpp), as the GUI's view shows them.
CommandResult identification_figure(const FigureArgs& a) {
  const ident::IdentificationDiagnostics d = ident::read_diagnostics(a.from);
  std::unique_ptr<widgets::PlotView> plot;
  if (a.kind == "singular-values")
    plot = std::make_unique<widgets::SingularValuePlot>(d);
  else if (a.kind == "compare")
    plot = std::make_unique<widgets::ComparePlot>(d);
  else
    plot = std::make_unique<widgets::ResidualPlot>(d);
  plot->resize(a.size.width, a.size.height);
  plot->export_image(a.out, a.size);
  CommandResult r;
  r.summary = {{"out", a.out}, {"width", a.size.width}, {"height", a.size.height}, {"kind", a.kind},
               {"method", d.method}, {"order", d.order}, {"plots", plot->plots().size()}};
  r.text = "wrote " + a.out;
  return r;
}

// The residual before and after the effects of a discrepancy report (widgets/discrepancy_plots.hpp).
CommandResult discrepancy_figure(const FigureArgs& a) {
  const reports::DiscrepancyReport report =
      reports::read_discrepancy_report(io::parse_json_text(io::read_text_file(a.from), a.from), a.from);
  const std::unique_ptr<widgets::PlotView> plot =
      reports::discrepancy_figure(reports::discrepancy_figure_kind(a.kind), report.figures);
  plot->resize(a.size.width, a.size.height);
  plot->export_image(a.out, a.size);
  CommandResult r;
  r.summary = {{"out", a.out},        {"width", a.size.width},          {"height", a.size.height},
               {"kind", a.kind},      {"outputs", report.outputs},      {"effects", report.figures.effects},
               {"plots", plot->plots().size()}};
  r.text = "wrote " + a.out;
  return r;
}

CommandResult bode_figure(const FigureArgs& a) {
  const lti::StateSpace model = io::read_model(a.from);
  auto [fmin, fmax] = widgets::default_frequency_range(model);
  if (a.fmin > 0) fmin = a.fmin;
  if (a.fmax > 0) fmax = a.fmax;
  require(fmax > fmin, "--fmin/--fmax", "need fmin < fmax");
  widgets::BodePlot plot;
  plot.resize(a.size.width, a.size.height);
  const std::string name = model.meta.count("name") ? model.meta.at("name") : a.from.substr(a.from.find_last_of('/') + 1);
  plot.add_model(QString::fromStdString(name), model, fmin, fmax, a.points);
  widgets::export_figure({plot.magnitude_plot(), plot.phase_plot()}, a.out, a.size, {3, 2});
  CommandResult r;
  r.summary = {{"out", a.out}, {"width", a.size.width}, {"height", a.size.height}, {"kind", "bode"},
               {"curves", plot.curve_count()}, {"fmin_hz", fmin}, {"fmax_hz", fmax}};
  r.text = "wrote " + a.out;
  return r;
}

CommandResult force_surface_figure(const FigureArgs& a) {
  std::map<std::string, std::string> overrides;
  apply_set_options(a.sets, overrides);
  const amb::SystemParameters system = amb::load_system(a.system, overrides);
  amb::ForceSurfaceOptions options = a.surface;
  if (!a.saturation.empty()) options.saturation = a.saturation == "on";
  const amb::ForceSurface s = amb::force_surface(system, options);
  widgets::export_force_surface(s, a.angles, a.out, a.size);
  CommandResult r;
  r.summary = {{"out", a.out},
               {"width", a.size.width},
               {"height", a.size.height},
               {"kind", "force-surface"},
               {"system", s.system},
               {"saturation", s.saturation},
               {"azimuth_deg", a.angles.azimuth_deg},
               {"elevation_deg", a.angles.elevation_deg},
               {"positions", s.position.size()},
               {"currents", s.current.size()},
               {"position_range_m", s.position.maxCoeff()},
               {"current_range_a", s.current.maxCoeff()},
               {"bias_current_a", s.bias_current},
               {"force_min_n", s.force.minCoeff()},
               {"force_max_n", s.force.maxCoeff()},
               {"current_stiffness", s.current_stiffness},
               {"position_stiffness", s.position_stiffness},
               {"plane", {{"current_slope", s.plane_current_slope}, {"position_slope", s.plane_position_slope},
                          {"r_squared", s.plane_r_squared}}},
               {"method", s.method}};
  r.text = "wrote " + a.out;
  return r;
}

}  // namespace

void add_figure_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto args = std::make_shared<FigureArgs>();
  auto* cmd = app.add_subcommand("figure", "Render a figure headless (PNG, SVG or PDF)");
  cmd->add_option("kind", args->kind, "Figure kind")->required()->check(CLI::IsMember({"bode", "timeseries", "orbit", "force-surface", "fagraph", "montecarlo", "mu", "weights",
                                                                                 "diagnose", "singular-values", "compare", "residuals",
                                                                                 "discrepancy-spectrum", "discrepancy-correlations", "discrepancy-traces"}));
  auto* from = cmd->add_option("--from", args->from, "Input: bode a state-space model JSON; timeseries, orbit a record .csv/.mat; fagraph a graph JSON; "
                                "montecarlo, mu a result JSON; diagnose a report of diagnose --out; weights an ETFE .csv/.mat (frequency_hz and magnitude, or re and im); "
                                "singular-values, compare, residuals a diagnostics JSON (identify --diagnostics); "
                                "discrepancy-spectrum, discrepancy-correlations, discrepancy-traces a report of discrepancy --out")
                   ->check(non_empty());
  cmd->add_option("--out", args->out, "Output file .png, .svg or .pdf (force-surface: .png)")->required()->check(non_empty());
  cmd->add_option("--width", args->size.width, "Width in pixels")->capture_default_str()->check(CLI::Range(50, 20000));
  cmd->add_option("--height", args->size.height, "Height in pixels")->capture_default_str()->check(CLI::Range(50, 20000));
  cmd->add_option("--dpi", args->size.dpi, "Resolution")->capture_default_str()->check(CLI::Range(10, 2400));
  cmd->add_option("--fmin", args->fmin, "Lowest frequency [Hz] (default: from the poles)")->check(finite_positive());
  cmd->add_option("--fmax", args->fmax, "Highest frequency [Hz] (default: from the poles)")->check(finite_positive());
  cmd->add_option("--points", args->points, "Frequencies on the log grid")->capture_default_str()->check(CLI::Range(2, 100000));
  cmd->add_option("--signals", args->signals, "timeseries: signals to draw (default x,y)")->delimiter(',');
  cmd->add_option("--scale", args->scale, "timeseries: display factor (default: from the signals' unit, e.g. m shown in um)")
      ->check(finite_positive());
  cmd->add_option("--ylabel", args->ylabel, "timeseries: y-axis label (default: from the signals' unit)");
  cmd->add_option("--retainer", args->retainer, "orbit: retainer clearance [m]")->capture_default_str()->check(finite_positive());
  auto* system = cmd->add_option("--system", args->system, "force-surface: bundled system (sensed, self_sensing) or system file")
                     ->check(non_empty());
  cmd->add_option("--set", args->sets, "force-surface: override a system key, key=value (repeatable)");
  cmd->add_option("--saturation", args->saturation, "force-surface: saturating iron on or off (default: the system's)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--azimuth", args->angles.azimuth_deg, "force-surface: view azimuth [deg], as MATLAB's view")
      ->capture_default_str()
      ->check(finite_in(-360, 360));
  cmd->add_option("--elevation", args->angles.elevation_deg, "force-surface: view elevation [deg]")
      ->capture_default_str()
      ->check(finite_in(-90, 90));
  cmd->add_option("--position-range", args->surface.position_range,
                  "force-surface: rotor positions -R … R [m] (default: the retainer clearance)")
      ->check(finite_positive());
  cmd->add_option("--current-range", args->surface.current_range,
                  "force-surface: control currents -I … I [A] (default: the bias current)")
      ->check(finite_positive());
  auto* excitation = cmd->add_option("--excitation", args->excitation,
                                     "fagraph: overlay this excitation's spectrum (JSON file or TYPE:key=value,…) and report "
                                     "the share of its power per region")
                         ->check(non_empty());
  cmd->add_option("--tol-db", args->weights.tol_db, "weights: the fitters' tolerance [dB] (ambstudio-cli weights --tol-db)")
      ->capture_default_str();
  cmd->add_option("--peaks", args->weights.peaks, "weights: log-spaced intervals of the peak curve")->capture_default_str();
  auto* weight_scale = cmd->add_option("--weight-scale", args->weight_scale,
                                       "weights: also draw the lowest-order weight times this factor (dashed)")
                           ->check(finite_positive());
  cmd->callback([args, set_action, from, system, excitation, weight_scale] {
    // Which input a kind takes: --from, or --system for force-surface (usage errors, exit 2).
    const bool surface = args->kind == "force-surface";
    if (!surface && from->count() == 0) throw CLI::RequiredError("--from");
    if (surface && system->count() == 0) throw CLI::RequiredError("--system");
    if (surface && from->count() > 0) throw CLI::ValidationError("--from", "not for force-surface, which takes --system");
    if (!surface && system->count() > 0) throw CLI::ValidationError("--system", "only for force-surface");
    if (args->kind != "fagraph" && excitation->count() > 0) throw CLI::ValidationError("--excitation", "only for fagraph");
    if (args->kind != "weights" && weight_scale->count() > 0) throw CLI::ValidationError("--weight-scale", "only for weights");
    if (surface && (args->size.width > 4096 || args->size.height > 4096))
      throw CLI::ValidationError("--width/--height", "force-surface renders at most 4096 pixels a side");
    set_action([args] {
      widgets::ensure_gui_application();
      if (args->kind == "force-surface") return force_surface_figure(*args);
      if (args->kind == "fagraph") return fagraph_figure(*args);
      if (args->kind == "montecarlo") return montecarlo_figure(*args);
      if (args->kind == "mu") return mu_figure(*args);
      if (args->kind == "weights") return weights_figure(*args);
      if (args->kind == "diagnose") return diagnose_figure(*args);
      if (args->kind == "singular-values" || args->kind == "compare" || args->kind == "residuals")
        return identification_figure(*args);
      if (args->kind.rfind("discrepancy-", 0) == 0) return discrepancy_figure(*args);
      return args->kind == "bode" ? bode_figure(*args) : record_figure(*args);
    });
  });
}

}  // namespace ambstudio::cli
