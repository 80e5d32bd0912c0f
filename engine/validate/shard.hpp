#pragma once
// Shards of a Monte Carlo study (past one machine: a Slurm array job, GNU parallel): shard K of N owns a
// contiguous range of the study's trials, and every trial draws from its own seed, so the shards together
// hold exactly the trials of the whole study (engine/validate/README.md, "Sharding").
#include <cstdint>
#include <string>

namespace ambstudio::validate {

/// Shard `index` (1-based) of `count`. The whole study is shard 1 of 1.
struct Shard {
  std::uint64_t index = 1;
  std::uint64_t count = 1;

  bool whole() const { return count == 1; }
  /// The trials [first_trial, end_trial) of a study of `trials` trials: ⌊(index − 1)·trials/count⌋ to
  /// ⌊index·trials/count⌋ (sizes differ by at most one).
  std::uint64_t first_trial(std::uint64_t trials) const;
  std::uint64_t end_trial(std::uint64_t trials) const;
  /// "K/N".
  std::string text() const;
};

/// The most trials a study may have: every trial is kept in the result (about 100 bytes of JSON each).
inline constexpr std::uint64_t kMaxTrials = 10'000'000;

/// Parses "K/N" (whole numbers, 1 ≤ K ≤ N). Throws InvalidInput naming `where` and what was expected.
Shard parse_shard(const std::string& text, const std::string& where = "--shard");

/// Throws InvalidInput unless a study of `trials` trials can be cut into `shard.count` non-empty shards.
void require_shard_fits(const Shard& shard, std::uint64_t trials, const std::string& where = "--shard");

}  // namespace ambstudio::validate
