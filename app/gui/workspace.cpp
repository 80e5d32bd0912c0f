#include "app/gui/workspace.hpp"

#include <QMdiSubWindow>
#include <QVariant>

namespace ambstudio::gui {
namespace {
constexpr const char* kKeyProperty = "ambstudio_view_key";
}

Workspace::Workspace(QWidget* parent) : QMdiArea(parent) {
  setDocumentMode(true);
  setTabsClosable(true);
  setTabsMovable(true);
  // With scroll bars the area's minimum size no longer grows with its views' (QMdiArea::minimumSizeHint adds
  // the views' only without them): tiling many views must not push the window off the screen.
  setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  setVerticalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  set_tabbed(true);
}

QMdiSubWindow* Workspace::window_of(const QString& key) const {
  for (QMdiSubWindow* w : subWindowList())
    if (w->property(kKeyProperty).toString() == key) return w;
  return nullptr;
}

QWidget* Workspace::open_view(const QString& key, const QString& title, const std::function<QWidget*()>& make) {
  if (QMdiSubWindow* w = window_of(key)) {
    setActiveSubWindow(w);
    return w->widget();
  }
  QWidget* widget = make();
  QMdiSubWindow* w = addSubWindow(widget);
  w->setAttribute(Qt::WA_DeleteOnClose);  // closing a view frees what it draws
  w->setProperty(kKeyProperty, key);
  w->setWindowTitle(title);
  // As a tab the view fills the area (Qt leaves a view added after a closed one at its own size otherwise).
  if (tabbed()) w->showMaximized();
  else w->show(), tileSubWindows();
  setActiveSubWindow(w);
  return widget;
}

QWidget* Workspace::view(const QString& key) const {
  QMdiSubWindow* w = window_of(key);
  return w ? w->widget() : nullptr;
}

void Workspace::close_view(const QString& key) {
  if (QMdiSubWindow* w = window_of(key)) {
    removeSubWindow(w);
    delete w;
  }
}

void Workspace::set_title(const QString& key, const QString& title) {
  if (QMdiSubWindow* w = window_of(key)) w->setWindowTitle(title);
}

QStringList Workspace::open_keys() const {
  QStringList keys;
  for (QMdiSubWindow* w : subWindowList(QMdiArea::CreationOrder)) keys << w->property(kKeyProperty).toString();
  return keys;
}

QWidget* Workspace::current_view() const {
  QMdiSubWindow* w = currentSubWindow();
  return w ? w->widget() : nullptr;
}

QString Workspace::current_key() const {
  QMdiSubWindow* w = currentSubWindow();
  return w ? w->property(kKeyProperty).toString() : QString();
}

void Workspace::set_tabbed(bool tabbed) {
  setViewMode(tabbed ? QMdiArea::TabbedView : QMdiArea::SubWindowView);
  for (QMdiSubWindow* w : subWindowList()) tabbed ? w->showMaximized() : w->showNormal();
  if (!tabbed) tileSubWindows();
}

}  // namespace ambstudio::gui
