#include "app/gui/system_editor.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>

#include "amb/system_parameters.hpp"
#include "app/gui/form_problems.hpp"
#include "app/gui/project_model.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::gui {
namespace {

enum Column { kName, kValue, kRange };
constexpr int kKeyRole = Qt::UserRole, kSwitchRole = Qt::UserRole + 1;  ///< on the name column

// One parameter edit of one system: redo sets the new override, undo restores the one before (or none).
class SetParameter : public QUndoCommand {
 public:
  SetParameter(ProjectModel* project, int id, std::string key, std::string value)
      : project_(project), id_(id), key_(std::move(key)), value_(std::move(value)) {
    const ProjectEntry* e = project_->entry(id_);
    const auto it = e->overrides.find(key_);
    if (it != e->overrides.end()) before_ = it->second, had_before_ = true;
    setText(QString("set %1 of %2 to %3").arg(friendly_name(key_), e->name, QString::fromStdString(value_)));
  }
  void redo() override { set(true, value_); }
  void undo() override { set(had_before_, before_); }

 private:
  void set(bool present, const std::string& value) {
    const ProjectEntry* e = project_->entry(id_);
    if (!e) return;  // the system was deleted since
    auto overrides = e->overrides;
    if (present) overrides[key_] = value;
    else overrides.erase(key_);
    project_->set_overrides(id_, overrides);
  }
  ProjectModel* project_;
  int id_;
  std::string key_, value_, before_;
  bool had_before_ = false;
};

}  // namespace

QString friendly_name(const std::string& key) {
  QString s = QString::fromStdString(key).replace('_', ' ');
  if (!s.isEmpty()) s[0] = s[0].toUpper();
  return s;
}

SystemEditor::SystemEditor(ProjectModel* project, int system_id, QUndoStack* undo, QWidget* parent)
    : QWidget(parent), project_(project), id_(system_id), undo_(undo), table_(new QTableWidget), problem_(new_problem_label()) {
  const auto& catalogue = amb::parameter_catalogue();
  table_->setColumnCount(3);
  table_->setRowCount(int(catalogue.size()));
  table_->setHorizontalHeaderLabels({"Parameter", "Value", "Range"});
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(kName, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  for (int r = 0; r < int(catalogue.size()); ++r) {
    const amb::ParameterInfo& info = catalogue[r];
    auto fixed = [](const QString& text) {
      auto* item = new QTableWidgetItem(text);
      item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      return item;
    };
    const QString unit = info.unit.empty() || info.unit == "1" ? QString() : " [" + QString::fromStdString(info.unit) + "]";
    QTableWidgetItem* name = fixed(friendly_name(info.key) + unit);
    name->setToolTip(QString::fromStdString(info.key + ": " + info.description));
    name->setData(kKeyRole, QString::fromStdString(info.key));
    name->setData(kSwitchRole, info.is_switch);
    table_->setItem(r, kName, name);
    auto* value = new QTableWidgetItem;
    value->setFlags(info.is_switch ? (value->flags() | Qt::ItemIsUserCheckable) & ~Qt::ItemIsEditable
                                   : value->flags() & ~Qt::ItemIsUserCheckable);
    table_->setItem(r, kValue, value);
    table_->setItem(r, kRange, fixed(info.is_switch ? "on / off"
                                                     : QString::fromStdString(format_number(info.minimum) + " … " +
                                                                              format_number(info.maximum)) + unit));
  }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(problem_);
  layout->addWidget(table_);
  connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (refreshing_ || item->column() != kValue) return;
    const std::string key = key_of(item->row());
    if (!edit(key, value_text(key))) refresh();
  });
  connect(project_, &ProjectModel::entry_changed, this, [this](int id) {
    if (id == id_) refresh();
  });
  refresh();
}

std::string SystemEditor::key_of(int row) const { return table_->item(row, kName)->data(kKeyRole).toString().toStdString(); }

bool SystemEditor::is_switch(int row) const { return table_->item(row, kName)->data(kSwitchRole).toBool(); }

int SystemEditor::row_of(const std::string& key) const {
  for (int r = 0; r < table_->rowCount(); ++r)
    if (key_of(r) == key) return r;
  return -1;
}

bool SystemEditor::edit(const std::string& key, const QString& text) {
  const ProjectEntry* e = project_->entry(id_);
  if (!e || row_of(key) < 0) return false;
  const std::string value = text.trimmed().toStdString();
  // The whole system with this edit must load: the key's range and the constraints between keys.
  auto overrides = e->overrides;
  overrides[key] = value;
  amb::SystemParameters edited;
  try {
    edited = amb::load_system(e->source.toStdString(), overrides);
  } catch (const InvalidInput& error) {
    show_problem(problem_, QString("%1: %2").arg(friendly_name(key), QString::fromStdString(error.what())));
    return false;
  }
  show_problem(problem_, {});
  // The table shows the typed text already; an edit is a step only if it changes the system's value
  // ("3.0" for 3 is none).
  if (shown_text(edited, key) != shown_text(amb::load_system(e->source.toStdString(), e->overrides), key))
    undo_->push(new SetParameter(project_, id_, key, value));
  else refresh();
  return true;
}

// The value of `key` in system `p`, as the table shows it.
std::string SystemEditor::shown_text(const amb::SystemParameters& p, const std::string& key) const {
  return is_switch(row_of(key)) ? (amb::switch_value(p, key) ? "true" : "false") : format_number(amb::number_value(p, key), 10);
}

QString SystemEditor::value_text(const std::string& key) const {
  const int r = row_of(key);
  if (r < 0) return {};
  const QTableWidgetItem* v = table_->item(r, kValue);
  if (is_switch(r)) return v->checkState() == Qt::Checked ? "true" : "false";
  return v->text();
}

QString SystemEditor::problem_text() const { return problem_->isHidden() ? QString() : problem_->text(); }

// Values of the system as loaded with its overrides; edited keys in bold.
void SystemEditor::refresh() {
  const ProjectEntry* e = project_->entry(id_);
  if (!e) return;
  refreshing_ = true;
  const amb::SystemParameters p = amb::load_system(e->source.toStdString(), e->overrides);
  for (int r = 0; r < table_->rowCount(); ++r) {
    const std::string key = key_of(r);
    QTableWidgetItem* v = table_->item(r, kValue);
    if (is_switch(r)) v->setCheckState(amb::switch_value(p, key) ? Qt::Checked : Qt::Unchecked);
    else v->setText(QString::fromStdString(shown_text(p, key)));
    QFont font = v->font();
    font.setBold(e->overrides.count(key) > 0);
    v->setFont(font);
  }
  refreshing_ = false;
}

}  // namespace ambstudio::gui
