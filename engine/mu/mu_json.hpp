#pragma once
// The μ result file (format "ambstudio.mu/1", README "Result file"): the sweep's points and peak, the
// verification, the exact margin where computed. Written by `ambstudio-cli mu --out` and read by
// `figure mu` and the GUI.
#include <nlohmann/json.hpp>
#include <optional>

#include "mu/exact_margin.hpp"
#include "mu/mu_sweep.hpp"

namespace ambstudio::mu {

/// A complex matrix as rows of [re, im] pairs.
nlohmann::json complex_matrix_json(const Eigen::MatrixXcd& m);

nlohmann::json sweep_json(const MuSweep& sweep, const BlockStructure& blocks, const std::optional<ExactMargin>& exact);

/// What `mu` and the GUI's μ dock compute for a loop: the sweep and, where the structure allows
/// (has_exact_margin), the exact margin, as the result file's JSON.
nlohmann::json mu_study_json(const lti::StateSpace& M, const BlockStructure& blocks, const MuSweepOptions& options,
                             MuSweep* sweep = nullptr);

/// The parts a figure needs, read back with checks (InvalidInput naming the field).
struct MuCurves {
  std::vector<double> frequency_hz, upper, lower;
  /// With dithering (section 5.2.1; empty otherwise): the dithered μ's lower bound per frequency, and ε.
  std::vector<double> dithered_lower;
  double dither = 0;
  double peak_upper = 0, peak_frequency_hz = 0, margin = 0;
  std::optional<double> exact_margin;
  std::string blocks;
};
MuCurves read_mu_curves(const nlohmann::json& j, const std::string& where);

}  // namespace ambstudio::mu
