#pragma once
// The workspace's views of project entries. Every view can hand its current plots to the figure export
// and write the data behind it (CSV or .mat), so File → Export works the same for each kind.
//  - SimulationView: a simulation result — the verdict banner (levitated, or delevitated at t), position,
//    coil currents, orbit and the run's summary.
//  - RecordView: a data set — its signals against time, one plot per unit.
//  - BodeView: one or several models overlaid, with a channel selector.
//  - ForceSurfaceResult: a system's force surface (figure 3.3) in 3-D, rotatable.
//  - IdentificationView: an identified model's diagnostics (MATLAB's compare and resid): fit table, singular
//    values (the order choice), measured against model output, residual correlations with their 99 % bands,
//    and the model's Bode against the validation data's ETFE.
//  - GraphView: a frequency-amplitude graph (section 3.2.3) — the consistency verdict, the graph with its
//    regions, the rows as a table — filled row by row while its sweeps run; it designs region-A excitations.
#include <QWidget>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "amb/force_surface.hpp"
#include "fagraph/consistency.hpp"
#include "app/gui/project_model.hpp"
#include "widgets/figure_export.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QTabWidget;
class QTableWidget;
class QwtPlot;

namespace ambstudio::widgets {
class BodePlot;
class ForceSurfaceView;
class FrequencyAmplitudePlot;
}

namespace ambstudio::gui {

class ResultView : public QWidget {
  Q_OBJECT
 public:
  using QWidget::QWidget;
  /// The plots shown now (the current tab), top to bottom, and their relative heights (empty: equal).
  virtual std::vector<QwtPlot*> figure_plots() const = 0;
  virtual std::vector<int> figure_weights() const { return {}; }
  /// Whether there is a figure to export now (a summary tab has none).
  virtual bool has_figure() const { return !figure_plots().empty(); }
  /// The figure shown now, to PNG, SVG or PDF (widgets::export_figure of figure_plots()). Throws InvalidInput.
  virtual void export_image(const std::string& path, const widgets::FigureSize& size) const;
  /// Writes the data behind the view to `path` (.csv or .mat), atomically. Throws InvalidInput.
  virtual void export_data(const std::string& path) const = 0;
};

/// Tabs of plots for the signals of a record, grouped by unit ("Position", "Current", …).
class RecordView : public ResultView {
  Q_OBJECT
 public:
  explicit RecordView(std::shared_ptr<const io::TimeSeries> record, QWidget* parent = nullptr);
  std::vector<QwtPlot*> figure_plots() const override;
  void export_data(const std::string& path) const override;
  QTabWidget* tabs() const { return tabs_; }

 private:
  std::shared_ptr<const io::TimeSeries> record_;
  QTabWidget* tabs_;
};

class SimulationView : public ResultView {
  Q_OBJECT
 public:
  explicit SimulationView(const ProjectEntry& simulation, QWidget* parent = nullptr);
  std::vector<QwtPlot*> figure_plots() const override;
  void export_data(const std::string& path) const override;
  /// The verdict shown above the plots (e.g. "Delevitated at 0.0123 s: …").
  QString banner_text() const;
  bool delevitated() const { return delevitated_; }
  QTabWidget* tabs() const { return tabs_; }

 private:
  std::shared_ptr<const io::TimeSeries> record_;
  QLabel* banner_;
  QTabWidget* tabs_;
  bool delevitated_ = false;
};

class BodeView : public ResultView {
  Q_OBJECT
 public:
  struct Curve {
    QString name;
    std::shared_ptr<const lti::StateSpace> model;
  };
  explicit BodeView(std::vector<Curve> models, QWidget* parent = nullptr);
  /// A measured response (an ETFE) drawn as markers under the models; kept when the channel changes.
  void add_response(const QString& name, const std::vector<double>& frequencies_hz,
                    const std::vector<std::complex<double>>& values);
  std::vector<QwtPlot*> figure_plots() const override;
  std::vector<int> figure_weights() const override;
  /// CSV: frequency, then magnitude (dB) and phase (deg) of every curve shown. Throws InvalidInput for .mat.
  void export_data(const std::string& path) const override;
  /// "All channels", then one entry per output ← input pair (by name) of any model.
  QComboBox* channel_box() const { return channels_; }
  widgets::BodePlot* plot() const { return plot_; }

