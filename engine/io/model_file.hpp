#pragma once
// State-space model files (DESIGN.md "File formats"):
//   { "kind": "state_space", "format": 1, "Ts": 0 or seconds, "A": [[…]], "B", "C", "D",
//     "inputs": [names], "outputs": [names], "states": [names],
//     "input_units", "output_units", "state_units" (optional), "meta": {string: string} }
// Numbers are written in the shortest form that reads back bit-exactly, so files round-trip exactly.
#include <string>

#include "lti/state_space.hpp"

namespace ambstudio::io {

/// Throws InvalidInput naming the file and field (and row) for any malformed or inconsistent content.
lti::StateSpace read_model(const std::string& path);
lti::StateSpace parse_model(const std::string& json_text, const std::string& where);

void write_model(const std::string& path, const lti::StateSpace& sys);
std::string model_to_json(const lti::StateSpace& sys);

}  // namespace ambstudio::io
