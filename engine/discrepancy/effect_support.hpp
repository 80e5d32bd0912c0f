#pragma once
// What the effect classes share (effects.cpp, effects_dynamic.cpp): the wording of a finding, the residual's
// normalisation and least squares over the scored rows, signal names, and the factories of the classes that
// live in effects_dynamic.cpp (for effect_library()). Internal to engine/discrepancy.
#include <Eigen/Dense>
#include <memory>
#include <string>
#include "discrepancy/effect.hpp"

namespace ambstudio::discrepancy::support {

std::string num(double v);  ///< 3 significant digits
/// "what = value beyond ±threshold" (or within).
std::string finding(const std::string& what, double value, double threshold);
/// Standard deviation of each column (1 for a constant one): the residual's normalisation.
Eigen::VectorXd spreads(const Eigen::MatrixXd& y);
/// Least squares y ≈ X θ over the rows after `skip`.
Eigen::VectorXd least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, Eigen::Index skip);
std::string output_name(const FitContext& c, int i);
std::string input_name(const FitContext& c, int j);
/// Adds each output's peak input cross-correlation to the findings; plausible when one is significant.
bool any_input_correlation(const ResidualSignature& s, Evidence& e);

std::unique_ptr<Effect> make_resonance();
std::unique_ptr<Effect> make_hysteresis();
std::unique_ptr<Effect> make_cross_coupling();
std::unique_ptr<Effect> make_time_variation();

}  // namespace ambstudio::discrepancy::support
