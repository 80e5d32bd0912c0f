#pragma once
// The JSON form of a frequency-amplitude graph ("format": "ambstudio.fagraph/1", engine/fagraph/README.md):
// the file `ambstudio-cli fagraph --out` writes and `figure fagraph --from` reads, and the CLI's summary.
#include <nlohmann/json.hpp>
#include <string>

#include "fagraph/frequency_amplitude_graph.hpp"

namespace ambstudio::fagraph {

inline constexpr const char* kGraphFormat = "ambstudio.fagraph/1";

/// rows [{amplitude, f_ab, f_bc, f_d (Hz, null = not reached), sweep_f_max, end_frequency, t_ab, t_bc, t_d,
/// median_y_m, periods, largest_gradient_change_m, largest_period_ratio, max_radial_m}], consistent,
/// consistency {tolerance_hz, issues […]}, and how it was obtained (system, point, axis, sweep, detection,
/// wave_size, record_rate_hz, seed, wall_s, simulated_s).
nlohmann::json graph_to_json(const FrequencyAmplitudeGraph& graph);

/// The rows of a graph file (what a figure needs), checking the format. Throws InvalidInput naming `where`
/// and the field.
struct GraphFileRows {
  int point = 1;  ///< injection point: the amplitude's unit (1: m, 2: A)
  std::vector<BoundaryRow> rows;
};
GraphFileRows graph_rows_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace ambstudio::fagraph
