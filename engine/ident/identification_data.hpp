#pragma once
// Input/output records for identification and how they are prepared (reference section 3.4, 3.5):
// estimation/validation split by fraction or by sample ranges, optional detrending (off by default:
// section 3.4 and figure 3.15 — detrending a self-sensing bearing's currents removes the bias level the
// DCM module needs), decimation through engine/spectral (section 3.5, table 3.2).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "io/time_series.hpp"

namespace ambstudio::ident {

/// Uniformly sampled input and output records of one experiment.
struct IdentificationData {
  Eigen::MatrixXd u;  ///< samples × inputs
  Eigen::MatrixXd y;  ///< samples × outputs
  double Ts = 1.0;    ///< sampling period [s]
  std::vector<std::string> input_names, output_names;  ///< for messages and models; may be empty

  Eigen::Index samples() const { return y.rows(); }
  /// The rows [begin, end).
  IdentificationData slice(Eigen::Index begin, Eigen::Index end) const;
};

/// The named columns of a record as inputs and outputs, Ts from its rate (InvalidInput listing the record's names
/// for an unknown one).
IdentificationData data_from_record(const io::TimeSeries& record, const std::vector<std::string>& inputs,
                                    const std::vector<std::string>& outputs);

/// Samples [begin, end), 0-based, end exclusive.
struct SampleRange {
  Eigen::Index begin = 0;
  Eigen::Index end = 0;
  Eigen::Index size() const { return end - begin; }
};

/// "A:B" (0-based, end exclusive, as the CLI's --estimate/--validate). Throws InvalidInput naming `where`.
SampleRange parse_sample_range(const std::string& text, const std::string& where);
/// "begin:end", the form parse_sample_range reads.
std::string sample_range_text(const SampleRange& range);

struct DataSplit {
  SampleRange estimation, validation;
};

/// The first ⌊fraction·N⌋ samples estimate, the rest validate; fraction in (0, 1), both parts non-empty.
DataSplit split_by_fraction(Eigen::Index samples, double fraction);
/// Throws InvalidInput naming the range ("estimation 0:5000") when a range is empty, reversed, reaches
/// beyond the record's `samples`, or when the two overlap.
void check_split(const DataSplit& split, Eigen::Index samples);

/// Throws InvalidInput naming the signal when the sizes disagree, a value is NaN or Inf, an input is
/// constant (not persistently exciting: it excites nothing but DC), or there are fewer samples than
/// `min_samples`.
void check_identification_data(const IdentificationData& data, Eigen::Index min_samples, const std::string& where);

enum class Detrend {
  None,    ///< the default (section 3.4)
  Mean,    ///< subtract each signal's mean
  Linear,  ///< subtract each signal's least-squares line
};

/// Removes the trend of every input and output column in place (nothing for Detrend::None).
void detrend(IdentificationData& data, Detrend how);

/// Decimates inputs and outputs together by `factor` (engine/spectral: anti-alias FIR, transients dropped);
/// Ts grows by the factor. factor 1 returns the data unchanged.
/// `first_sample`, if given: the input sample the first output sample is (the filter's transients dropped).
IdentificationData decimate(const IdentificationData& data, int factor, Eigen::Index* first_sample = nullptr);

/// Table 3.2: samples per switching period at a decimated rate, (switching period) / (Ts · factor).
double samples_per_switching_period(double switching_frequency_hz, double sample_rate_hz, int factor);

}  // namespace ambstudio::ident
