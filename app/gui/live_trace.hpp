#pragma once
// Simulation traces while the run goes on. StreamingSink keeps the whole record (as TimeSeriesSink does)
// and hands a decimated copy of a few signals to a callback every 10 ms of simulated time, from the
// simulator's thread; LiveTraceView draws what has arrived, on the GUI thread, so that a long run shows
// its position signals growing instead of an empty window until it ends.
#include <QWidget>
#include <functional>
#include <string>
#include <vector>

#include "amb/simulator.hpp"

class QLabel;
class QwtPlot;
class QwtPlotCurve;

namespace ambstudio::gui {

/// A piece of the traces: sample times and, per traced signal, its values at those times.
struct TraceChunk {
  std::vector<double> t;
  std::vector<std::vector<double>> values;
};

class StreamingSink : public amb::SignalSink {
 public:
  /// Traces `names` (those the record has) at most `max_points_per_second` points per simulated second.
  StreamingSink(std::vector<std::string> names, std::function<void(TraceChunk)> deliver,
                double max_points_per_second = 5000);
  void begin(const io::TimeSeries& layout) override;
  void write(const double* row) override;
  void end() override;
  io::TimeSeries take_record() { return record_.take_record(); }
  /// The traced names found in the record, in the order given.
  const std::vector<std::string>& traced() const { return traced_; }

 private:
  void flush();
  amb::TimeSeriesSink record_;
  std::vector<std::string> names_, traced_;
  std::vector<int> columns_;
  std::function<void(TraceChunk)> deliver_;
  double max_rate_;
  double rate_ = 0, t0_ = 0;
  long row_ = 0, keep_every_ = 1, rows_per_chunk_ = 1;
  TraceChunk pending_;
};

class LiveTraceView : public QWidget {
  Q_OBJECT
 public:
  /// `scale` converts the SI values for display (e.g. 1e6 for m → µm), `y_label` is the axis title.
  LiveTraceView(const std::vector<std::string>& names, double scale, const QString& y_label, QWidget* parent = nullptr);
  void append(const TraceChunk& chunk);
  /// Shows how the run ended (cancelled, failed: …) above the traces.
  void set_status(const QString& text);
  QString status_text() const;
  std::size_t points() const { return t_.size(); }

 private:
  QLabel* status_;
  QwtPlot* plot_;
  std::vector<QwtPlotCurve*> curves_;
  std::vector<double> t_;
  std::vector<std::vector<double>> values_;
  double scale_;
  bool replot_pending_ = false;
};

}  // namespace ambstudio::gui
