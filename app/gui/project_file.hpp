#pragma once
// The project file: a versioned JSON document (written atomically) that holds the project's systems with
// their parameter edits, its data sets, models and simulation results, and which of them have an open view.
// Models and summaries are in the JSON; recorded samples go beside it, one .mat file each (a .csv where a
// signal name is not a MATLAB identifier), in the folder "<project stem>.data". Format: app/README.md.
#include <string>
#include <vector>

#include "app/gui/project_model.hpp"

namespace ambstudio::gui {

constexpr const char* kProjectFormat = "ambstudio-project";
constexpr int kProjectVersion = 1;

struct ProjectContents {
  std::vector<ProjectEntry> entries;  ///< in tree order within each kind
  std::vector<bool> open;             ///< per entry: its view was open
};

/// Writes the records, then the JSON; records of an earlier save that are no longer used are removed.
/// Throws InvalidInput naming the file for anything that cannot be written.
void save_project(const std::string& path, const ProjectContents& contents);
/// Reads and checks the whole project (every system loads with its edits, every model and record reads)
/// before returning it. Throws InvalidInput naming the file and entry.
ProjectContents load_project(const std::string& path);

}  // namespace ambstudio::gui
