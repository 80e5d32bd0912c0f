#pragma once
// Workspace: the main window's central area, where result views live — as tabs or tiled side by side (the
// user's choice, View menu). Each view has a key (the project item it shows); opening a key again brings
// its view to the front instead of making a second one.
#include <QMdiArea>
#include <functional>

namespace ambstudio::gui {

class Workspace : public QMdiArea {
  Q_OBJECT
 public:
  explicit Workspace(QWidget* parent = nullptr);

  /// Shows the view of `key`: focuses it if open, otherwise takes `make()`'s widget as a new view titled `title`.
  QWidget* open_view(const QString& key, const QString& title, const std::function<QWidget*()>& make);
  /// The view of `key`, or nullptr.
  QWidget* view(const QString& key) const;
  /// Closes the view of `key`, if open.
  void close_view(const QString& key);
  void set_title(const QString& key, const QString& title);
  /// Keys of the open views, in creation order.
  QStringList open_keys() const;
  int view_count() const { return subWindowList().size(); }
  /// The view in front, or nullptr.
  QWidget* current_view() const;
  QString current_key() const;

  void set_tabbed(bool tabbed);
  bool tabbed() const { return viewMode() == QMdiArea::TabbedView; }

 private:
  class QMdiSubWindow* window_of(const QString& key) const;
};

}  // namespace ambstudio::gui
