#include "app/gui/project_model.hpp"

namespace ambstudio::gui {

ProjectModel::ProjectModel(QObject* parent) : QStandardItemModel(parent) {
  setHorizontalHeaderLabels({"Project"});
  for (const char* name : {"Systems", "Data", "Models", "Results"}) {
    auto* item = new QStandardItem(name);
    item->setEditable(false);
    appendRow(item);
  }
}

QStandardItem* ProjectModel::category_item(Category c) const { return item(static_cast<int>(c)); }

QStandardItem* ProjectModel::add_entry(Category c, const QString& label, const QString& path) {
  auto* entry = new QStandardItem(label);
  entry->setEditable(false);
  entry->setData(path, kPathRole);
  entry->setToolTip(path);
  category_item(c)->appendRow(entry);
  return entry;
}

}  // namespace ambstudio::gui
