#include "spectral/fft.hpp"

#include <fftw3.h>

#include <mutex>

#include "core/errors.hpp"

namespace ambstudio::spectral {
namespace {
// FFTW's planner is not thread-safe; execution of distinct plans is.
std::mutex planner_mutex;
}

Eigen::VectorXcd fft_real(const Eigen::VectorXd& x) {
  const int n = static_cast<int>(x.size());
  require(n > 0, "fft_real", "empty signal");
  Eigen::VectorXd in = x;
  Eigen::VectorXcd out(n / 2 + 1);
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    plan = fftw_plan_dft_r2c_1d(n, in.data(), reinterpret_cast<fftw_complex*>(out.data()), FFTW_ESTIMATE);
  }
  fftw_execute(plan);
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    fftw_destroy_plan(plan);
  }
  return out;
}

Eigen::VectorXd inverse_fft_real(const Eigen::VectorXcd& bins, Eigen::Index n) {
  require(n > 0 && bins.size() == n / 2 + 1, "inverse_fft_real", "need n/2 + 1 bins for a length-n signal");
  Eigen::VectorXcd in = bins;  // c2r destroys its input
  Eigen::VectorXd out(n);
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    plan = fftw_plan_dft_c2r_1d(static_cast<int>(n), reinterpret_cast<fftw_complex*>(in.data()), out.data(),
                                FFTW_ESTIMATE);
  }
  fftw_execute(plan);
  {
    std::lock_guard<std::mutex> lock(planner_mutex);
    fftw_destroy_plan(plan);
  }
  return out / double(n);
}

}  // namespace ambstudio::spectral
