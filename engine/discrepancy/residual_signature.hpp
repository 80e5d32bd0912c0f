#pragma once
// The signature of a residual r = y − ŷ (measured minus simulated output): the evidence an identification
// engineer reads before guessing what the model lacks (issue 12, step 3). Every number comes with the
// threshold it is judged by, so that a finding shows its evidence:
//   - mean and linear trend, as z-scores whose standard errors account for the residual's autocorrelation
//     (Bartlett: var(mean) = σ²/N · (1 + 2 Σ_τ ρ(τ)), summed over `max_lag` lags);
//   - whiteness: the portmanteau N Σ_{τ=1}^{25} ρ(τ)² against χ²₀.₉₉(25) (Ljung, 16.6, as ident's resid);
//   - cross-correlation with each input over ±max_lag: its peak, at which lag (a positive lag = the residual
//     follows the input: delay or unmodelled dynamics);
//   - spectral peaks of the residual's Welch PSD over the local median background, each with its largest
//     coherence with an input: input-coherent = an unmodelled resonance, otherwise a periodic disturbance;
//   - correlation with static functions of the model output (ŷ², ŷ³, |ŷ|ŷ, sign ŷ) and, filtered through the
//     core, of the inputs (G u², G u³) and of the measured output (G y³, G |y|y: a restoring force entering
//     where an input does), each made orthogonal to [1, ŷ] first (what the linear model already explains is
//     not evidence of a nonlinearity); standard error by Bartlett's formula for two series; and t ŷ (t from
//     the record's start), the trace of a slowly varying gain;
//   - direction of motion: the residual's mean while ŷ rises minus while it falls (hysteresis, friction);
//   - the four-moment run test of the residual (time variation; stats::stationarity_test);
//   - amplitude-dependent gain: the slope of y on ŷ for the larger half of |ŷ − mean| over that of the smaller
//     half (1 for a linear model; below 1 a softening or saturating system, above 1 a hardening one; (3.8)).
// Significance is z ≥ 3.29 (two-sided 0.1 %) for the evidence that gates a hypothesis: a dozen tests per output
// at 5 % would see something in every white residual.
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include "discrepancy/augmented_model.hpp"
#include "stats/run_test.hpp"

namespace ambstudio::discrepancy {

struct SignatureOptions {
  int whiteness_lags = 25;     ///< portmanteau lags (ident's resid)
  int max_lag = 50;            ///< cross-correlation lags each side, and Bartlett's sums
  double significance_z = 3.29;
  Eigen::Index psd_segment = 1024;  ///< Welch segment (clipped to a quarter of the record)
  double peak_ratio = 10;      ///< a spectral peak stands 10 dB above its ±25-bin median
  double coherent = 0.5;       ///< coherence with an input above which a peak is input-coherent
};

struct InputCorrelation {
  std::string input;
  double peak = 0;    ///< the largest |ρ_ru(τ)|, signed
  int lag = 0;        ///< samples; the residual at t + lag with the input at t
  double band = 0;    ///< z · (standard error of the peak)
  bool significant = false;
};

struct SpectralPeak {
  double frequency_hz = 0;
  double ratio = 0;          ///< PSD over the local median
  double coherence = 0;      ///< largest over the inputs
  bool input_coherent = false;
};

struct StaticCorrelation {
  /// "y^2", "y^3", "|y|y", "sign(y)", "t y" of the model output; "G u^2", "G u^3" of an input; "G y^3", "G |y|y" of
  /// the measured output through the core from an input
  std::string function;
  std::string signal;    ///< the output or input it is of ("y → u" for the last two)
  double correlation = 0;  ///< with the residual, after removing [1, ŷ]
  double band = 0;
  bool significant = false;
};

struct OutputSignature {
  std::string output;
  Eigen::Index samples = 0;
  double rms = 0;                     ///< of the residual, output units
  double output_rms = 0;              ///< of y − ȳ (for NRMSE)
  double mean = 0, mean_z = 0;
  double trend_per_second = 0, trend_z = 0;
  double portmanteau = 0, portmanteau_threshold = 0;
  bool white = false;
  std::vector<InputCorrelation> inputs;
  bool input_independent = true;      ///< no input correlation significant
  std::vector<SpectralPeak> peaks;    ///< strongest first, at most 5
  std::vector<StaticCorrelation> static_functions;
  double direction_difference = 0, direction_z = 0;  ///< mean(r | ŷ rising) − mean(r | ŷ falling)
  stats::StationarityResult run_test;
  bool run_test_done = false;         ///< the record had enough samples for the segments
  double amplitude_gain_ratio = 1;
  Eigen::VectorXd autocorrelation;    ///< ρ(τ), τ = 0 … max_lag (for figures)
  std::vector<Eigen::VectorXd> cross_correlation;  ///< per input, τ = −max_lag … max_lag
  Eigen::VectorXd psd_frequencies_hz, psd;          ///< the residual's Welch PSD (units²/Hz)
};

struct ResidualSignature {
  std::vector<OutputSignature> outputs;
  double significance_z = 3.29;
  /// Every output white and independent of every input, and no static function significant: what the
  /// selection's stopping rule asks.
  bool explained() const;
};

/// The signature of residual = y − y_model on one record (u, y, the model's simulated output, and the
/// model whose core filters the input functions). Ts [s] of the samples.
ResidualSignature residual_signature(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_model,
                                     const AugmentedModel& model, const std::vector<std::string>& input_names,
                                     const std::vector<std::string>& output_names, double Ts,
                                     const SignatureOptions& options = {});

nlohmann::json signature_to_json(const ResidualSignature& s);

}  // namespace ambstudio::discrepancy
