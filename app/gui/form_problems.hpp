#pragma once
// How every dialog and panel shows what is wrong with its input: a red, word-wrapped line of problems under
// the form (hidden while there are none), and the fields concerned outlined in the same red.
#include <QLabel>
#include <QString>

namespace ambstudio::gui {

/// A label for the form's problems, hidden until there is one.
inline QLabel* new_problem_label() {
  auto* label = new QLabel;
  label->setWordWrap(true);
  label->setStyleSheet("color: #b00020");
  label->hide();
  return label;
}

/// Shows `problem` (hides the label for an empty one).
inline void show_problem(QLabel* label, const QString& problem) {
  label->setText(problem);
  label->setVisible(!problem.isEmpty());
}

/// Outlines `field` in the problem colour, or clears the outline.
inline void mark_field(QWidget* field, bool marked) { field->setStyleSheet(marked ? "border: 2px solid #b00020" : ""); }

}  // namespace ambstudio::gui
