#pragma once
// DataImportDialog: imports a measured time series (CSV or .mat) as a project data set. It previews the
// first rows, lets the user give each column its role — time, input, output or ignored — and the sampling
// rate where there is no time column, and checks the choice as it is made (a non-uniform time column, no
// output chosen) before OK is enabled. Inputs and outputs are what identification and the residual analyses
// take by default.
#include <QDialog>
#include <vector>

#include "io/time_series.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace ambstudio::gui {

class DataImportDialog : public QDialog {
  Q_OBJECT
 public:
  enum class Role { Ignore, Time, Input, Output };
  /// Reads `path` (throws InvalidInput for an unreadable or ill-formed file).
  explicit DataImportDialog(const QString& path, QWidget* parent = nullptr);

  void set_role(int column, Role role);
  Role role(int column) const;
  QDoubleSpinBox* rate_box() const { return rate_; }
  QPushButton* ok_button() const { return ok_; }
  QString problems_text() const;
  QTableWidget* preview() const { return preview_; }
  /// The data set as chosen: the input and output columns (inputs first), the rate from the time column or
  /// the rate box. Throws InvalidInput when the choice has a problem.
  io::TimeSeries data_set() const;
  std::vector<std::string> inputs() const;
  std::vector<std::string> outputs() const;

 private:
  void check();
  std::vector<std::string> columns_with(Role role) const;
  io::TimeSeries all_;  ///< every column as a signal
  QTableWidget* preview_;
  std::vector<QComboBox*> roles_;
  QDoubleSpinBox* rate_;
  QLabel* problems_;
  QPushButton* ok_;
};

}  // namespace ambstudio::gui
