#include "amb/signal_recorder.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::amb {

// Where a recorded signal's value is held during a run.
const double* SignalRecorder::source_of(const RecordedSignal& signal, const HeldSignals& held) const {
  switch (signal.source) {
    case SignalSource::RotorState: return state_.data() + kMagnets + signal.index;  // after the fluxes
    case SignalSource::Reference: return held.reference->data() + signal.index;
    case SignalSource::CurrentCommand: return held.command->data() + signal.index;
    case SignalSource::CurrentReference: return held.current_reference->data() + signal.index;
    case SignalSource::CoilVoltage: return voltage_.data() + signal.index;
    case SignalSource::Duty: return held.duty->data() + signal.index;
    case SignalSource::DcmEstimate:
      return signal.index == 0 ? held.dcm->i_max() : signal.index == 1 ? held.dcm->b_hat() : held.dcm->y_dcm();
    case SignalSource::PlantOutput: return outputs_.data() + signal.index;
  }
  return nullptr;
}

SignalRecorder::SignalRecorder(const SystemParameters& p, const std::vector<std::string>& names, double output_rate_hz,
                               const HeldSignals& held)
    : layout_(io::layout_of({}, {}, output_rate_hz)) {
  const std::vector<RecordedSignal>& all = recorded_signals(p);
  std::vector<const RecordedSignal*> selected;
  if (names.empty())
    for (const RecordedSignal& s : all) selected.push_back(&s);
  for (const std::string& n : names) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const RecordedSignal& s) { return s.name == n; });
    if (it == all.end()) {
      std::string known;
      for (const auto& a : all) known += (known.empty() ? "" : ", ") + a.name;
      require(false, "simulation signals", "no signal named '" + n + "' (expected one of " + known + ")");
    }
    require(std::count(names.begin(), names.end(), n) == 1, "simulation signals", "'" + n + "' is selected twice");
    selected.push_back(&*it);
  }
  for (const RecordedSignal* s : selected) {
    layout_.names.push_back(s->name), layout_.units.push_back(s->unit);
    sources_.push_back(source_of(*s, held));
    needs_outputs_ = needs_outputs_ || s->source == SignalSource::PlantOutput;
    needs_voltages_ = needs_voltages_ || s->source == SignalSource::CoilVoltage;
  }
  needs_voltages_ = needs_voltages_ || needs_outputs_;  // the outputs depend on the voltages (eddy branch)
  row_.resize(sources_.size());
}

void SignalRecorder::start(double base_rate_hz, int factor, SignalSink& sink) {
  decimator_ = std::make_unique<spectral::StreamingDecimator>(
      static_cast<int>(layout_.names.size()), base_rate_hz, factor, [this, &sink](const double* row) {
        require_finite(row);
        sink.write(row);
      });
  sink.begin(layout_);
}

// The record's non-finite guard: a NaN or Inf in any signal (a force, a flux density) ends the run as a
// numerical failure naming the signal and the time, before a sink sees it.
void SignalRecorder::require_finite(const double* row) const {
  for (std::size_t k = 0; k < layout_.names.size(); ++k) {
    if (std::isfinite(row[k])) continue;
    const double t = double(decimator_->written()) / layout_.sample_rate_hz;
    throw NumericalFailure("the simulation diverged: signal '" + layout_.names[k] + "' is " + format_number(row[k]) +
                           " at t = " + format_number(t) + " s; the parameters are outside what the model resolves");
  }
}

void SignalRecorder::push() {
  for (std::size_t k = 0; k < sources_.size(); ++k) row_[k] = *sources_[k];
  max_radial_squared_ = std::max(max_radial_squared_, radial_squared(state_));
  decimator_->push(row_.data());
}

}  // namespace ambstudio::amb
