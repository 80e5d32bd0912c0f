#pragma once
// ProjectModel: the project tree of the main window — systems, data sets, models and results, each
// item carrying the path of the file behind it.
#include <QStandardItemModel>

namespace ambstudio::gui {

class ProjectModel : public QStandardItemModel {
  Q_OBJECT
 public:
  enum class Category { Systems, Data, Models, Results };
  static constexpr int kPathRole = Qt::UserRole + 1;

  explicit ProjectModel(QObject* parent = nullptr);
  /// Adds an entry under a category and returns it.
  QStandardItem* add_entry(Category category, const QString& label, const QString& path);
  QStandardItem* category_item(Category category) const;
};

}  // namespace ambstudio::gui
