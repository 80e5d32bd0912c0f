#include "lti/interconnect.hpp"

#include "core/errors.hpp"

namespace ambstudio::lti {
namespace {

using Eigen::MatrixXd;

double common_period(const StateSpace& a, const StateSpace& b, const char* op) {
  // A static gain fits any sampling; otherwise both must be continuous or share Ts.
  if (a.num_states() == 0 && !a.is_discrete()) return b.Ts();
  if (b.num_states() == 0 && !b.is_discrete()) return a.Ts();
  require(a.Ts() == b.Ts(), op, "systems have different sampling periods (" + std::to_string(a.Ts()) + " s and " +
                                    std::to_string(b.Ts()) + " s)");
  return a.Ts();
}

template <class V>
V concat(const V& a, const V& b) {
  V r = a;
  r.insert(r.end(), b.begin(), b.end());
  return r;
}

MatrixXd zeros(Eigen::Index r, Eigen::Index c) { return MatrixXd::Zero(r, c); }

// lu.solve(R), also for R without columns (a static block's C), which Eigen's LU does not accept.
MatrixXd solve(const Eigen::FullPivLU<MatrixXd>& lu, const MatrixXd& R) {
  return R.cols() == 0 ? MatrixXd(lu.rows(), 0) : MatrixXd(lu.solve(R));
}
MatrixXd eye(Eigen::Index n) { return MatrixXd::Identity(n, n); }

}  // namespace

StateSpace close_wiring(const StateSpace& s, const Wiring& w) {
  const Eigen::Index m = s.num_inputs(), p = s.num_outputs();
  const Eigen::Index nw = w.F.cols(), nz = w.H.rows();
  require(w.E.rows() == m && w.E.cols() == p && w.F.rows() == m && w.Gy.rows() == nz && w.Gy.cols() == p &&
              w.Gu.rows() == nz && w.Gu.cols() == m && w.H.cols() == nw,
          "close_wiring", "wiring matrices do not match the appended system's dimensions");
  const MatrixXd I_DE = eye(p) - s.D() * w.E;
  Eigen::FullPivLU<MatrixXd> lu(I_DE);
  if (p > 0 && !lu.isInvertible())
    throw NumericalFailure("interconnection: the algebraic loop is singular (I - D*E is not invertible); "
                           "the feedthrough around the loop equals one, so the loop has no well-defined solution");
  // y = L C x + L D F w, u = E y + F w with L = (I − D E)⁻¹.
  const MatrixXd yx = solve(lu, s.C()), yw = solve(lu, s.D() * w.F);
  const MatrixXd ux = w.E * yx, uw = w.E * yw + w.F;
  StateSpace r(s.A() + s.B() * ux, s.B() * uw, w.Gy * yx + w.Gu * ux, w.Gy * yw + w.Gu * uw + w.H, s.Ts());
  r.set_states(s.states());
  return r;
}

StateSpace append(const StateSpace& a, const StateSpace& b) {
  const double Ts = common_period(a, b, "append");
  const Eigen::Index na = a.num_states(), nb = b.num_states();
  MatrixXd A = zeros(na + nb, na + nb), B = zeros(na + nb, a.num_inputs() + b.num_inputs()),
           C = zeros(a.num_outputs() + b.num_outputs(), na + nb),
           D = zeros(a.num_outputs() + b.num_outputs(), a.num_inputs() + b.num_inputs());
  A.topLeftCorner(na, na) = a.A();
  A.bottomRightCorner(nb, nb) = b.A();
  B.topLeftCorner(na, a.num_inputs()) = a.B();
  B.bottomRightCorner(nb, b.num_inputs()) = b.B();
  C.topLeftCorner(a.num_outputs(), na) = a.C();
  C.bottomRightCorner(b.num_outputs(), nb) = b.C();
  D.topLeftCorner(a.num_outputs(), a.num_inputs()) = a.D();
  D.bottomRightCorner(b.num_outputs(), b.num_inputs()) = b.D();
  StateSpace r(A, B, C, D, Ts);
  r.set_inputs(concat(a.inputs(), b.inputs()));
  r.set_outputs(concat(a.outputs(), b.outputs()));
  r.set_states(concat(a.states(), b.states()));
  return r;
}

StateSpace series(const StateSpace& a, const StateSpace& b) {
  require(a.num_outputs() == b.num_inputs(), "series", "first system's outputs (" + std::to_string(a.num_outputs()) +
                                                           ") must match second system's inputs (" +
                                                           std::to_string(b.num_inputs()) + ")");
  const StateSpace s = append(a, b);
  const Eigen::Index ma = a.num_inputs(), mb = b.num_inputs(), pa = a.num_outputs(), pb = b.num_outputs();
  Wiring w{zeros(ma + mb, pa + pb), zeros(ma + mb, ma), zeros(pb, pa + pb), zeros(pb, ma + mb), zeros(pb, ma)};
  w.E.bottomLeftCorner(mb, pa) = eye(pa);
  w.F.topRows(ma) = eye(ma);
  w.Gy.rightCols(pb) = eye(pb);
  StateSpace r = close_wiring(s, w);
  r.set_inputs(a.inputs());
  r.set_outputs(b.outputs());
  return r;
}

StateSpace parallel(const StateSpace& a, const StateSpace& b) {
  require(a.num_inputs() == b.num_inputs() && a.num_outputs() == b.num_outputs(), "parallel",
          "systems must have the same numbers of inputs and outputs");
  const StateSpace s = append(a, b);
  const Eigen::Index m = a.num_inputs(), p = a.num_outputs();
  Wiring w{zeros(2 * m, 2 * p), zeros(2 * m, m), zeros(p, 2 * p), zeros(p, 2 * m), zeros(p, m)};
  w.F << eye(m), eye(m);
  w.Gy << eye(p), eye(p);
  StateSpace r = close_wiring(s, w);
  r.set_inputs(a.inputs());
  r.set_outputs(a.outputs());
  return r;
}

StateSpace feedback(const StateSpace& a, const StateSpace& b, int sign) {
  require(sign == 1 || sign == -1, "feedback", "sign must be +1 or -1");
  require(b.num_inputs() == a.num_outputs() && b.num_outputs() == a.num_inputs(), "feedback",
          "feedback system must map the forward system's outputs to its inputs");
  const StateSpace s = append(a, b);
  const Eigen::Index m = a.num_inputs(), p = a.num_outputs();
  Wiring w{zeros(m + p, p + m), zeros(m + p, m), zeros(p, p + m), zeros(p, m + p), zeros(p, m)};
  w.E.topRightCorner(m, m) = sign * eye(m);   // u_a = w + sign·y_b
  w.E.bottomLeftCorner(p, p) = eye(p);        // u_b = y_a
  w.F.topRows(m) = eye(m);
  w.Gy.leftCols(p) = eye(p);
  StateSpace r = close_wiring(s, w);
  r.set_inputs(a.inputs());
  r.set_outputs(a.outputs());
  return r;
}

StateSpace lft_lower(const StateSpace& P, const StateSpace& K) {
  const Eigen::Index nu = K.num_outputs(), ny = K.num_inputs();
  require(nu <= P.num_inputs() && ny <= P.num_outputs(), "lft_lower", "K is larger than P's control channels");
  const Eigen::Index nw = P.num_inputs() - nu, nz = P.num_outputs() - ny;
  const StateSpace s = append(P, K);
  const Eigen::Index m = P.num_inputs() + ny, p = P.num_outputs() + nu;
  Wiring w{zeros(m, p), zeros(m, nw), zeros(nz, p), zeros(nz, m), zeros(nz, nw)};
  w.E.block(nw, P.num_outputs(), nu, nu) = eye(nu);   // P's control inputs ← K's outputs
  w.E.block(P.num_inputs(), nz, ny, ny) = eye(ny);    // K's inputs ← P's measurements
  w.F.topRows(nw) = eye(nw);
  w.Gy.leftCols(nz) = eye(nz);
  StateSpace r = close_wiring(s, w);
  r.set_inputs({P.inputs().begin(), P.inputs().begin() + nw});
  r.set_outputs({P.outputs().begin(), P.outputs().begin() + nz});
  return r;
}

StateSpace lft_upper(const StateSpace& M, const StateSpace& Delta) {
  const Eigen::Index nd_out = Delta.num_outputs(), nd_in = Delta.num_inputs();
  require(nd_out <= M.num_inputs() && nd_in <= M.num_outputs(), "lft_upper", "Delta is larger than M's channels");
  // Reorder M so the Δ channels come last, then it is a lower LFT.
  std::vector<int> in, out;
  for (int j = nd_out; j < M.num_inputs(); ++j) in.push_back(j);
  for (int j = 0; j < nd_out; ++j) in.push_back(j);
  for (int i = nd_in; i < M.num_outputs(); ++i) out.push_back(i);
  for (int i = 0; i < nd_in; ++i) out.push_back(i);
  return lft_lower(M.select(out, in), Delta);
}

}  // namespace ambstudio::lti
