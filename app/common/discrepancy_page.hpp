#pragma once
// A discrepancy report (format ambstudio.discrepancy/1, discrepancy_task.hpp) for people: read back and
// checked, drawn through the widgets (widgets/discrepancy_plots.hpp) and written as one self-contained HTML
// page. Used by `ambstudio-cli figure discrepancy-…`, `ambstudio-cli discrepancy --report` and the GUI's
// dock and view. Qt (the figures render headless); not in the engine-only build.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "widgets/discrepancy_plots.hpp"
#include "widgets/figure_export.hpp"

namespace ambstudio::reports {

struct DiscrepancyErrors {
  std::vector<double> nrmse, r2, rms;  ///< per output (fractions; RMS in output units)
  double combined = 0;
};

struct DiscrepancyHypothesis {
  std::string name, where, verdict;
  bool plausible = false, fitted = false, accepted = false;
  std::vector<std::string> evidence;
  nlohmann::json params;  ///< null unless fitted
  int parameters = 0;
  double gain = 1, criterion_change = 0;  ///< fitted only
};

struct DiscrepancyEffect {
  std::string name, where;
  std::vector<std::string> evidence;
  nlohmann::json params;
  int parameters = 0;
  double gain = 1;
  DiscrepancyErrors after;
};

/// What the report file says, checked: every field the page and figures use.
struct DiscrepancyReport {
  std::string data, model, model_file, estimate, validate, stop_reason;
  std::vector<std::string> inputs, outputs;
  std::vector<std::string> output_units;  ///< per output, "" unknown
  double Ts = 1;
  long skipped_estimation = 0, skipped_validation = 0;
  std::string initial_state, residual;  ///< how the validation part was scored (empty in older reports)
  DiscrepancyErrors baseline, final;
  std::vector<DiscrepancyEffect> effects;
  std::vector<std::vector<DiscrepancyHypothesis>> rounds;
  widgets::DiscrepancyFigureData figures;
  nlohmann::json augmented_model;
};

/// Throws InvalidInput naming `where` and the field for anything that is not a readable
/// ambstudio.discrepancy/1 report (another format first of all).
DiscrepancyReport read_discrepancy_report(const nlohmann::json& j, const std::string& where);

/// The figure kinds, as `ambstudio-cli figure` names them.
enum class DiscrepancyFigure { Spectrum, Correlations, Traces };
inline constexpr const char* kDiscrepancyFigureKinds[] = {"discrepancy-spectrum", "discrepancy-correlations",
                                                          "discrepancy-traces"};
/// The kind of a `figure` name; InvalidInput for another name.
DiscrepancyFigure discrepancy_figure_kind(const std::string& name);
std::unique_ptr<widgets::PlotView> discrepancy_figure(DiscrepancyFigure kind, const widgets::DiscrepancyFigureData& d);
/// The size the page renders each figure at (taller with more outputs).
widgets::FigureSize page_figure_size(DiscrepancyFigure kind, std::size_t outputs);

/// `text` with &, <, >, " and ' as character references.
std::string html_escape(const std::string& text);
/// "key = value, …" of a params object (numbers to 4 significant digits), for tables.
std::string params_text(const nlohmann::json& params);

/// The page: the data and the model used, the split, the baseline and final errors per output, the effects
/// found with their evidence and parameters, every hypothesis of every round with its verdict, the stop
/// reason, the three figures as embedded base64 PNGs and the augmented model. Every text from the report is
/// escaped. Throws InvalidInput as read_discrepancy_report.
std::string discrepancy_html(const nlohmann::json& report, const std::string& where = "report");

}  // namespace ambstudio::reports
