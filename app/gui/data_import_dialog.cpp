#include "app/gui/data_import_dialog.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "app/gui/form_problems.hpp"
#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::gui {
namespace {

constexpr int kPreviewRows = 50;

// Every column as a signal, whatever its name: roles are the user's choice here.
io::TimeSeries read_every_column(const QString& path) {
  io::ReadOptions options;
  options.time_column = "";
  options.rate_hz = 1.0;
  return io::read_time_series(path.toStdString(), options);
}

// A first guess the user corrects: "t" or "time" is the time; the first other column an input, the rest outputs.
DataImportDialog::Role guessed_role(const std::string& name, bool& input_taken) {
  if (name == "t" || name == "time") return DataImportDialog::Role::Time;
  if (!input_taken) return input_taken = true, DataImportDialog::Role::Input;
  return DataImportDialog::Role::Output;
}

}  // namespace

DataImportDialog::DataImportDialog(const QString& path, QWidget* parent)
    : QDialog(parent), all_(read_every_column(path)), preview_(new QTableWidget), rate_(new QDoubleSpinBox),
      problems_(new_problem_label()), ok_(nullptr) {
  setWindowTitle("Import data: " + path);
  const int columns = int(all_.names.size());
  const int rows = int(std::min<Eigen::Index>(kPreviewRows, all_.samples()));
  preview_->setColumnCount(columns);
  preview_->setRowCount(rows + 1);  // row 0: the roles
  QStringList header;
  for (const auto& n : all_.names) header << QString::fromStdString(n);
  preview_->setHorizontalHeaderLabels(header);
  QStringList row_labels{"role"};
  for (int r = 0; r < rows; ++r) row_labels << QString::number(r + 1);
  preview_->setVerticalHeaderLabels(row_labels);
  bool input_taken = false;
  for (int c = 0; c < columns; ++c) {
    auto* role = new QComboBox;
    role->addItems({"ignore", "time", "input", "output"});
    role->setCurrentIndex(int(guessed_role(all_.names[c], input_taken)));
    connect(role, qOverload<int>(&QComboBox::currentIndexChanged), this, &DataImportDialog::check);
    preview_->setCellWidget(0, c, role);
    roles_.push_back(role);
    for (int r = 0; r < rows; ++r) {
      auto* item = new QTableWidgetItem(QString::fromStdString(format_number(all_.values(r, c), 8)));
      item->setFlags(Qt::ItemIsEnabled);
      preview_->setItem(r + 1, c, item);
    }
  }
  preview_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  rate_->setRange(1e-6, 1e9), rate_->setDecimals(9), rate_->setValue(1000), rate_->setSuffix(" Hz");
  rate_->setToolTip("Sampling rate, for a file without a time column");
  connect(rate_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &DataImportDialog::check);
  auto* info = new QLabel(QString("%1 samples, %2 columns; the first %3 rows:").arg(all_.samples()).arg(columns).arg(rows));
  auto* form = new QFormLayout;
  form->addRow("Sampling rate", rate_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(info);
  layout->addWidget(preview_);
  layout->addLayout(form);
  layout->addWidget(problems_);
  layout->addWidget(buttons);
  resize(720, 520);
  check();
}

void DataImportDialog::set_role(int column, Role r) { roles_.at(column)->setCurrentIndex(int(r)); }

DataImportDialog::Role DataImportDialog::role(int column) const { return Role(roles_.at(column)->currentIndex()); }

std::vector<std::string> DataImportDialog::columns_with(Role r) const {
  std::vector<std::string> out;
  for (std::size_t c = 0; c < roles_.size(); ++c)
    if (role(int(c)) == r) out.push_back(all_.names[c]);
  return out;
}

std::vector<std::string> DataImportDialog::inputs() const { return columns_with(Role::Input); }
std::vector<std::string> DataImportDialog::outputs() const { return columns_with(Role::Output); }

io::TimeSeries DataImportDialog::data_set() const {
  const std::vector<std::string> times = columns_with(Role::Time);
  require(times.size() <= 1, "time", "choose at most one time column");
  std::vector<std::string> chosen = inputs();
  for (const auto& o : outputs()) chosen.push_back(o);
  require(!outputs().empty(), "columns", "choose at least one output column");
  io::TimeSeries ts;
  ts.names = chosen;
  for (const auto& name : chosen) ts.units.push_back(all_.units.empty() ? "" : all_.unit(name));
  ts.values = all_.columns(chosen);
  if (times.empty()) {
    ts.sample_rate_hz = rate_->value();
  } else {
    const Eigen::VectorXd t = all_.signal(times[0]);
    ts.sample_rate_hz = io::uniform_rate_of(std::vector<double>(t.data(), t.data() + t.size()), "time column '" + times[0] + "'");
    ts.start_time = t(0);
  }
  return ts;
}

QString DataImportDialog::problems_text() const { return problems_->text(); }

void DataImportDialog::check() {
  QString problem;
  try {
    data_set();
  } catch (const InvalidInput& e) {
    problem = QString::fromStdString(e.what());
  }
  rate_->setEnabled(columns_with(Role::Time).empty());
  show_problem(problems_, problem);
  ok_->setEnabled(problem.isEmpty());
}

}  // namespace ambstudio::gui
