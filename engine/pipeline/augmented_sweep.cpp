#include "pipeline/augmented_sweep.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "lti/analysis.hpp"
#include "lti/interconnect.hpp"
#include "lti/simulate.hpp"
#include "signals/excitation.hpp"

namespace ambstudio::pipeline {
namespace {

void check_options(const AugmentedSweepOptions& o) {
  require(std::isfinite(o.amplitude_m) && o.amplitude_m > 0, "sweep amplitude_m", "expected a positive amplitude in metres");
  require(std::isfinite(o.f0_hz) && o.f0_hz > 0, "sweep f0_hz", "expected a positive frequency");
  require(std::isfinite(o.f1_hz) && o.f1_hz > o.f0_hz, "sweep f1_hz", "expected a band top above f0_hz");
  require(std::isfinite(o.duration_s) && o.duration_s > 0 && o.duration_s <= 100, "sweep duration_s", "expected (0, 100] s");
  require(std::isfinite(o.weight_scale) && o.weight_scale >= 0, "weight_scale", "expected a scaling ≥ 0 of the weights");
}

/// The linear chirp's instantaneous frequency t seconds into the sweep.
double sweep_frequency(const AugmentedSweepOptions& o, double t) { return o.f0_hz + (o.f1_hz - o.f0_hz) * t / o.duration_s; }

/// Delevitation of an LTI response (samples × 2 deviations) as the simulator judges it: the radial position,
/// operating point included, beyond the retainer clearance.
SweepOutcome lti_outcome(const Eigen::MatrixXd& xy, const Eigen::Vector2d& centre, double clearance, double rate,
                         const AugmentedSweepOptions& o) {
  SweepOutcome r;
  for (Eigen::Index k = 0; k < xy.rows(); ++k) {
    const double radial = (xy.row(k).transpose() + centre).norm();
    r.max_radial_m = std::max(r.max_radial_m, std::isfinite(radial) ? radial : INFINITY);
    if (r.levitated && !(radial <= clearance)) {
      r.levitated = false;
      r.delevitation_time_s = static_cast<double>(k) / rate;
      r.delevitation_hz = sweep_frequency(o, r.delevitation_time_s);
    }
  }
  return r;
}

bool stable_at(const AmbLoopModels& models, const DynamicUncertaintyStudy& study, double scale) {
  try {
    return lti::is_stable(augmented_loop(models, study, scale));
  } catch (const NumericalFailure&) {  // I − M11 singular: the loop is not well posed, the boundary itself
    return false;
  }
}

/// The largest α with the augmented loop stable: a bracket by factors of 4 from 1, then 40 geometric bisections
/// (a relative width of 4^(2^-40)).
std::optional<double> stable_up_to(const AmbLoopModels& models, const DynamicUncertaintyStudy& study) {
  double lo = 1, hi = 1;
  if (stable_at(models, study, 1)) {
    while (stable_at(models, study, hi)) {
      lo = hi, hi *= 4;
      if (hi > 1e6) return std::nullopt;
    }
  } else {
    while (!stable_at(models, study, lo)) {
      hi = lo, lo /= 4;
      if (lo < 1e-12) return 0.0;
    }
  }
  for (int k = 0; k < 40; ++k) {
    const double mid = std::sqrt(lo * hi);
    (stable_at(models, study, mid) ? lo : hi) = mid;
  }
  return lo;
}

nlohmann::json outcome_json(const SweepOutcome& s) {
  return {{"levitated", s.levitated},
          {"delevitation_time_s", s.levitated ? nlohmann::json(nullptr) : nlohmann::json(s.delevitation_time_s)},
          {"delevitation_hz", s.delevitation_hz ? nlohmann::json(*s.delevitation_hz) : nlohmann::json(nullptr)},
          {"max_radial_m", std::isfinite(s.max_radial_m) ? nlohmann::json(s.max_radial_m) : nlohmann::json(nullptr)}};
}

}  // namespace

lti::StateSpace augmented_loop(const AmbLoopModels& models, const DynamicUncertaintyStudy& study, double weight_scale) {
  const lti::StateSpace M = close_amb_loop(weighted_loop_models(models, study, weight_scale));
  const auto channels = static_cast<Eigen::Index>(study.channels.size());
  return lti::lft_upper(M, lti::StateSpace::gain(Eigen::MatrixXd::Identity(channels, channels), M.Ts()));  // Δ = 1, all-pass
}

AugmentedSweep augmented_sweep(const amb::SystemParameters& system, const AmbLoopModels& models, const DynamicUncertaintyStudy& study,
                               const AugmentedSweepOptions& o, const jobs::CancellationToken& cancel) {
  check_options(o);
  const lti::StateSpace nominal = close_amb_loop(models);
  if (!lti::is_stable(nominal)) throw NumericalFailure("augmented sweep: the nominal loop is not stable");
  const double rate = 1.0 / models.controller.Ts();
  signals::ChirpOptions c;
  c.amplitude = o.amplitude_m, c.f0_hz = o.f0_hz, c.f1_hz = o.f1_hz, c.timing.duration = o.duration_s, c.timing.rate_hz = rate;
  const Eigen::VectorXd chirp = signals::chirp(c).values.col(0);
  AugmentedSweep r;
  r.weight_scale = o.weight_scale;
  r.description = "linear sine sweep " + format_number(o.amplitude_m) + " m, " + format_number(o.f0_hz) + "–" + format_number(o.f1_hz) +
                  " Hz in " + format_number(o.duration_s) + " s on x and y at point 1; augmented model: the " +
                  to_string(study.subsystem) + "'s weights × " + format_number(o.weight_scale) + " with Δ = 1";

  ExperimentOptions eo = o.experiment;
  eo.rate_hz = rate, eo.cancel = cancel, eo.signals = {"ref_x", "ref_y", "x", "y"};
  if (system.dcm_self_sensing && !eo.dcm) eo.dcm = amb::calibrate_dcm(system);
  const ExperimentRecord run =
      run_experiment(system, {"sweep", r.description, amb::InjectionPoint::Reference, (Eigen::MatrixXd(chirp.size(), 2) << chirp, chirp).finished(), rate}, eo);
  const io::TimeSeries& measured = run.deviations;
  r.simulator.levitated = run.summary.levitated;
  r.simulator.max_radial_m = run.summary.max_radial_m;
  if (!run.summary.levitated) {
    r.simulator.delevitation_time_s = run.summary.delevitation_time - eo.settle_s;
    r.simulator.delevitation_hz = sweep_frequency(o, r.simulator.delevitation_time_s);
  }
  const Eigen::Vector2d centre(run.operating_point(measured.column("x")), run.operating_point(measured.column("y")));

  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(chirp.size(), 4);
  u.col(0) = chirp, u.col(1) = chirp;
  cancel.throw_if_cancelled();
  const Eigen::MatrixXd y_nominal = lti::lsim(nominal, u).y;
  const lti::StateSpace augmented = augmented_loop(models, study, o.weight_scale);
  r.augmented_stable = lti::is_stable(augmented);
  const Eigen::MatrixXd y_augmented = lti::lsim(augmented, u).y;
  r.nominal = lti_outcome(y_nominal, centre, system.retainer_clearance, rate, o);
  r.augmented = lti_outcome(y_augmented, centre, system.retainer_clearance, rate, o);
  cancel.throw_if_cancelled();
  r.stable_up_to_scale = stable_up_to(models, study);

  // The record up to the simulator's end; an unstable augmented response is clipped to ±10 clearances so that
  // the file holds finite numbers (its delevitation is in `augmented`).
  const Eigen::Index n = std::min<Eigen::Index>(measured.samples(), chirp.size());
  const double limit = 10 * system.retainer_clearance;
  r.record = io::layout_of({"ref_x", "ref_y", "x", "y", "x_nominal", "y_nominal", "x_augmented", "y_augmented"},
                           {"m", "m", "m", "m", "m", "m", "m", "m"}, rate);
  r.record.start_time = 0;
  r.record.values.resize(n, 8);
  r.record.values << measured.columns({"ref_x", "ref_y", "x", "y"}).topRows(n), y_nominal.topRows(n),
      y_augmented.topRows(n).unaryExpr([limit](double v) { return std::isfinite(v) ? std::clamp(v, -limit, limit) : limit; });
  return r;
}

nlohmann::json summary_to_json(const AugmentedSweep& s) {
  return {{"weight_scale", s.weight_scale},
          {"stable_up_to_scale", s.stable_up_to_scale ? nlohmann::json(*s.stable_up_to_scale) : nlohmann::json(nullptr)},
          {"augmented_stable", s.augmented_stable},
          {"simulator", outcome_json(s.simulator)},
          {"nominal", outcome_json(s.nominal)},
          {"augmented", outcome_json(s.augmented)},
          {"description", s.description}};
}

}  // namespace ambstudio::pipeline
