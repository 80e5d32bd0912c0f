// `ambstudio-cli figure KIND --from RESULT.json --out FILE.png|svg|pdf [--width --height --dpi]`.
// Kinds so far: bode (from a state-space model file).
#include <CLI/CLI.hpp>

#include "app/cli/cli_app.hpp"
#include "core/errors.hpp"
#include "io/model_file.hpp"
#include "widgets/bode_plot.hpp"
#include "widgets/figure_export.hpp"

namespace ambstudio::cli {
namespace {

struct FigureArgs {
  std::string kind, from, out;
  widgets::FigureSize size;
  double fmin = 0, fmax = 0;
  int points = 1000;
};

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
  widgets::export_figure({plot.magnitude_plot(), plot.phase_plot()}, QString::fromStdString(a.out), a.size, {3, 2});
  CommandResult r;
  r.summary = {{"out", a.out}, {"width", a.size.width}, {"height", a.size.height}, {"kind", "bode"},
               {"curves", plot.curve_count()}, {"fmin_hz", fmin}, {"fmax_hz", fmax}};
  r.text = "wrote " + a.out;
  return r;
}

}  // namespace

void add_figure_command(CLI::App& app, std::function<void(std::function<CommandResult()>)> set_action) {
  auto args = std::make_shared<FigureArgs>();
  auto* cmd = app.add_subcommand("figure", "Render a figure headless (PNG, SVG or PDF)");
  cmd->add_option("kind", args->kind, "Figure kind")->required()->check(CLI::IsMember({"bode"}));
  cmd->add_option("--from", args->from, "Input file (bode: a state-space model JSON)")->required();
  cmd->add_option("--out", args->out, "Output file .png, .svg or .pdf")->required();
  cmd->add_option("--width", args->size.width, "Width in pixels")->capture_default_str();
  cmd->add_option("--height", args->size.height, "Height in pixels")->capture_default_str();
  cmd->add_option("--dpi", args->size.dpi, "Resolution")->capture_default_str();
  cmd->add_option("--fmin", args->fmin, "Lowest frequency [Hz] (default: from the poles)");
  cmd->add_option("--fmax", args->fmax, "Highest frequency [Hz] (default: from the poles)");
  cmd->add_option("--points", args->points, "Frequencies on the log grid")->capture_default_str()->check(CLI::Range(2, 100000));
  cmd->callback([args, set_action] { set_action([args] { return bode_figure(*args); }); });
}

}  // namespace ambstudio::cli
