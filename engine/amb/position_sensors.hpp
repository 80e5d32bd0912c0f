#pragma once
// The two position sensors of the sensed axes (a part of the simulated loop): reading =
// (1 + gain error)·position(t − delay) + offset + noise, the delay kept as a line of 1 MHz samples and the
// noise white and seeded (SystemParameters' undeclared-effect keys).
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <deque>
#include <random>

#include "amb/magnetic_plant.hpp"
#include "amb/system_parameters.hpp"

namespace ambstudio::amb {

class PositionSensors {
 public:
  /// sample_rate_hz: the rate of sample(), the simulator's 1 MHz record.
  PositionSensors(const SystemParameters& p, double sample_rate_hz, std::uint64_t seed)
      : gain_error_(p.sensor_gain_error), offset_m_(p.sensor_offset), noise_m_(p.sensor_noise),
        delay_samples_(std::lround(p.sensor_delay * sample_rate_hz)), rng_(seed) {}

  /// The readings (x, y) [m] for the rotor state s now.
  Eigen::Vector2d reading(const PlantState& s) {
    // The delay line holds at most delay + 1 samples, so its front is the sample `delay` ago (or the oldest).
    const Eigen::Vector2d pos = delay_samples_ > 0 && !history_.empty() ? history_.front() : Eigen::Vector2d(position(s));
    Eigen::Vector2d r = (1 + gain_error_) * pos + Eigen::Vector2d::Constant(offset_m_);
    if (noise_m_ > 0) r += noise_m_ * Eigen::Vector2d(normal_(rng_), normal_(rng_));
    return r;
  }
  /// One sample of the delay line (at sample_rate_hz).
  void sample(const PlantState& s) {
    if (delay_samples_ <= 0) return;
    history_.emplace_back(position(s));
    if (history_.size() > std::size_t(delay_samples_) + 1) history_.pop_front();
  }

 private:
  double gain_error_, offset_m_, noise_m_;
  long delay_samples_;
  std::deque<Eigen::Vector2d> history_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

}  // namespace ambstudio::amb
