#pragma once
// The data and model choosers every analysis panel shares (identification, "Is this data LTI?", residual →
// effect): the project's records and models listed alike, and a record's default signal roles.
#include <QComboBox>
#include <QLineEdit>
#include <QString>
#include <string>
#include <vector>

#include "app/gui/project_model.hpp"

namespace ambstudio::gui {

/// Lists the project's data sets, then simulations (their records) in `data`, and, when `model` is given,
/// `none_label` then the project's models in it; each choice is kept where it still exists, without
/// signals. True when the chosen data is no longer the one chosen before (its roles need taking again).
bool list_data_and_models(const ProjectModel& project, QComboBox* data, QComboBox* model = nullptr,
                          const QString& none_label = QString());

/// The default roles of a record: a data set's as imported (with none given on import, the import dialog's
/// first guess: the first signal in, the others out); a simulation's loop inputs u_x, u_y and positions x, y.
void show_default_roles(const ProjectEntry* entry, QLineEdit* inputs, QLineEdit* outputs);

/// What is wrong with a choice of record and signal roles before a run, "" if nothing: no record, no input or
/// no output named, or a name the record does not have ("Inputs: the data has no signal “q”").
QString signal_choice_problem(const ProjectEntry* entry, const std::vector<std::string>& inputs,
                              const std::vector<std::string>& outputs);

}  // namespace ambstudio::gui
