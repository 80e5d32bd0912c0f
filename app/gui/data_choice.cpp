#include "app/gui/data_choice.hpp"

#include <QSignalBlocker>
#include <QStringList>
#include <algorithm>

namespace ambstudio::gui {

bool list_data_and_models(const ProjectModel& project, QComboBox* data, QComboBox* model, const QString& none_label) {
  const int chosen_data = data->currentData().toInt(), chosen_model = model ? model->currentData().toInt() : 0;
  const QSignalBlocker block_data(data);
  data->clear();
  for (EntryKind kind : {EntryKind::DataSet, EntryKind::Simulation})
    for (int id : project.ids(kind)) {
      data->addItem(project.entry(id)->name, id);
      if (id == chosen_data) data->setCurrentIndex(data->count() - 1);
    }
  if (model) {
    const QSignalBlocker block_model(model);
    model->clear();
    model->addItem(none_label, 0);
    for (int id : project.ids(EntryKind::Model))
      if (project.entry(id)->model) {
        model->addItem(project.entry(id)->name, id);
        if (id == chosen_model) model->setCurrentIndex(model->count() - 1);
      }
  }
  return data->currentData().toInt() != chosen_data;
}

void show_default_roles(const ProjectEntry* e, QLineEdit* inputs, QLineEdit* outputs) {
  std::vector<std::string> in, out;
  if (e && e->kind == EntryKind::DataSet) in = e->inputs, out = e->outputs;
  if (e && e->kind == EntryKind::DataSet && in.empty() && out.empty() && e->record && !e->record->names.empty()) {
    in = {e->record->names.front()};
    out.assign(e->record->names.begin() + 1, e->record->names.end());
  }
  if (e && e->kind == EntryKind::Simulation) in = {"u_x", "u_y"}, out = {"x", "y"};
  const auto join = [](const std::vector<std::string>& v) {
    QStringList l;
    for (const std::string& s : v) l << QString::fromStdString(s);
    return l.join(", ");
  };
  inputs->setText(join(in));
  outputs->setText(join(out));
}

QString signal_choice_problem(const ProjectEntry* e, const std::vector<std::string>& in,
                              const std::vector<std::string>& out) {
  if (!e || !e->record) return "Data: import a data set or run a simulation first";
  if (in.empty()) return "Inputs: name at least one signal";
  if (out.empty()) return "Outputs: name at least one signal";
  for (const auto* names : {&in, &out})
    for (const std::string& n : *names)
      if (std::find(e->record->names.begin(), e->record->names.end(), n) == e->record->names.end())
        return QString("%1: the data has no signal \u201c%2\u201d").arg(names == &in ? "Inputs" : "Outputs",
                                                                        QString::fromStdString(n));
  return QString();
}

}  // namespace ambstudio::gui
