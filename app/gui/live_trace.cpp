#include "app/gui/live_trace.hpp"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include <QLabel>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "widgets/plot_style.hpp"

namespace ambstudio::gui {

StreamingSink::StreamingSink(std::vector<std::string> names, std::function<void(TraceChunk)> deliver,
                             double max_points_per_second)
    : names_(std::move(names)), deliver_(std::move(deliver)), max_rate_(max_points_per_second) {}

void StreamingSink::begin(const io::TimeSeries& layout) {
  record_.begin(layout);
  for (const std::string& name : names_)
    if (const auto it = std::find(layout.names.begin(), layout.names.end(), name); it != layout.names.end())
      traced_.push_back(name), columns_.push_back(int(it - layout.names.begin()));
  rate_ = layout.sample_rate_hz;
  t0_ = layout.start_time;
  keep_every_ = std::max(1L, std::lround(std::ceil(rate_ / max_rate_)));
  rows_per_chunk_ = std::max(1L, std::lround(rate_ * 0.01));  // 10 ms of simulated time
  pending_.values.assign(columns_.size(), {});
}

void StreamingSink::write(const double* row) {
  record_.write(row);
  if (row_ % keep_every_ == 0) {
    pending_.t.push_back(t0_ + double(row_) / rate_);
    for (std::size_t k = 0; k < columns_.size(); ++k) pending_.values[k].push_back(row[columns_[k]]);
  }
  if (++row_ % rows_per_chunk_ == 0) flush();
}

void StreamingSink::end() {
  flush();
  record_.end();
}

void StreamingSink::flush() {
  if (pending_.t.empty()) return;
  TraceChunk chunk;
  std::swap(chunk, pending_);
  pending_.values.assign(columns_.size(), {});
  deliver_(std::move(chunk));
}

LiveTraceView::LiveTraceView(const std::vector<std::string>& names, double scale, const QString& y_label, QWidget* parent)
    : QWidget(parent), status_(new QLabel("Running: the traces grow as the simulation goes on")), plot_(new QwtPlot),
      values_(names.size()), scale_(scale) {
  widgets::apply_plot_style(plot_);
  plot_->setTitle("Rotor position (live)");
  plot_->setAxisTitle(QwtPlot::xBottom, "Time [s]");
  plot_->setAxisTitle(QwtPlot::yLeft, y_label);
  plot_->insertLegend(new QwtLegend, QwtPlot::TopLegend);
  for (std::size_t k = 0; k < names.size(); ++k) {
    auto* c = new QwtPlotCurve(QString::fromStdString(names[k]));
    c->setPen(QPen(widgets::curve_colour(int(k)), 1.2));
    c->attach(plot_);
    curves_.push_back(c);
  }
  status_->setStyleSheet("padding:6px");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(status_);
  layout->addWidget(plot_);
}

void LiveTraceView::append(const TraceChunk& chunk) {
  t_.insert(t_.end(), chunk.t.begin(), chunk.t.end());
  for (std::size_t k = 0; k < values_.size() && k < chunk.values.size(); ++k)
    for (double v : chunk.values[k]) values_[k].push_back(scale_ * v);
  // Redrawn at most ten times a second, however often pieces arrive.
  if (replot_pending_) return;
  replot_pending_ = true;
  QTimer::singleShot(100, this, [this] {
    replot_pending_ = false;
    for (std::size_t k = 0; k < curves_.size(); ++k) curves_[k]->setSamples(t_.data(), values_[k].data(), int(t_.size()));
    plot_->replot();
  });
}

void LiveTraceView::set_status(const QString& text) {
  status_->setText(text);
  status_->setStyleSheet("background:#fde7e9; color:#8a0016; padding:6px; font-weight:bold");
}

QString LiveTraceView::status_text() const { return status_->text(); }

}  // namespace ambstudio::gui
