#pragma once
// The record of a run: which columns are recorded (recorded_signals(), in the requested order) and where
// each is read from, the 1 MHz samples filtered and decimated on the fly to the output rate
// (spectral/streaming_decimator.hpp) and streamed to the sink. The plant's outputs and the coil voltages
// are evaluated only if a recorded column needs them.
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "amb/dcm_estimator.hpp"
#include "amb/simulator.hpp"
#include "spectral/streaming_decimator.hpp"

namespace ambstudio::amb {

class SignalRecorder {
 public:
  /// Where the run holds its discrete signals; the recorder reads them at every sample.
  struct HeldSignals {
    const Eigen::Vector2d* reference;          ///< position references [m]
    const Eigen::Vector2d* command;            ///< current commands [A]
    const Eigen::Vector4d* current_reference;  ///< coil current references [A]
    const Eigen::Vector4d* duty;
    const DcmEstimator* dcm;
  };
  /// Selects `names` (empty = all) of the system's signals. Throws InvalidInput for unknown or repeated names.
  SignalRecorder(const SystemParameters& p, const std::vector<std::string>& names, double output_rate_hz,
                 const HeldSignals& held);

  const io::TimeSeries& layout() const { return layout_; }
  bool needs_outputs() const { return needs_outputs_; }
  bool needs_voltages() const { return needs_voltages_; }

  /// Begins the record: samples come at base_rate_hz and are decimated by `factor`.
  void start(double base_rate_hz, int factor, SignalSink& sink);
  /// The sample's state (to be filled before push()); the fluxes are needed only with the outputs.
  PlantState& state() { return state_; }
  void set_voltage(const Eigen::Vector4d& v) { voltage_ = v; }
  const Eigen::Vector4d& voltage() const { return voltage_; }
  void set_outputs(const PlantOutputs& out) { outputs_ << out.current, out.magnetic.force, out.magnetic.flux_density; }
  /// Records the sample.
  void push();
  void finish() { decimator_->finish(); }
  long written() const { return decimator_->written(); }
  double max_radial_m() const { return std::sqrt(max_radial_squared_); }  ///< of the 1 MHz samples

 private:
  void require_finite(const double* row) const;
  const double* source_of(const RecordedSignal& signal, const HeldSignals& held) const;

  io::TimeSeries layout_;
  std::vector<const double*> sources_;
  PlantState state_ = PlantState::Zero();
  Eigen::Vector4d voltage_ = Eigen::Vector4d::Zero();
  Eigen::Matrix<double, kMagnets + 2 + kPoles, 1> outputs_ = Eigen::Matrix<double, kMagnets + 2 + kPoles, 1>::Zero();
  std::vector<double> row_;
  bool needs_outputs_ = false, needs_voltages_ = false;
  double max_radial_squared_ = 0;
  std::unique_ptr<spectral::StreamingDecimator> decimator_;
};

}  // namespace ambstudio::amb
