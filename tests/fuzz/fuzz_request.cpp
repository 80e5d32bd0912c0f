// Simulation requests (amb/simulation_request.hpp) in both their forms: the input as a JSON request and,
// line by line, as key=value items. A parsed request must survive the round trip through its JSON text
// (to_json, dump, parse, from_json) unchanged, since the GUI and scripts store requests that way. Only
// the parsers are fuzzed: problems() loads systems and builds excitations, which the other targets cover.
#include <string>
#include <vector>

#include "amb/simulation_request.hpp"
#include "fuzz_support.hpp"
#include "io/json_text.hpp"

namespace {

using ambstudio::amb::SimulationRequest;

void check_round_trip(const SimulationRequest& r) {
  const std::string text = to_json(r).dump();
  SimulationRequest again;
  const bool read_back = ambstudio::fuzz::expect_documented([&] {
    again = ambstudio::amb::simulation_request_from_json(ambstudio::io::parse_json_text(text, "again"), "again");
  });
  if (!read_back || to_json(again).dump() != text) ambstudio::fuzz::finding("the request does not round-trip: " + text);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  for (std::size_t b = 0; b <= text.size();) {
    const std::size_t e = std::min(text.find('\n', b), text.size());
    lines.push_back(text.substr(b, e - b));
    b = e + 1;
  }
  return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  SimulationRequest r;
  if (ambstudio::fuzz::expect_documented([&] {
        r = ambstudio::amb::simulation_request_from_json(ambstudio::io::parse_json_text(text, "fuzz.json"),
                                                         "fuzz.json");
      }))
    check_round_trip(r);
  if (ambstudio::fuzz::expect_documented(
          [&] { r = ambstudio::amb::simulation_request_from_key_values(lines_of(text), "fuzz"); }))
    check_round_trip(r);
  return 0;
}
