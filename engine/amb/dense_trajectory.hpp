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
  /// Keeps the piece as the cubic c0 + c1 u + c2 u² + c3 u³ in u = (t − ta)/h, the Hermite interpolant of
  /// its ends: every later evaluation then costs three multiply-adds per state.
  void add(const Piece& p) {
    const double h = p.tb - p.ta;
    pieces_.push_back({p.ta, h, h > 0 ? 1 / h : 0.0, p.ya, h * p.fa, 3 * (p.yb - p.ya) - h * (2 * p.fa + p.fb),
                       2 * (p.ya - p.yb) + h * (p.fa + p.fb)});
  }

  /// State at t; t outside the pieces is clamped to their span. Queries in increasing t are O(1).
  PlantState at(double t) { return segment_at<0, kPlantStates>(t); }
  /// States start … start + n − 1 only (e.g. the mechanical ones, 4…7).
  template <int start, int n>
  Eigen::Matrix<double, n, 1> segment_at(double t) {
    if (cursor_ >= pieces_.size() || t < pieces_[cursor_].ta) cursor_ = 0;
    while (cursor_ + 1 < pieces_.size() && t > pieces_[cursor_].ta + pieces_[cursor_].h) ++cursor_;
    const Cubic& c = pieces_[cursor_];
    const double u = c.h > 0 ? std::clamp((t - c.ta) * c.inverse_h, 0.0, 1.0) : 1.0;
    return c.c0.template segment<n>(start) +
           u * (c.c1.template segment<n>(start) + u * (c.c2.template segment<n>(start) + u * c.c3.template segment<n>(start)));
  }

 private:
  struct Cubic {
    double ta, h, inverse_h;
    PlantState c0, c1, c2, c3;
  };
  std::vector<Cubic> pieces_;
  std::size_t cursor_ = 0;
};

}  // namespace ambstudio::amb
