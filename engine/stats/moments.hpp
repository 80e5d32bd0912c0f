#pragma once
// The first four moments of a sample, classical and robust (reference table 3.1).
#include <Eigen/Dense>
#include <string>

namespace ambstudio::stats {

double mean(const Eigen::VectorXd& x);
/// Sample variance with the n − 1 denominator (MATLAB's var).
double variance(const Eigen::VectorXd& x);
/// Sample skewness m3 / m2^{3/2} (biased, MATLAB's skewness(x)).
double skewness(const Eigen::VectorXd& x);
/// Sample kurtosis m4 / m2² (biased, 3 for a normal distribution, MATLAB's kurtosis(x)).
double kurtosis(const Eigen::VectorXd& x);

/// Quantile p ∈ [0, 1] by linear interpolation between order statistics at positions (n − 1)·p
/// (Hyndman & Fan type 7, the default of R and NumPy).
double quantile(const Eigen::VectorXd& x, double p);
double median(const Eigen::VectorXd& x);
/// Q(0.75) − Q(0.25) (table 3.1, footnote a).
double interquartile_range(const Eigen::VectorXd& x);
/// Bowley's quartile skewness (Q3 + Q1 − 2 Q2)/(Q3 − Q1); 0 for symmetric distributions.
double bowley_skewness(const Eigen::VectorXd& x);
/// Moors' octile kurtosis ((E7 − E5) + (E3 − E1))/(E6 − E2), Eᵢ = Q(i/8); ≈ 1.233 for a normal distribution.
double moors_kurtosis(const Eigen::VectorXd& x);

/// The four moments as used by the run test: 1 mean, 2 variance, 3 skewness, 4 kurtosis, either classical
/// or robust (median, IQR, Bowley, Moors).
enum class MomentKind { Classical, Robust };
double moment(const Eigen::VectorXd& x, int order, MomentKind kind);

}  // namespace ambstudio::stats
