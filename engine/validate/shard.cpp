#include "validate/shard.hpp"

#include <charconv>

#include "core/errors.hpp"

namespace ambstudio::validate {
namespace {

// Digits only ("+3", "-1", " 2" and overflow refused).
bool parse_whole(const std::string& s, std::uint64_t& v) {
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && error == std::errc() && end == s.data() + s.size();
}

}  // namespace

std::uint64_t Shard::first_trial(std::uint64_t trials) const { return (index - 1) * trials / count; }
std::uint64_t Shard::end_trial(std::uint64_t trials) const { return index * trials / count; }

std::string Shard::text() const {
  std::string s = std::to_string(index);
  s += '/';
  s += std::to_string(count);
  return s;
}

Shard parse_shard(const std::string& text, const std::string& where) {
  const std::string at = where + " '" + text + "'";
  const auto slash = text.find('/');
  Shard s;
  require(slash != std::string::npos && parse_whole(text.substr(0, slash), s.index) &&
              parse_whole(text.substr(slash + 1), s.count),
          at, "expected K/N with whole numbers K and N, e.g. 3/8 (shard 3 of 8)");
  require(s.count >= 1 && s.count <= kMaxTrials, at, "the number of shards N must lie in 1 … " + std::to_string(kMaxTrials));
  require(s.index >= 1 && s.index <= s.count, at, "the shard K must lie in 1 … N (" + std::to_string(s.count) + ")");
  return s;
}

void require_shard_fits(const Shard& shard, std::uint64_t trials, const std::string& where) {
  require(shard.count <= trials, where + " '" + shard.text() + "'",
          "a study of " + std::to_string(trials) + " trials has at most " + std::to_string(trials) +
              " shards (one trial each)");
}

}  // namespace ambstudio::validate
