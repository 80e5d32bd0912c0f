#pragma once
// MagnitudeData: the magnitude of an empirical transfer-function estimate (ETFE) of the mismatch between a
// plant and its nominal model, at increasing frequencies — what an uncertainty weight is fitted to
// (reference section 4.4.2: |W(jω)| must bound the measured mismatch, (4.20)–(4.27), table 4.2).
#include <Eigen/Dense>
#include <string>

namespace ambstudio::uncertainty {

struct MagnitudeData {
  Eigen::VectorXd frequency_hz;  ///< strictly increasing, > 0 [Hz]
  Eigen::VectorXd magnitude;     ///< |ETFE| at each frequency, linear (not dB), > 0
};

/// Throws InvalidInput, prefixed by `where` and naming the first offending sample (index and frequency), unless
/// both vectors have the same length of at least 3, every value is finite, the frequencies are > 0 and strictly
/// increasing and the magnitudes are > 0 (a weight in dB cannot bound −∞).
void check_magnitude_data(const MagnitudeData& data, const std::string& where);

/// Reads an ETFE file by extension (.csv or .mat, engine/io): a column `frequency_hz` and either a column
/// `magnitude` (linear) or the columns `re` and `im` of the complex estimate (magnitude = |re + j·im|).
/// Other columns are ignored; no time column is needed. Checks the data (check_magnitude_data); every error
/// is InvalidInput naming the file.
MagnitudeData read_magnitude_data(const std::string& path);

}  // namespace ambstudio::uncertainty
