#include "app/gui/project_file.hpp"

#include <filesystem>
#include <set>

#include "amb/system_parameters.hpp"
#include "app/gui/analysis_tasks.hpp"
#include "core/errors.hpp"
#include "fagraph/graph_json.hpp"
#include "io/atomic_file.hpp"
#include "io/json_text.hpp"
#include "io/mat_file.hpp"
#include "io/model_file.hpp"

namespace ambstudio::gui {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kind_key(EntryKind kind) {
  switch (kind) {
    case EntryKind::System: return "systems";
    case EntryKind::DataSet: return "data";
    case EntryKind::Model: return "models";
    case EntryKind::Simulation:
    case EntryKind::Graph:
    case EntryKind::Analysis: return "results";
  }
  return "results";
}
// The kind field of a result ("results" holds simulations, frequency-amplitude graphs and analyses).
const char* result_kind(EntryKind kind) {
  return kind == EntryKind::Graph ? "fagraph" : kind == EntryKind::Analysis ? "analysis" : "simulation";
}

fs::path records_folder(const std::string& project) {
  const fs::path p(project);
  return p.parent_path() / (p.stem().string() + ".data");
}

// A record as .mat, or as .csv (lossless too) when a name is no MATLAB identifier. Returns the file name.
std::string write_record(const fs::path& folder, int index, const io::TimeSeries& record) {
  const std::string stem = "record_" + std::to_string(index);
  try {
    io::write_mat((folder / (stem + ".mat")).string(), record);
    return stem + ".mat";
  } catch (const InvalidInput&) {
    io::write_time_series((folder / (stem + ".csv")).string(), record);
    return stem + ".csv";
  }
}

json entry_json(const ProjectEntry& e, bool open, const fs::path& folder, int& records) {
  json j = {{"name", e.name.toStdString()}, {"source", e.source.toStdString()}, {"open", open}};
  if (e.kind == EntryKind::System) j["overrides"] = e.overrides;
  if (e.kind == EntryKind::DataSet) j["inputs"] = e.inputs, j["outputs"] = e.outputs;
  if (e.model) j["model"] = json::parse(io::model_to_json(*e.model));
  if (e.kind == EntryKind::Simulation) {
    j["kind"] = result_kind(e.kind);
    j["request"] = e.request;
    j["summary"] = e.summary;
    j["retainer_clearance_m"] = e.retainer_clearance_m;
  }
  if (e.kind == EntryKind::Graph) j["kind"] = result_kind(e.kind), j["graph"] = e.summary;
  if (e.kind == EntryKind::Analysis) j["kind"] = result_kind(e.kind), j["analysis"] = e.summary;
  if (e.record) j["record"] = folder.filename().string() + "/" + write_record(folder, ++records, *e.record);
  return j;
}

std::string text_of(const json& j, const char* key, const std::string& where) {
  require(j.contains(key) && j[key].is_string(), where, std::string("expected a text \"") + key + "\"");
  return j[key].get<std::string>();
}

ProjectEntry entry_from_json(EntryKind kind, const json& j, const fs::path& base, const std::string& where) {
  require(j.is_object(), where, "expected an object");
  ProjectEntry e;
  e.kind = kind;
  e.name = QString::fromStdString(text_of(j, "name", where));
  e.source = QString::fromStdString(text_of(j, "source", where));
  if (kind == EntryKind::System) {
    require(j.contains("overrides") && j["overrides"].is_object(), where, "expected an object \"overrides\"");
    for (const auto& [key, value] : j["overrides"].items()) {
      require(value.is_string(), where + ": override '" + key + "'", "expected a text value");
      e.overrides[key] = value.get<std::string>();
    }
    amb::load_system(e.source.toStdString(), e.overrides);  // the system and its edits must still load
  }
  if (kind == EntryKind::Model) {
    require(j.contains("model"), where, "expected the \"model\"");
    e.model = std::make_shared<lti::StateSpace>(io::parse_model(j["model"].dump(), where + ": model"));
  }
  if (kind == EntryKind::Graph) {
    require(j.contains("graph") && j["graph"].is_object(), where, "expected an object \"graph\"");
    fagraph::graph_rows_from_json(j["graph"], where + ": graph");  // the rows a view draws must read
    e.summary = j["graph"];
  }
  if (kind == EntryKind::Analysis) {
    require(j.contains("analysis") && j["analysis"].is_object(), where, "expected an object \"analysis\"");
    check_analysis_result(j["analysis"], where + ": analysis");  // the result its view draws must read
    e.summary = j["analysis"];
  }
  if (kind == EntryKind::Simulation) {
    require(j.contains("summary") && j["summary"].is_object(), where, "expected an object \"summary\"");
    e.request = j.value("request", json::object());
    e.summary = j["summary"];
    e.retainer_clearance_m = j.value("retainer_clearance_m", 0.0);
  }
  if (kind == EntryKind::DataSet) {
    for (const char* role : {"inputs", "outputs"}) {
      const json& names = j.value(role, json::array());
      require(names.is_array(), where, std::string("\"") + role + "\" must be an array of signal names");
      for (const json& n : names) {
        require(n.is_string(), where, std::string("\"") + role + "\" must be an array of signal names");
        (std::string(role) == "inputs" ? e.inputs : e.outputs).push_back(n.get<std::string>());
      }
    }
  }
  if (j.contains("record")) {
    const fs::path record = base / text_of(j, "record", where);
    e.record = std::make_shared<io::TimeSeries>(io::read_time_series(record.string()));
  }
  require(kind == EntryKind::System || kind == EntryKind::Model || kind == EntryKind::Graph ||
              kind == EntryKind::Analysis || e.record,
          where,
          "expected a \"record\"");
  for (const auto* names : {&e.inputs, &e.outputs})
    for (const std::string& n : *names) e.record->column(n);  // each role names a signal of the record
  return e;
}

}  // namespace