 private:
  void redraw();
  struct Response {
    QString name;
    std::vector<double> frequencies_hz;
    std::vector<std::complex<double>> values;
  };
  std::vector<Curve> models_;
  std::vector<Response> responses_;
  QComboBox* channels_;
  widgets::BodePlot* plot_;
};

class ForceSurfaceResult : public ResultView {
  Q_OBJECT
 public:
  explicit ForceSurfaceResult(amb::ForceSurface surface, QWidget* parent = nullptr);
  std::vector<QwtPlot*> figure_plots() const override { return {}; }
  bool has_figure() const override { return true; }
  /// The view as it is turned now, rendered headless (PNG only: a raster).
  void export_image(const std::string& path, const widgets::FigureSize& size) const override;
  /// CSV: one row per grid point, position_m, current_A, force_N.
  void export_data(const std::string& path) const override;
  widgets::ForceSurfaceView* view() const { return view_; }

 private:
  widgets::ForceSurfaceView* view_;
};

class IdentificationView : public ResultView {
  Q_OBJECT
 public:
  explicit IdentificationView(const ProjectEntry& model, QWidget* parent = nullptr);
  std::vector<QwtPlot*> figure_plots() const override;
  /// CSV of the validation: time, then each output measured and as the model gives it; .json: the
  /// diagnostics file (ident::write_diagnostics, as `ambstudio-cli identify --diagnostics` writes it).
  void export_data(const std::string& path) const override;
  QTabWidget* tabs() const { return tabs_; }
  QTableWidget* fit_table() const { return fit_; }

 private:
  std::shared_ptr<const IdentificationOutcome> outcome_;
  QTabWidget* tabs_;
  QTableWidget* fit_;
};

class GraphView : public ResultView {
  Q_OBJECT
 public:
  /// point: the injection point (1: amplitudes in m, 2: in A).
  explicit GraphView(int point, QWidget* parent = nullptr);
  /// The view of a finished graph (its graph_to_json).
  static GraphView* of_graph(const nlohmann::json& graph);
  /// Draws `rows` (ascending amplitude) and states their consistency; `done` = all sweeps have finished.
  void set_rows(const std::vector<fagraph::BoundaryRow>& rows, bool done);
  /// Shows how an unfinished run ended (cancelled, failed: …).
  void set_status(const QString& text);
  QString banner_text() const;
  std::vector<QwtPlot*> figure_plots() const override;
  /// CSV: amplitude (SI units of the point), f_ab_hz, f_bc_hz, f_d_hz (empty: not reached), end_frequency_hz.
  void export_data(const std::string& path) const override;
  /// Designs a random-phase multisine within region A at `amplitude` (SI) (section 5.1.1) and shows it;
  /// returns its excitation spec ("" and the reason shown when the graph cannot give one).
  QString design_excitation(double amplitude);
  QString design_text() const;
  QTableWidget* table() const { return table_; }
  widgets::FrequencyAmplitudePlot* plot() const { return plot_; }

 Q_SIGNALS:
  /// "Simulate with it": the designed excitation spec at the graph's injection point.
  void simulate_with(const QString& excitation, int point);

 private:
  int point_;
  std::vector<fagraph::BoundaryRow> rows_;
  QLabel* banner_;
  widgets::FrequencyAmplitudePlot* plot_;
  QTableWidget* table_;
  QDoubleSpinBox* design_amplitude_;
  QLabel* design_;
  QLineEdit* spec_;  ///< the designed spec, selectable
  QString designed_spec_;
};

}  // namespace ambstudio::gui
