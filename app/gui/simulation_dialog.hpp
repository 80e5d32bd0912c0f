#pragma once
// SimulationDialog: what a point-and-click user sets for one nonlinear simulation — system, duration,
// recorded rate, excitation spec (with a preview of its waveform and spectrum), injection point and axis,
// seed, every effect switch of the system file (checked as the chosen system has it) and any other system
// keys as key=value overrides. It fills the engine's amb::SimulationRequest, the same type the CLI's simulate
// command fills. The request is checked as the user types: problems are listed in plain words, the fields
// concerned are marked, and OK stays disabled until there are none. Settings are remembered per system.
#include <QDialog>
#include <map>
#include <string>

#include "amb/simulation_request.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTimer;
class QwtPlot;

namespace ambstudio::gui {

class SimulationDialog : public QDialog {
  Q_OBJECT
 public:
  explicit SimulationDialog(QWidget* parent = nullptr);
  /// Chooses system `source` (a bundled name or a system file) with the project's parameter edits.
  void set_system(const QString& source, const std::map<std::string, std::string>& overrides);
  /// Fills the excitation and its injection point (1 … 3), e.g. a design from a frequency-amplitude graph.
  void set_excitation(const QString& spec, int point);
  /// The request as set. Throws InvalidInput for an item of the other keys without '='.
  amb::SimulationRequest request() const;
  /// Checks the request now (otherwise done 250 ms after the last change) and updates OK and the marks.
  void revalidate();
  /// The check box of switch `key` (for tests), or nullptr.
  QCheckBox* switch_box(const std::string& key) const;
  QComboBox* system_box() const { return system_; }
  QComboBox* point_box() const { return point_; }
  QComboBox* axis_box() const { return axis_; }
  QDoubleSpinBox* duration_box() const { return duration_; }
  QDoubleSpinBox* rate_box() const { return rate_; }
  QSpinBox* seed_box() const { return seed_; }
  QLineEdit* excitation_edit() const { return excitation_; }
  QLineEdit* other_keys_edit() const { return other_keys_; }
  QPushButton* ok_button() const { return ok_; }
  /// Typical excitations (item data: the spec), "Presets…" first.
  QComboBox* preset_box() const { return presets_; }
  /// The problems shown (empty when there are none).
  QString problems_text() const;
  /// The widgets marked as having a problem.
  std::vector<QWidget*> marked_fields() const;
  /// The excitation preview: waveform over time and amplitude spectrum (empty without an excitation).
  QwtPlot* waveform_plot() const { return waveform_; }
  QwtPlot* spectrum_plot() const { return spectrum_; }

  void accept() override;

 private:
  void show_switches_of_system();
  void schedule_check();
  void mark(const std::vector<std::string>& problems);
  void update_preview();
  void remember_settings() const;
  void recall_settings();
  std::map<std::string, std::string> other_keys() const;

  QComboBox *system_, *point_, *axis_, *presets_ = nullptr;
  QDoubleSpinBox *duration_, *rate_;
  QSpinBox* seed_;
  QLineEdit *excitation_, *other_keys_;
  QLabel* problems_;
  QPushButton* ok_;
  QTimer* check_timer_;
  QwtPlot *waveform_, *spectrum_;
  QLabel* no_excitation_;  ///< instead of the preview while there is no excitation
  std::map<std::string, QCheckBox*> switches_;
  bool loading_ = false;
};

}  // namespace ambstudio::gui
