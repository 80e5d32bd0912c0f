#include "app/gui/project_model.hpp"

#include <set>

namespace ambstudio::gui {

ProjectModel::Category category_of(EntryKind kind) {
  switch (kind) {
    case EntryKind::System: return ProjectModel::Category::Systems;
    case EntryKind::DataSet: return ProjectModel::Category::Data;
    case EntryKind::Model: return ProjectModel::Category::Models;
    case EntryKind::Simulation:
    case EntryKind::Graph:
    case EntryKind::Analysis: return ProjectModel::Category::Results;
  }
  return ProjectModel::Category::Results;
}

QString view_key(int id) { return QString("entry:%1").arg(id); }

int entry_of_view_key(const QString& key) { return key.startsWith("entry:") ? key.mid(6).toInt() : 0; }

ProjectModel::ProjectModel(QObject* parent) : QStandardItemModel(parent) {
  setHorizontalHeaderLabels({"Project"});
  for (const char* name : {"Systems", "Data", "Models", "Results"}) {
    auto* item = new QStandardItem(name);
    item->setEditable(false);
    appendRow(item);
  }
}

QStandardItem* ProjectModel::category_item(Category c) const { return item(static_cast<int>(c)); }

QString ProjectModel::unique_name(EntryKind kind, const QString& base) const {
  std::set<QString> used;
  for (const auto& [id, e] : entries_)
    if (e.kind == kind) used.insert(e.name);
  QString name = base;
  for (int k = 2; used.count(name); ++k) name = QString("%1 (%2)").arg(base).arg(k);
  return name;
}

int ProjectModel::add(ProjectEntry entry) {
  const int id = next_id_++;
  entry.name = unique_name(entry.kind, entry.name);
  auto* item = new QStandardItem(entry.name);
  item->setEditable(false);
  item->setData(id, kIdRole);
  item->setToolTip(entry.source.isEmpty() ? entry.name : entry.source);
  if (entry.kind == EntryKind::Simulation || entry.kind == EntryKind::Graph)
    item->setToolTip(QString::fromStdString(entry.summary.dump(2)).left(4000));
  const EntryKind kind = entry.kind;
  entries_.emplace(id, std::move(entry));  // before the row appears: its listeners look the entry up
  category_item(category_of(kind))->appendRow(item);
  return id;
}

const ProjectEntry* ProjectModel::entry(int id) const {
  const auto it = entries_.find(id);
  return it == entries_.end() ? nullptr : &it->second;
}

QStandardItem* ProjectModel::item_of(int id) const {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return nullptr;
  QStandardItem* category = category_item(category_of(it->second.kind));
  for (int r = 0; r < category->rowCount(); ++r)
    if (category->child(r)->data(kIdRole).toInt() == id) return category->child(r);
  return nullptr;
}

void ProjectModel::set_overrides(int id, std::map<std::string, std::string> overrides) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return;
  it->second.overrides = std::move(overrides);
  Q_EMIT entry_changed(id);
}

void ProjectModel::set_summary(int id, nlohmann::json summary) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return;
  it->second.summary = std::move(summary);
  Q_EMIT entry_changed(id);
}

void ProjectModel::rename(int id, const QString& name) {
  const auto it = entries_.find(id);
  if (it == entries_.end() || name.trimmed().isEmpty() || name == it->second.name) return;
  it->second.name = unique_name(it->second.kind, name.trimmed());
  item_of(id)->setText(it->second.name);
  Q_EMIT entry_changed(id);
}

void ProjectModel::remove(int id) {
  QStandardItem* item = item_of(id);
  if (!item) return;
  Q_EMIT entry_removed(id);  // views close while the entry still exists
  item->parent()->removeRow(item->row());
  entries_.erase(id);
}

void ProjectModel::clear_entries() {
  std::vector<int> all;
  for (const auto& [id, e] : entries_) all.push_back(id);
  for (int id : all) remove(id);
}

std::vector<int> ProjectModel::ids(EntryKind kind) const {
  std::vector<int> out;
  QStandardItem* category = category_item(category_of(kind));
  for (int r = 0; r < category->rowCount(); ++r) {
    const int id = category->child(r)->data(kIdRole).toInt();
    if (entries_.at(id).kind == kind) out.push_back(id);  // Results holds simulations and graphs
  }
  return out;
}

QModelIndex ProjectModel::index_of(int id) const {
  QStandardItem* item = item_of(id);
  return item ? item->index() : QModelIndex();
}

int ProjectModel::id_at(const QModelIndex& index) const { return index.isValid() ? index.data(kIdRole).toInt() : 0; }

std::size_t ProjectModel::held_bytes() const {
  std::set<const io::TimeSeries*> counted;
  std::size_t bytes = 0;
  for (const auto& [id, e] : entries_)
    if (e.record && counted.insert(e.record.get()).second) bytes += sizeof(double) * std::size_t(e.record->values.size());
  return bytes;
}

}  // namespace ambstudio::gui
