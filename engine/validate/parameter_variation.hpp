#pragma once
// The parameters a nonlinear Monte Carlo study varies (`--vary kd=±50%,kp=±20%`): system keys of
// engine/amb, each drawn uniformly in nominal·(1 ± P) (reference section 5.2: "variability of 80 % in the
// value of K_D").
#include <cstdint>
#include <string>
#include <vector>

namespace ambstudio::validate {

struct ParameterVariation {
  std::string key;      ///< a number key of the system (amb::parameter_catalogue), e.g. "kd"
  double relative = 0;  ///< P: the value is drawn in nominal·[1 − P, 1 + P], 0 < P < 1
};

/// Parses "KEY=±P%,KEY=±P%,…": KEY a number key of amb::parameter_catalogue() or one of the reference's
/// names K_P, K_I, K_D (the PID gains kp, ki, kd, shared by both axes); ± may be written +-; P a number
/// with 0 < P < 100. Throws InvalidInput naming the item ("--vary item 2 'kx=±5%'") and what was expected:
/// an unknown key (listing the number keys), a malformed item, P out of range, a key given twice.
std::vector<ParameterVariation> parse_variations(const std::string& text);

/// The j-th uniform number in [0, 1) of the trial whose seed is `trial_seed`: the top 53 bits of
/// jobs::task_seed(trial_seed, j) (SplitMix64). A trial's draws depend on its seed alone.
double trial_uniform(std::uint64_t trial_seed, std::uint64_t j);

}  // namespace ambstudio::validate
