#pragma once
// WeightsPanel (Analysis → Uncertainty weights…): what `ambstudio-cli weights` is given — an ETFE file (read
// and checked as soon as it is named), the fitter (lowest-order, thesis, or both as `figure weights` draws
// them), the tolerance in dB, the peak intervals and the highest order. Run hands the task to the window,
// which fits as a job into a new result; changing the tolerance afterwards re-fits that result live
// (retune_requested, a quarter second after the last change), so the ETFE can be watched against the weights
// of both fitters while the tolerance is edited (engine/uncertainty, reference section 4.4.3).
#include <QWidget>
#include <memory>

#include "app/gui/analysis_tasks.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTimer;

namespace ambstudio::gui {

class WeightsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit WeightsPanel(QWidget* parent = nullptr);

  /// The task as set (the ETFE as read; null while it does not read).
  WeightsTask task() const;
  void check();
  QLineEdit* etfe_edit() const { return etfe_; }
  /// "both", "lowest-order", "thesis".
  QComboBox* method_box() const { return method_; }
  QDoubleSpinBox* tolerance_box() const { return tolerance_; }
  QSpinBox* peaks_box() const { return peaks_; }
  QPushButton* run_button() const { return run_; }
  QString problems_text() const;

 Q_SIGNALS:
  void run_requested(const WeightsTask& task);
  /// The settings changed after a run (debounced): re-fit the last result with them.
  void retune_requested(const WeightsTask& task);

 private:
  void read_etfe();
  QLineEdit* etfe_;
  QPushButton* browse_;
  QComboBox* method_;
  QDoubleSpinBox* tolerance_;
  QSpinBox *peaks_, *max_order_;
  QLabel* problems_;
  QPushButton* run_;
  QTimer* retune_;
  std::shared_ptr<const uncertainty::MagnitudeData> data_;
  QString etfe_problem_;
};

}  // namespace ambstudio::gui
