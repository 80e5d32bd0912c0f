#pragma once
// ProjectModel: what a project holds — systems (a bundled system or system file, plus the user's parameter
// edits), data sets, models and results — as the main window's tree. Each entry has a stable id; the entry
// owns its data (a model, a recorded time series), and deleting the entry frees it.
#include <QStandardItemModel>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "ident/diagnostics.hpp"
#include "ident/identify.hpp"
#include "ident/validation.hpp"
#include "io/time_series.hpp"
#include "lti/state_space.hpp"

namespace ambstudio::gui {

/// Analysis: a robustness analysis (μ, uncertainty weights, Monte Carlo) whose result is JSON with a "format".
enum class EntryKind { System, DataSet, Model, Simulation, Graph, Analysis };
/// Every kind, in the order the project tree and file list them.
inline constexpr EntryKind kAllEntryKinds[] = {EntryKind::System, EntryKind::DataSet, EntryKind::Model,
                                               EntryKind::Simulation, EntryKind::Graph, EntryKind::Analysis};

/// What an identification run leaves beside its model, for its diagnostics view (not saved in the project
/// file: a reopened model shows its Bode view).
struct IdentificationOutcome {
  ident::IdentificationResult result;
  ident::IdentificationData validation;  ///< the data it was validated on
  ident::IdentificationDiagnostics diagnostics;  ///< ident::diagnose on the validation data, as the CLI writes them
};

struct ProjectEntry {
  EntryKind kind = EntryKind::System;
  QString name;
  /// System: bundled name or system file; DataSet and Model: the file it came from (empty if none).
  QString source;
  std::map<std::string, std::string> overrides;      ///< System: the user's parameter edits (key → value text)
  std::shared_ptr<const lti::StateSpace> model;      ///< Model
  std::shared_ptr<const io::TimeSeries> record;      ///< DataSet, Simulation: the samples
  std::vector<std::string> inputs, outputs;          ///< DataSet: the signals' roles, as chosen on import
  nlohmann::json request;                            ///< Simulation: amb::to_json of the request that made it
  /// Simulation: amb::summary_to_json; Graph: fagraph::graph_to_json; Analysis: the result, with its "format"
  /// (ambstudio.mu/1, ambstudio.weight-study/1, ambstudio.montecarlo/1; analysis_tasks.hpp).
  nlohmann::json summary;
  double retainer_clearance_m = 0;                   ///< Simulation: radius of the retainer circle in the orbit
  std::shared_ptr<const IdentificationOutcome> identification;  ///< Model: how it was identified, if it was
};

class ProjectModel : public QStandardItemModel {
  Q_OBJECT
 public:
  /// The tree's top-level rows, in this order.
  enum class Category { Systems, Data, Models, Results };
  static constexpr int kIdRole = Qt::UserRole + 1;

  explicit ProjectModel(QObject* parent = nullptr);

  /// Adds `entry` under its category (its name made unique there) and returns its id.
  int add(ProjectEntry entry);
  /// The entry with `id`, or nullptr.
  const ProjectEntry* entry(int id) const;
  /// Replaces the overrides of system `id`.
  void set_overrides(int id, std::map<std::string, std::string> overrides);
  /// Replaces the summary of entry `id` (an analysis re-run with other settings).
  void set_summary(int id, nlohmann::json summary);
  void rename(int id, const QString& name);
  /// Deletes the entry and its data.
  void remove(int id);
  /// Deletes every entry.
  void clear_entries();
  /// The ids of one kind, in tree order.
  std::vector<int> ids(EntryKind kind) const;
  /// The tree index of entry `id` (invalid if there is none).
  QModelIndex index_of(int id) const;
  /// The id of the entry at `index`, or 0 for a category row or an invalid index.
  int id_at(const QModelIndex& index) const;
  QStandardItem* category_item(Category category) const;
  /// Bytes of recorded samples held by all entries (each record counted once).
  std::size_t held_bytes() const;
  /// A name not yet used by an entry of `kind`: `base`, else "base (2)", "base (3)", …
  QString unique_name(EntryKind kind, const QString& base) const;

 Q_SIGNALS:
  void entry_changed(int id);
  void entry_removed(int id);

 private:
  QStandardItem* item_of(int id) const;
  std::map<int, ProjectEntry> entries_;
  int next_id_ = 1;
};

ProjectModel::Category category_of(EntryKind kind);
/// The workspace key of entry `id`'s view ("entry:ID"), and the entry of such a key (0 for any other key).
QString view_key(int id);
int entry_of_view_key(const QString& key);

}  // namespace ambstudio::gui
