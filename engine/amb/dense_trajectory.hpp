#pragma once
// The integrator's steps kept as cubic Hermite pieces (state and derivative at both ends), so that the
// 1 MHz record and the per-edge quantities (DCM ripple, hysteresis) are evaluated after a switching period
// without calling back into the integrator: interpolation error O(h⁴), the order of the BS3 method's own
// dense output.
#include <algorithm>
#include <vector>

#include "amb/magnetic_plant.hpp"

namespace ambstudio::amb {

class DenseTrajectory {
 public:
  struct Piece {
    double ta, tb;
    PlantState ya, yb, fa, fb;
  };
  void clear() { pieces_.clear(), cursor_ = 0; }
  void add(const Piece& p) { pieces_.push_back(p); }
  bool empty() const { return pieces_.empty(); }
  double end_time() const { return pieces_.back().tb; }

  /// State at t; t outside the pieces is clamped to their span. Queries in increasing t are O(1).
  PlantState at(double t) { return segment_at<0, kPlantStates>(t); }
  /// States start … start + n − 1 only (e.g. the mechanical ones, 4…7).
  template <int start, int n>
  Eigen::Matrix<double, n, 1> segment_at(double t) {
    if (cursor_ >= pieces_.size() || t < pieces_[cursor_].ta) cursor_ = 0;
    while (cursor_ + 1 < pieces_.size() && t > pieces_[cursor_].tb) ++cursor_;
    const Piece& p = pieces_[cursor_];
    const double h = p.tb - p.ta;
    if (h <= 0) return p.yb.template segment<n>(start);
    const double u = std::clamp((t - p.ta) / h, 0.0, 1.0), w = 1 - u;
    // Hermite basis: (1 + 2u)w², u w², u²(3 − 2u), −u² w.
    return ((1 + 2 * u) * w * w) * p.ya.template segment<n>(start) + (h * u * w * w) * p.fa.template segment<n>(start) +
           (u * u * (3 - 2 * u)) * p.yb.template segment<n>(start) - (h * u * u * w) * p.fb.template segment<n>(start);
  }

 private:
  std::vector<Piece> pieces_;
  std::size_t cursor_ = 0;
};

}  // namespace ambstudio::amb
