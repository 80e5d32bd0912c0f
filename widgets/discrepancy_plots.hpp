#pragma once
// The plots of a discrepancy analysis (engine/discrepancy, issue 12): the residual of the model on the
// validation part before any effect was added (the baseline) and after (the augmented model), one class per
// kind, drawn the same in the GUI's dock and view and by `ambstudio-cli figure discrepancy-…` and the HTML
// report. Their input is plain data (DiscrepancyFigureData, filled by the application from the report file):
//  - ResidualSpectrumPlot: per output, the residual's Welch PSD in dB over a log frequency axis, before and
//    after, the spectral peaks the signature found marked (input-coherent: a resonance; otherwise a periodic
//    disturbance) and labelled with their frequency.
//  - ResidualCorrelationPlot: per output, the residual autocorrelation (lags 1 … M; lag 0 is 1) and its
//    cross-correlation with each input (lags −M … M), before (dashed) and after (solid), with the 99 % band
//    ±2.5758/√N of a white residual; the engine's verdicts (whiteness by the portmanteau test,
//    independence by the peak against its Bartlett band) in the legends.
//  - DiscrepancyTracePlot: per output, the measured validation output against the baseline model's and the
//    final model's simulated outputs over the whole part (the errors in the title, the start-up that is not
//    scored marked), and below it a detail of 300 samples about the largest baseline error, where the
//    difference shows sample by sample.
#include <string>
#include <vector>

#include "widgets/plot_view.hpp"

class QwtPlot;

namespace ambstudio::widgets {

struct ResidualPeakMark {
  double frequency_hz = 0;
  double ratio = 0;             ///< PSD over its local median
  bool input_coherent = false;  ///< coherent with an input: an unmodelled resonance, not a disturbance
};

struct InputCorrelationMark {
  double peak = 0;  ///< the largest |ρ_ru(τ)|, signed
  int lag = 0;      ///< samples
  bool significant = false;
};

/// One output's residual signature, before or after (the numbers a figure draws).
struct ResidualSideData {
  long samples = 0;  ///< residual samples the correlations were computed on (the 99 % band's N)
  std::vector<double> psd_frequency_hz, psd;  ///< Welch PSD, output units²/Hz
  std::vector<ResidualPeakMark> peaks;
  std::vector<double> autocorrelation;                 ///< ρ(τ), τ = 0 … M
  std::vector<std::vector<double>> cross_correlation;  ///< per input, τ = −M … M
  std::vector<InputCorrelationMark> inputs;            ///< per input
  bool white = false;
  double portmanteau = 0, portmanteau_threshold = 0;
};

struct DiscrepancyOutputData {
  std::string name;
  std::string unit;  ///< SI unit of the output ("" unknown): display_scale_of picks the shown unit
  ResidualSideData before, after;
  std::vector<double> measured, baseline, final;  ///< validation part, from its first sample
  double baseline_nrmse = 0, final_nrmse = 0;     ///< fractions, on the scored part
};

struct DiscrepancyFigureData {
  std::vector<std::string> inputs;
  double Ts = 1;                 ///< s
  long skipped_start_up = 0;     ///< validation samples not scored (the model's start-up from x = 0)
  std::vector<std::string> effects;  ///< accepted, in order
  std::vector<DiscrepancyOutputData> outputs;
};

class ResidualSpectrumPlot : public PlotView {
  Q_OBJECT
 public:
  /// Throws InvalidInput when an output has no PSD or no positive frequency to draw.
  explicit ResidualSpectrumPlot(const DiscrepancyFigureData& d, QWidget* parent = nullptr);
  std::vector<QwtPlot*> plots() const override { return plots_; }
  /// Peak markers drawn, over all outputs (before and after).
  int peak_marks() const { return peak_marks_; }

 private:
  std::vector<QwtPlot*> plots_;  ///< one per output
  int peak_marks_ = 0;
};

class ResidualCorrelationPlot : public PlotView {
  Q_OBJECT
 public:
  /// Throws InvalidInput for correlations whose lengths do not fit (2M + 1 lags per input, M + 1 auto).
  explicit ResidualCorrelationPlot(const DiscrepancyFigureData& d, QWidget* parent = nullptr);
  std::vector<QwtPlot*> plots() const override { return plots_; }
  /// The 99 % band drawn (of the before side's N).
  double band() const { return band_; }

 private:
  std::vector<QwtPlot*> plots_;  ///< per output: autocorrelation, cross-correlation
  double band_ = 0;
};

class DiscrepancyTracePlot : public PlotView {
  Q_OBJECT
 public:
  /// Throws InvalidInput when the three traces of an output differ in length or are empty.
  explicit DiscrepancyTracePlot(const DiscrepancyFigureData& d, QWidget* parent = nullptr);
  std::vector<QwtPlot*> plots() const override { return plots_; }

 private:
  std::vector<QwtPlot*> plots_;  ///< per output: the whole part, the detail
};

}  // namespace ambstudio::widgets
