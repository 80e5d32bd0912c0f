#pragma once
// The reference's benchmark μ problem (appendix C; example 6.4 of Phillips & Nagle): unity feedback of
// K·G_P(z), G_P(z) = (0.368 z + 0.264)/(z² − 1.368 z + 0.368), T = 1 s (C.1), stable for 0 < K < 2.39.
// K is a real parametric uncertainty (4.1) about the midpoint of that interval, K = K₀(1 + δ), K₀ = 1.195,
// |δ| ≤ 1. Pulling δ out of the loop (u = K₀e + w, w = δ z, z = K₀e) leaves M = −K₀G/(1 + K₀G), seen by δ.
// μ(M) reaches 1 at two boundaries: K → 2.39 at the phase crossover (≈ 1.32 rad/s), and K → 0 at DC,
// where the plant's integrator makes M → −1.
#include <string>

#include "lti/state_space.hpp"
#include "mu/block_structure.hpp"

namespace ambstudio::mu {

/// A loop with real parameters pulled out as δ_i: p_i = nominal_i (1 + δ_i), |δ_i| ≤ 1 (4.1).
struct ParametricStudy {
  std::string name;
  lti::StateSpace M = lti::StateSpace::gain(Eigen::MatrixXd::Zero(1, 1));  ///< the N11 system the δ see
  BlockStructure blocks;
  std::vector<std::string> parameters;  ///< one per block
  std::vector<double> nominal;          ///< p_i at δ = 0
  std::string description;
  double fmin_hz = 1e-3, fmax_hz = 1e3;  ///< the study's frequency grid
};

/// "K may vary by ±100 % about 1.195 (0 < K < 2.39)" for each parameter: the margin in the user's units.
std::string margin_in_units(const ParametricStudy& study, double margin);

ParametricStudy appendix_c_study();

/// The closed loop K·G_P with unity negative feedback, for checks that do not go through μ.
lti::StateSpace appendix_c_closed_loop(double K);

}  // namespace ambstudio::mu
