#pragma once
// ModelPropertiesView: the read-only LTI properties of a model (stability, poles, zeros, DC gain, norms,
// SISO margins) as a tree, built from reports::lti_report — the JSON of `ambstudio-cli lti` — so the GUI
// and the command line show the same numbers. Meant to sit beside the model's Bode plot.
#include <QWidget>
#include <nlohmann/json.hpp>

#include "lti/state_space.hpp"

class QTreeWidget;

namespace ambstudio::gui {

/// Shows a JSON object as a two-column tree (key, value): objects and arrays of structured values as child
/// rows, arrays of scalars on one line, [re, im] pairs under "poles" and "zeros" as complex numbers.
void fill_json_tree(QTreeWidget* tree, const nlohmann::json& object);
/// A new two-column tree (headers `key_header`, "value") showing `object` as fill_json_tree does.
QTreeWidget* json_tree(const nlohmann::json& object, const QString& key_header);

class ModelPropertiesView : public QWidget {
  Q_OBJECT
 public:
  /// Computes the report of `model` at once (fast for the models the GUI opens); a numerical failure is
  /// shown in the tree instead of the numbers rather than thrown, so the Bode plot still opens.
  explicit ModelPropertiesView(const lti::StateSpace& model, QWidget* parent = nullptr);

  QTreeWidget* tree() const { return tree_; }

 private:
  QTreeWidget* tree_;
};

}  // namespace ambstudio::gui
