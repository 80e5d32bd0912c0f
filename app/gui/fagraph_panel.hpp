#pragma once
// FagraphPanel (Analysis → Frequency-amplitude graph…): what the graph of section 3.2.3 is computed for — a
// project system (with its parameter edits), the injection point and axis, the amplitudes (µm at the
// reference, mA at the controller output), the highest sweep frequency, ζ of step 6 and the wave size of
// step 7 (engine/fagraph/README.md). Checked as the user types; Run hands the engine's GraphOptions to the
// window, which runs the sweeps as a job and fills the graph row by row.
#include <QWidget>

#include "fagraph/frequency_amplitude_graph.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace ambstudio::gui {

class ProjectModel;

class FagraphPanel : public QWidget {
  Q_OBJECT
 public:
  explicit FagraphPanel(ProjectModel* project, QWidget* parent = nullptr);

  /// The options as set (amplitudes in SI units). Throws InvalidInput for an amplitude list that does not read.
  fagraph::GraphOptions options() const;
  /// The project system chosen (0: none).
  int system_id() const;
  /// Checks the settings now and enables Run accordingly.
  void check();
  QComboBox* system_box() const { return system_; }
  QComboBox* point_box() const { return point_; }
  QLineEdit* amplitudes_edit() const { return amplitudes_; }
  QDoubleSpinBox* fmax_box() const { return fmax_; }
  QLineEdit* zeta_edit() const { return zeta_; }
  QPushButton* run_button() const { return run_; }
  QString problems_text() const;

 Q_SIGNALS:
  void run_requested(int system_id, const fagraph::GraphOptions& options);

 private:
  void list_systems();
  ProjectModel* project_;
  QComboBox *system_, *point_, *axis_;
  QLineEdit* amplitudes_;
  QDoubleSpinBox* fmax_;
  QLineEdit* zeta_;  ///< text, so that 2e-08 reads as such
  QSpinBox* wave_;
  QLabel *unit_, *problems_;
  QPushButton* run_;
};

}  // namespace ambstudio::gui
