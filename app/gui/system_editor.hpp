#pragma once
// SystemEditor: the parameters of one project system as an editable table — name with its unit, value and the
// range the model is meant for (amb::parameter_catalogue) — with effect switches as check boxes. A value is checked
// as it is entered; an accepted edit is one undoable step on the window's QUndoStack and changes the
// system's overrides in the project, which the next simulation of that system uses.
#include <QString>
#include <QWidget>
#include <string>

#include "amb/system_parameters.hpp"

class QTableWidget;
class QUndoStack;
class QLabel;

namespace ambstudio::gui {

class ProjectModel;

/// "bias_current" → "Bias current": a parameter key for a person (the key stays in the tool tip).
QString friendly_name(const std::string& key);

class SystemEditor : public QWidget {
  Q_OBJECT
 public:
  SystemEditor(ProjectModel* project, int system_id, QUndoStack* undo, QWidget* parent = nullptr);

  /// Enters `text` as the value of `key`, as a user typing it would; returns false (and shows why) if it is
  /// refused.
  bool edit(const std::string& key, const QString& text);
  /// The value shown for `key`.
  QString value_text(const std::string& key) const;
  QString problem_text() const;
  QTableWidget* table() const { return table_; }

 private:
  void refresh();
  int row_of(const std::string& key) const;
  std::string key_of(int row) const;
  bool is_switch(int row) const;
  std::string shown_text(const amb::SystemParameters& p, const std::string& key) const;
  ProjectModel* project_;
  int id_;
  QUndoStack* undo_;
  QTableWidget* table_;
  QLabel* problem_;
  bool refreshing_ = false;
};

}  // namespace ambstudio::gui
