// State-space model files (io/model_file.hpp, JSON through io/json_text.hpp). A parsed model must be
// finite and must round-trip exactly through model_to_json, as the file format promises.
#include <cmath>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "io/model_file.hpp"

namespace {

using ambstudio::lti::StateSpace;

bool same_signals(const std::vector<ambstudio::lti::Signal>& a, const std::vector<ambstudio::lti::Signal>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].name != b[i].name || a[i].unit != b[i].unit) return false;
  return true;
}

bool same(const StateSpace& a, const StateSpace& b) {
  return a.A() == b.A() && a.B() == b.B() && a.C() == b.C() && a.D() == b.D() && a.Ts() == b.Ts() &&
         same_signals(a.inputs(), b.inputs()) && same_signals(a.outputs(), b.outputs()) &&
         same_signals(a.states(), b.states()) && a.meta == b.meta;
}

void check(const StateSpace& s) {
  using ambstudio::fuzz::finding;
  if (!s.A().allFinite() || !s.B().allFinite() || !s.C().allFinite() || !s.D().allFinite())
    finding("parse_model returned a non-finite matrix entry");
  if (!std::isfinite(s.Ts()) || s.Ts() < 0) finding("parse_model returned a sample time that is not 0 or positive");
  std::optional<StateSpace> again;
  ambstudio::fuzz::expect_documented(
      [&] { again = ambstudio::io::parse_model(ambstudio::io::model_to_json(s), "again"); });
  if (!again || !same(s, *again)) finding("the model does not round-trip through model_to_json");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<StateSpace> s;
  if (ambstudio::fuzz::expect_documented([&] { s = ambstudio::io::parse_model(text, "fuzz.json"); })) check(*s);
  return 0;
}
