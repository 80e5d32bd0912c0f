#include "app/gui/model_properties.hpp"

#include <algorithm>
#include <cmath>

#include <QHeaderView>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "app/common/lti_report.hpp"
#include "core/errors.hpp"

namespace ambstudio::gui {
namespace {

using nlohmann::json;

// What null means in the report depends on the key (infinite norm or margin, no crossover, not SISO):
// the tool tip says where to look.
constexpr const char* kNullText = "—";
constexpr const char* kNullTip = "infinite or not defined (app/README.md, command lti)";

QString scalar_text(const json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return QString::number(v.get<double>(), 'g', 6);
  if (v.is_string()) return QString::fromStdString(v.get<std::string>());
  return kNullText;
}

// A row of scalars (names, a DC-gain row) on one line.
QString row_text(const json& values) {
  QStringList parts;
  for (const auto& v : values) parts << scalar_text(v);
  return parts.join(", ");
}

QString complex_text(const json& pair) {
  const double im = pair[1].get<double>();
  const QString re = QString::number(pair[0].get<double>(), 'g', 6);
  return im == 0 ? re : re + (im < 0 ? " − " : " + ") + QString::number(std::abs(im), 'g', 6) + "j";
}

bool all_scalars(const json& a) {
  return std::all_of(a.begin(), a.end(), [](const json& v) { return !v.is_structured(); });
}

void add_value(QTreeWidgetItem* parent, const QString& key, const json& value);

void add_children(QTreeWidgetItem* item, const QString& key, const json& value) {
  if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it)
      add_value(item, QString::fromStdString(it.key()), it.value());
    return;
  }
  const bool complex_list = key == "poles" || key == "zeros";  // [re, im] pairs
  int index = 0;
  for (const auto& element : value) {
    const QString label = QString::number(++index);
    if (complex_list) new QTreeWidgetItem(item, {label, complex_text(element)});
    else add_value(item, label, element);
  }
}

// One row per key; objects and arrays of structured values get child rows, arrays of scalars one line.
void add_value(QTreeWidgetItem* parent, const QString& key, const json& value) {
  auto* item = new QTreeWidgetItem(parent, {key});
  if (value.is_object() || (value.is_array() && !all_scalars(value))) {
    add_children(item, key, value);
  } else {
    item->setText(1, value.is_array() ? row_text(value) : scalar_text(value));
    item->setToolTip(1, value.is_null() ? kNullTip : item->text(1));
  }
}

}  // namespace

void fill_json_tree(QTreeWidget* tree, const json& object) {
  tree->clear();
  for (auto it = object.begin(); it != object.end(); ++it)
    add_value(tree->invisibleRootItem(), QString::fromStdString(it.key()), it.value());
  tree->expandAll();
  tree->resizeColumnToContents(0);  // keys in full; long values are cut (their tool tip has them)
}

QTreeWidget* json_tree(const json& object, const QString& key_header) {
  auto* tree = new QTreeWidget;
  tree->setColumnCount(2);
  tree->setHeaderLabels({key_header, "value"});
  fill_json_tree(tree, object);
  return tree;
}

ModelPropertiesView::ModelPropertiesView(const lti::StateSpace& model, QWidget* parent)
    : QWidget(parent), tree_(new QTreeWidget) {
  tree_->setColumnCount(2);
  tree_->setHeaderLabels({"property", "value"});
  tree_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(tree_);
  try {
    fill_json_tree(tree_, reports::lti_report(model));
  } catch (const NumericalFailure& e) {
    new QTreeWidgetItem(tree_->invisibleRootItem(), {"error", QString::fromUtf8(e.what())});
  }
}

}  // namespace ambstudio::gui
