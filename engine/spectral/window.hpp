#pragma once
// Data windows for spectral estimation and FIR design.
#include <Eigen/Dense>
#include <string>

namespace ambstudio::spectral {

enum class Window { Rectangular, Hann, Hamming, Blackman };

/// Symmetric window of length n (MATLAB's hann(n), hamming(n), blackman(n)).
Eigen::VectorXd make_window(Window w, Eigen::Index n);
/// Periodic window of length n (for overlapped spectral segments, MATLAB's hann(n, 'periodic')).
Eigen::VectorXd make_periodic_window(Window w, Eigen::Index n);
/// "hann" → Window::Hann etc.; throws InvalidInput for unknown names.
Window window_from_name(const std::string& name);

}  // namespace ambstudio::spectral