void save_project(const std::string& path, const ProjectContents& contents) {
  require(io::extension_of(path) == "ambproj", path, "a project file ends in .ambproj");
  const fs::path folder = records_folder(path);
  std::error_code ec;
  fs::create_directories(folder, ec);
  require(!ec, folder.string(), "cannot create the folder for the project's records (" + ec.message() + ")");
  json doc = {{"format", kProjectFormat}, {"version", kProjectVersion}};
  for (EntryKind kind : kAllEntryKinds) doc[kind_key(kind)] = json::array();
  int records = 0;
  for (std::size_t k = 0; k < contents.entries.size(); ++k) {
    const ProjectEntry& e = contents.entries[k];
    doc[kind_key(e.kind)].push_back(entry_json(e, k < contents.open.size() && contents.open[k], folder, records));
  }
  io::write_text_atomically(path, doc.dump(2) + "\n");
  // Records of an earlier save that this one does not name.
  std::set<std::string> used;
  for (const char* key : {"systems", "data", "models", "results"})
    for (const json& j : doc[key])
      if (j.contains("record")) used.insert(fs::path(j["record"].get<std::string>()).filename().string());
  for (const auto& file : fs::directory_iterator(folder, ec)) {
    const std::string name = file.path().filename().string();
    if (name.rfind("record_", 0) == 0 && !used.count(name)) fs::remove(file.path(), ec);
  }
}

ProjectContents load_project(const std::string& path) {
  const json doc = io::parse_json_text(io::read_text_file(path), path);
  require(doc.is_object() && doc.value("format", "") == kProjectFormat, path,
          std::string("not an AMB Studio project (expected \"format\": \"") + kProjectFormat + "\")");
  require(doc.value("version", 0) == kProjectVersion, path,
          "project version " + doc.value("version", json()).dump() + " is not supported (expected " +
              std::to_string(kProjectVersion) + ")");
  const fs::path base = fs::path(path).parent_path();
  ProjectContents contents;
  for (EntryKind kind : kAllEntryKinds) {
    const json& list = doc.value(kind_key(kind), json::array());
    require(list.is_array(), path, std::string("\"") + kind_key(kind) + "\" must be an array");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string where = path + ": " + kind_key(kind) + "[" + std::to_string(k) + "]";
      if (std::string(kind_key(kind)) == "results") {
        const std::string result = list[k].is_object() ? list[k].value("kind", "") : "";
        require(result == "simulation" || result == "fagraph" || result == "analysis", where,
                "expected \"kind\": \"simulation\", \"fagraph\" or \"analysis\"");
        if (result != result_kind(kind)) continue;  // read with its own kind
      }
      contents.entries.push_back(entry_from_json(kind, list[k], base, where));
      contents.open.push_back(list[k].value("open", false));
    }
  }
  return contents;
}

}  // namespace ambstudio::gui
