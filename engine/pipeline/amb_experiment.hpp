#pragma once
// One closed-loop experiment on the nonlinear simulator, as identification needs it (reference section
// 5.1.1, direct closed-loop identification): the loop first settles with no excitation, which gives the
// operating point (the PID integrators' gravity current, the DCM estimate's rest value); then the
// excitation runs and the record, at the control rate, is returned as deviations from that point. The
// deviations are what an LTI model of the loop describes; subtracting the operating point is not
// detrending (section 3.4 warns against removing the data's means, which differ from it).
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "amb/simulator.hpp"
#include "io/time_series.hpp"
#include "jobs/cancellation.hpp"
#include "signals/excitation.hpp"

namespace ambstudio::pipeline {

/// What is injected where: two channels (x, y) in the SI units of the point (m at 1, A at 2).
struct AmbExperiment {
  std::string name;         ///< "estimation", "a", "b", "c"
  std::string description;  ///< what the excitation is, for reports
  amb::InjectionPoint point = amb::InjectionPoint::ControllerOutput;
  Eigen::MatrixXd excitation;  ///< samples × 2
  double excitation_rate_hz = 10000;
};

struct ExperimentOptions {
  double settle_s = 0.2;          ///< quiet lead-in; its second half gives the operating point
  double rate_hz = 10000;         ///< recorded rate (the bundled systems' control frequency)
  std::vector<std::string> signals;  ///< recorded signals (names of amb::recorded_signals)
  std::optional<amb::DcmCalibration> dcm;  ///< reused across experiments (calibrated once)
  jobs::CancellationToken cancel;
};

struct ExperimentRecord {
  io::TimeSeries deviations;        ///< the excitation's span, operating point subtracted
  Eigen::VectorXd operating_point;  ///< per recorded signal: its mean over the settled lead-in
  amb::SimulationSummary summary;   ///< levitated, delevitation_time (from the lead-in's start), …
};

/// A square orbit (a rectangular wave on x, y a quarter period behind) of `amplitude` at `frequency_hz` (section
/// 5.1.1's estimation signal), samples × 2.
Eigen::MatrixXd square_orbit(double amplitude, double frequency_hz, const signals::Timing& timing);

/// Independent random-phase multisines on x and y (seeds `seed`, `seed` + 1), samples × 2.
Eigen::MatrixXd multisine_pair(double amplitude, double f0_hz, double f1_hz, const signals::Timing& timing, std::uint64_t seed);

/// The simulator's options for injecting `injection` (samples × 2, at the experiment's rate and point, on x
/// and y) from the simulator's start and recording as `options` asks.
amb::SimulationOptions injection_options(const Eigen::MatrixXd& injection, const AmbExperiment& experiment,
                                         const ExperimentOptions& options);

/// Runs `experiment` on `system`. InvalidInput for an excitation that is not two channels of finite values or
/// a lead-in too short to hold a sample.
ExperimentRecord run_experiment(const amb::SystemParameters& system, const AmbExperiment& experiment,
                                const ExperimentOptions& options);

}  // namespace ambstudio::pipeline
