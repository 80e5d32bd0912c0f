#include "pipeline/amb_experiment.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace ambstudio::pipeline {

Eigen::MatrixXd square_orbit(double amplitude, double frequency_hz, const signals::Timing& timing) {
  signals::RectangularOptions o;
  o.amplitude = amplitude, o.frequency_hz = frequency_hz, o.timing = timing, o.square_orbit = true;
  return signals::rectangular(o).values;
}

Eigen::MatrixXd multisine_pair(double amplitude, double f0_hz, double f1_hz, const signals::Timing& timing, std::uint64_t seed) {
  signals::MultisineOptions o;
  o.amplitude = amplitude, o.f0_hz = f0_hz, o.f1_hz = f1_hz, o.timing = timing, o.seed = seed;
  const Eigen::VectorXd x = signals::multisine(o).values.col(0);
  o.seed = seed + 1;
  const Eigen::VectorXd y = signals::multisine(o).values.col(0);
  Eigen::MatrixXd m(x.size(), 2);
  m << x, y;
  return m;
}

amb::SimulationOptions injection_options(const Eigen::MatrixXd& injection, const AmbExperiment& e,
                                         const ExperimentOptions& o) {
  amb::SimulationOptions s;
  s.injection = injection;
  s.injection_rate_hz = e.excitation_rate_hz;
  s.point = e.point;
  s.axis = amb::InjectionAxis::XY;
  s.duration = static_cast<double>(injection.rows()) / e.excitation_rate_hz;
  s.output_rate_hz = o.rate_hz;
  s.signals = o.signals;
  s.dcm = o.dcm;
  s.cancel = o.cancel;
  return s;
}

ExperimentRecord run_experiment(const amb::SystemParameters& system, const AmbExperiment& e, const ExperimentOptions& o) {
  const std::string where = "experiment '" + e.name + "'";
  require(e.excitation.cols() == 2 && e.excitation.rows() > 0 && e.excitation.allFinite(), where,
          "expected a two-channel (x, y) excitation of finite values");
  require(e.excitation_rate_hz > 0 && o.rate_hz > 0, where, "rates must be positive");
  const auto lead_in = static_cast<Eigen::Index>(std::lround(o.settle_s * e.excitation_rate_hz));
  const auto quiet = static_cast<Eigen::Index>(std::lround(o.settle_s * o.rate_hz));
  require(quiet >= 2, where, "the settling lead-in must hold at least two recorded samples");

  Eigen::MatrixXd injection = Eigen::MatrixXd::Zero(lead_in + e.excitation.rows(), 2);
  injection.bottomRows(e.excitation.rows()) = e.excitation;
  const amb::SimulationOptions s = injection_options(injection, e, o);
  amb::TimeSeriesSink sink;
  ExperimentRecord r;
  r.summary = amb::simulate(system, s, sink);
  io::TimeSeries record = sink.take_record();
  require(record.samples() > quiet, where, "the run ended before the excitation started");
  // The lead-in's second half: the loop has settled from the simulator's start at the centre.
  r.operating_point = record.values.middleRows(quiet / 2, quiet - quiet / 2).colwise().mean().transpose();
  r.deviations = record;
  r.deviations.values = record.values.bottomRows(record.samples() - quiet).rowwise() - r.operating_point.transpose();
  r.deviations.start_time = record.start_time + static_cast<double>(quiet) / o.rate_hz;
  return r;
}

}  // namespace ambstudio::pipeline
