#include "pipeline/position_information.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "ident/identify.hpp"
#include "lti/simulate.hpp"
#include "spectral/demodulate.hpp"

namespace ambstudio::pipeline {
namespace {

void check_options(const amb::SystemParameters& system, const PositionInformationOptions& o) {
  require(std::isfinite(o.rate_hz) && o.rate_hz >= 4 * system.switching_frequency, "rate_hz",
          "expected at least 4 samples per switching period (≥ " + format_number(4 * system.switching_frequency) + " Hz), got " +
              format_number(o.rate_hz));
  require(std::isfinite(o.duration_s) && o.duration_s > 0 && o.duration_s <= 10, "duration_s", "expected (0, 10] s");
  require(o.order >= 1 && o.order <= 40, "order", "expected 1 … 40 states");
  require(std::isfinite(o.band_half_width_hz) && o.band_half_width_hz > 0 && o.band_half_width_hz < system.switching_frequency,
          "band_half_width_hz", "expected a half width between 0 and the switching frequency");
  require(o.envelope_cutoff_hz > 0 && o.envelope_cutoff_hz < o.band_half_width_hz, "envelope_cutoff_hz",
          "expected a cutoff between 0 and the band's half width");
  for (const double a : {o.square_amplitude_a, o.multisine_amplitude_a})
    require(std::isfinite(a) && a >= 0, "square_amplitude_a / multisine_amplitude_a", "expected amplitudes ≥ 0 A");
}

/// Least-squares slope of y on x with an intercept, and the squared correlation.
std::pair<double, double> regression(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const Eigen::ArrayXd dx = x.array() - x.mean(), dy = y.array() - y.mean();
  const double sxx = dx.square().sum(), syy = dy.square().sum(), sxy = (dx * dy).sum();
  return {sxx > 0 ? sxy / sxx : 0.0, sxx > 0 && syy > 0 ? sxy * sxy / (sxx * syy) : 0.0};
}

}  // namespace

PositionInformationCheck position_information_check(const amb::SystemParameters& system, const PositionInformationOptions& o) {
  check_options(system, o);
  signals::Timing t;
  t.duration = o.duration_s, t.rate_hz = system.control_frequency;
  AmbExperiment e{"position information", "", amb::InjectionPoint::ControllerOutput,
                  square_orbit(o.square_amplitude_a, o.square_frequency_hz, t), system.control_frequency};
  if (o.multisine_amplitude_a > 0) e.excitation += multisine_pair(o.multisine_amplitude_a, 5, 46, t, o.seed);
  e.description = "square orbit " + format_number(o.square_amplitude_a) + " A at " + format_number(o.square_frequency_hz) +
                  " Hz + multisine " + format_number(o.multisine_amplitude_a) + " A (5–46 Hz) at point 2, recorded at " +
                  format_number(o.rate_hz) + " Hz";
  ExperimentOptions eo = o.experiment;
  eo.rate_hz = o.rate_hz;
  const std::vector<std::string> inputs = {"u_x", "u_y", "x", "y"}, coils = {"i1", "i2", "i3", "i4"};
  eo.signals = inputs;
  eo.signals.insert(eo.signals.end(), coils.begin(), coils.end());
  if (system.dcm_self_sensing && !eo.dcm) eo.dcm = amb::calibrate_dcm(system);
  const ExperimentRecord run = run_experiment(system, e, eo);
  require(run.summary.levitated, "position-information run", "the rotor delevitated: lower the excitation's amplitudes");

  const ident::IdentificationData all = ident::data_from_record(run.deviations, inputs, coils);
  const ident::DataSplit split = ident::split_by_fraction(all.samples(), 0.7);
  ident::IdentificationRequest q;
  q.method = ident::Method::N4sid, q.order = o.order, q.cancel = eo.cancel;
  const ident::IdentificationResult fit = ident::identify(all.slice(split.estimation.begin, split.estimation.end),
                                                          all.slice(split.validation.begin, split.validation.end), q);
  const Eigen::MatrixXd model = lti::lsim(fit.model.plant, run.deviations.columns(inputs)).y;

  spectral::DemodulationOptions d;
  d.band_low_hz = system.switching_frequency - o.band_half_width_hz, d.band_high_hz = system.switching_frequency + o.band_half_width_hz;
  d.envelope_cutoff_hz = o.envelope_cutoff_hz;
  const Eigen::Index n = run.deviations.samples(), skip = 2 * d.filter_order;
  require(n > 4 * skip, "position-information run", "the record is too short for the demodulation filters");
  const Eigen::Index kept = n - 2 * skip;
  PositionInformationCheck r;
  r.rate_hz = o.rate_hz, r.order = fit.order, r.model_fit_percent = fit.validation.fit_percent.mean(), r.description = e.description;
  std::vector<std::string> names = {"x", "y"}, units = {"m", "m"};
  Eigen::MatrixXd columns(kept, 2 + 2 * static_cast<Eigen::Index>(coils.size()));
  columns.leftCols(2) = run.deviations.columns({"x", "y"}).middleRows(skip, kept);
  for (std::size_t k = 0; k < coils.size(); ++k) {
    const std::string position = (k % 2 == 0) ? "y" : "x";  // coils 1 top, 2 right, 3 bottom, 4 left
    const Eigen::VectorXd measured = spectral::am_demodulate(run.deviations.signal(coils[k]), o.rate_hz, d).segment(skip, kept);
    const Eigen::VectorXd modelled = spectral::am_demodulate(model.col(static_cast<Eigen::Index>(k)), o.rate_hz, d).segment(skip, kept);
    const Eigen::VectorXd p = run.deviations.signal(position).segment(skip, kept);
    CoilInformation c{coils[k], position};
    std::tie(c.slope_simulator, c.r2_simulator) = regression(p, measured);
    std::tie(c.slope_model, c.r2_model) = regression(p, modelled);
    r.coils.push_back(c);
    columns.col(2 + 2 * static_cast<Eigen::Index>(k)) = measured, columns.col(3 + 2 * static_cast<Eigen::Index>(k)) = modelled;
    names.insert(names.end(), {"env_" + coils[k], "env_" + coils[k] + "_model"}), units.insert(units.end(), {"A", "A"});
  }
  r.record = io::layout_of(names, units, o.rate_hz);
  r.record.start_time = run.deviations.start_time + static_cast<double>(skip) / o.rate_hz;
  r.record.values = columns;
  return r;
}

nlohmann::json summary_to_json(const PositionInformationCheck& c) {
  nlohmann::json coils = nlohmann::json::array();
  for (const CoilInformation& k : c.coils)
    coils.push_back({{"coil", k.coil}, {"position", k.position}, {"slope_simulator", k.slope_simulator}, {"slope_model", k.slope_model},
                     {"r2_simulator", k.r2_simulator}, {"r2_model", k.r2_model}});
  return {{"rate_hz", c.rate_hz}, {"order", c.order}, {"model_fit_percent", c.model_fit_percent}, {"coils", coils}, {"description", c.description}};
}

}  // namespace ambstudio::pipeline
