#include "ident/subspace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "core/errors.hpp"
#include "core/message_text.hpp"
#include "ident/compressed_data.hpp"
#include "ident/identification_data.hpp"
#include "ident/modal_form.hpp"
#include "ident/signal_scaling.hpp"

namespace ambstudio::ident {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

// Column blocks of the Hankel matrix's rows [U_f, U_p, Y_p, Y_f]; W_p = [U_p, Y_p] is contiguous.
struct HankelLayout {
  Index s, m, p;
  Index uf() const { return 0; }
  Index wp() const { return s * m; }
  Index yp() const { return 2 * s * m; }
  Index yf() const { return 2 * s * m + s * p; }
  // The column of signal i (inputs first, then outputs) at lag ℓ: sample t0 + ℓ in row t0.
  Index column(Index i, Index lag) const {
    if (i < m) return lag >= s ? uf() + (lag - s) * m + i : wp() + lag * m + i;
    return lag < s ? yp() + lag * p + (i - m) : yf() + (lag - s) * p + (i - m);
  }
  Index past() const { return s * (m + p); }
  Index width() const { return 2 * s * (m + p); }
};

// The signals sample-major (u, y: samples × signals) and time-major (column k = sample k, for the
// per-sample recursions).
struct TimeMajor {
  const MatrixXd &u, &y;
  MatrixXd ut, yt;
};

// Columns first … first + len·q − 1 of `block`'s top `rows` rows get the windows x(start + r + j, i) for
// row r, j < len, i < q = x.cols() (time-major along the row, as the Hankel rows). Filled column by column,
// each a contiguous segment of x's column i: row by row, a column-major block is written with a stride of
// its height, which cost as much as the QR factorisation itself.
void fill_windows(MatrixXd& block, Index first, const MatrixXd& x, Index start, Index len, Index rows) {
  for (Index j = 0; j < len; ++j)
    for (Index i = 0; i < x.cols(); ++i) block.col(first + j * x.cols() + i).head(rows) = x.col(i).segment(start + j, rows);
}

void report(const SubspaceOptions& o, double fraction, const char* what) {
  o.cancel.throw_if_cancelled();
  if (o.progress) o.progress(fraction, what);
}

// R of the QR factorisation of the Hankel matrix's transpose (its LQ factor L = Rᵀ), row chunk by row chunk.
MatrixXd hankel_qr_factor(const TimeMajor& data, const HankelLayout& h, const SubspaceOptions& o) {
  const Index columns = data.u.rows() - 2 * h.s + 1;
  CompressedData acc(h.width());
  MatrixXd block(std::min(o.chunk_rows, columns), h.width());
  for (Index t0 = 0; t0 < columns; t0 += block.rows()) {
    const Index rows = std::min<Index>(block.rows(), columns - t0);
    fill_windows(block, h.uf(), data.u, t0 + h.s, h.s, rows);
    fill_windows(block, h.wp(), data.u, t0, h.s, rows);
    fill_windows(block, h.yp(), data.y, t0, h.s, rows);
    fill_windows(block, h.yf(), data.y, t0 + h.s, h.s, rows);
    acc.add_rows(block.topRows(rows));
    report(o, 0.8 * double(t0 + rows) / double(columns), "subspace: factorising the Hankel matrix");
  }
  return acc.R();
}

// HᵀH of the Hankel matrix H (rows t < T = N − 2s + 1, columns z_i(t + ℓ), z = [u y]) from the block-Hankel
// shift structure (SLICOT IB01MD's correlations): the lag blocks S(r, q) = Σ_t z(t + r) z(t + q)ᵀ need a
// product over the data only for r = 0; then S(r + 1, q + 1) = S(r, q) − z(r) z(q)ᵀ + z(r + T) z(q + T)ᵀ, and
// S(q, r) = S(r, q)ᵀ. O(N · 2s · (m + p)²) operations, against O(N · (2s (m + p))²) for the QR.
MatrixXd hankel_gram(const TimeMajor& data, const HankelLayout& h) {
  const Index N = data.u.rows(), T = N - 2 * h.s + 1, lags = 2 * h.s, q = h.m + h.p;
  MatrixXd z(N, q);
  z << data.u, data.y;
  std::vector<MatrixXd> diagonal(static_cast<std::size_t>(lags));  // S(r, r + d) along the diagonal d, as r grows
  for (Index d = 0; d < lags; ++d) diagonal[std::size_t(d)].noalias() = z.topRows(T).transpose() * z.middleRows(d, T);
  MatrixXd G(h.width(), h.width());
  for (Index r = 0; r < lags; ++r) {
    for (Index d = 0; r + d < lags; ++d) {
      MatrixXd& S = diagonal[std::size_t(d)];
      if (r > 0)
        S += z.row(r - 1 + T).transpose() * z.row(r - 1 + d + T) - z.row(r - 1).transpose() * z.row(r - 1 + d);
      for (Index i = 0; i < q; ++i)
        for (Index j = 0; j < q; ++j) {
          const Index a = h.column(i, r), b = h.column(j, r + d);
          G(a, b) = G(b, a) = S(i, j);
        }
    }
  }
  return G;
}

// The Hankel factor, with how it was obtained: the Cholesky factor of HᵀH when H is well conditioned
// (κ(H) ≤ cholesky_max_condition), else the QR of H. Cholesky squares the condition number (its factor
// carries a relative error of about u·κ² in H's weakest directions, against u·κ for the QR): the fast route is
// taken only where that loss is negligible, as SLICOT IB01MD falls back to QR where Cholesky fails.
struct HankelFactor {
  MatrixXd R;
  HankelFactorisation method = HankelFactorisation::Qr;
  double condition = 0;  // κ(H) from HᵀH's eigenvalues; 0 when not computed (QR requested)
};

std::string hankel_condition_note(const HankelFactor& f) {
  if (f.condition == 0) return "";
  if (!std::isfinite(f.condition)) return " (its correlations are singular)";
  return " (κ " + format_number(f.condition, 3) + ")";
}

HankelFactor hankel_factor(const TimeMajor& data, const HankelLayout& h, const SubspaceOptions& o) {
  HankelFactor f;
  if (o.cholesky_max_condition > 0) {
    const MatrixXd G = hankel_gram(data, h);
    report(o, 0.4, "subspace: correlations of the Hankel matrix");
    const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<MatrixXd>(G, Eigen::EigenvaluesOnly).eigenvalues();
    f.condition = lambda(0) > 0 ? std::sqrt(lambda(lambda.size() - 1) / lambda(0)) : std::numeric_limits<double>::infinity();
    if (f.condition <= o.cholesky_max_condition) {
      const Eigen::LLT<MatrixXd> llt(G);
      if (llt.info() == Eigen::Success) {
        f.R = llt.matrixU();
        f.method = HankelFactorisation::Cholesky;
        report(o, 0.8, "subspace: factorising the Hankel matrix");
        return f;
      }
    }
  }
  f.R = hankel_qr_factor(data, h, o);
  return f;
}

void require_persistent_excitation(const MatrixXd& R, const HankelLayout& h) {
  const Eigen::VectorXd d = R.diagonal().head(h.s * h.m).cwiseAbs();
  require(d.minCoeff() > 1e-10 * d.maxCoeff(), "subspace identification",
          "the inputs are not persistently exciting of order " + std::to_string(h.s) +
              " (the future-input block of the Hankel matrix is rank-deficient): excite more frequencies or lower the "
              "block rows");
}

// Row indices (of L = Rᵀ, i.e. of the Hankel matrix) of a set of block rows.
std::vector<Index> row_set(std::initializer_list<std::pair<Index, Index>> ranges) {
  std::vector<Index> rows;
  for (const auto& [begin, count] : ranges)
    for (Index i = 0; i < count; ++i) rows.push_back(begin + i);
  return rows;
}

// Oblique projection A /_B C of Hankel rows on the rows C along the rows B, as the matrix Θ with
// A /_B C = Θ · C: the C part of the least-squares fit of A on [C; B], computed on the rows' coefficients in
// the orthonormal basis of the LQ factorisation (L's rows), minimum-norm where [C; B] is rank-deficient
// (exact data: the past outputs lie in the span of the states and past inputs).
MatrixXd oblique_map(const MatrixXd& L, const std::vector<Index>& a, const std::vector<Index>& c,
                     const std::vector<Index>& b) {
  std::vector<Index> cb = c;
  cb.insert(cb.end(), b.begin(), b.end());
  // The minimum-norm solve by SVD: Eigen 3.4.0's CompleteOrthogonalDecomposition::solve read uninitialised
  // memory on these rank-deficient systems (valgrind), and a GUI job on noise-free data then proposed order 1
  // for an order-2 system. The matrix has only 2s(m + p) columns.
  const MatrixXd M = L(cb, Eigen::all).transpose();
  Eigen::JacobiSVD<MatrixXd> svd(M, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-11);
  const MatrixXd rhs = L(a, Eigen::all).transpose();
  return svd.solve(rhs).transpose().leftCols(static_cast<Index>(c.size()));
}

struct Projection {
  MatrixXd weighted;    // the matrix whose SVD gives Γ
  MatrixXd w1, w1_inv;  // row weighting (identity unless CVA)
  MatrixXd now, next;   // O_i = now · w_p[k] (s past samples), O_{i+1} = next · w_p⁺[k] (s + 1 past samples)
};

Projection weighted_projection(const MatrixXd& R, const HankelLayout& h, SubspaceWeighting w) {
  const MatrixXd L = R.transpose();
  const Index sm = h.s * h.m, sp = h.s * h.p, m = h.m, p = h.p;
  const Index up = h.wp(), yp = h.yp(), yf = h.yf();
  // O_i = Y_f /_{U_f} W_p, and O_{i+1} = Y_f⁻ /_{U_f⁻} W_p⁺ with one block row moved from the future to the past
  // (W_p⁺ = [U_p; u_s; Y_p; y_s], ordered as the window [u(k−s … k), y(k−s … k)]).
  const auto wp = row_set({{up, sm}, {yp, sp}}), uf = row_set({{0, sm}}), yfr = row_set({{yf, sp}});
  const auto wp_next = row_set({{up, sm}, {0, m}, {yp, sp}, {yf, p}});
  Projection pr;
  pr.now = oblique_map(L, yfr, wp, uf);
  pr.next = oblique_map(L, row_set({{yf + p, sp - p}}), wp_next, row_set({{m, sm - m}}));
  MatrixXd O = pr.now * L(wp, Eigen::all);  // O_i's coefficients on the orthonormal rows
  pr.w1 = pr.w1_inv = MatrixXd::Identity(sp, sp);
  if (w != SubspaceWeighting::Unit) O.leftCols(sm).setZero();  // · Π⊥_{U_f}: U_f spans the first sm rows of Q
  if (w == SubspaceWeighting::Cva) {
    MatrixXd Yf = L(yfr, Eigen::all);
    Yf.leftCols(sm).setZero();
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(Yf * Yf.transpose());  // Y_f Π⊥ Y_fᵀ
    const Eigen::VectorXd lam = es.eigenvalues().cwiseMax(1e-14 * es.eigenvalues().maxCoeff());
    pr.w1 = es.eigenvectors() * lam.cwiseSqrt().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
    pr.w1_inv = es.eigenvectors() * lam.cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
  }
  pr.weighted = pr.w1 * O;
  return pr;
}

// Compressed rows [x̂[k], u[k], y[k], x̂[k+1]], k = s … N−1: x̂[k] = Γ^† O_i from the s samples before k, and
// x̂[k+1] = Γ⁻^† O_{i+1} from the s + 1 samples up to k (N4SID's two state sequences, which keeps the
// regression consistent where one window length for both would bias A by the predictor's decay over s).
CompressedData state_regression_data(const TimeMajor& data, const HankelLayout& h, const MatrixXd& map_now,
                                     const MatrixXd& map_next, const SubspaceOptions& o) {
  const Index N = data.u.rows(), n = map_now.rows();
  CompressedData acc(2 * n + h.m + h.p);
  const Index chunk = std::min<Index>(o.chunk_rows, N - h.s);
  MatrixXd past(chunk, h.past()), past_next(chunk, h.past() + h.m + h.p), rows(chunk, acc.columns());
  for (Index k0 = h.s; k0 < N; k0 += chunk) {
    const Index c = std::min(chunk, N - k0);
    fill_windows(past, 0, data.u, k0 - h.s, h.s, c);
    fill_windows(past, h.s * h.m, data.y, k0 - h.s, h.s, c);
    fill_windows(past_next, 0, data.u, k0 - h.s, h.s + 1, c);
    fill_windows(past_next, (h.s + 1) * h.m, data.y, k0 - h.s, h.s + 1, c);
    rows.block(0, 0, c, n).noalias() = past.topRows(c) * map_now.transpose();
    fill_windows(rows, n, data.u, k0, 1, c);
    fill_windows(rows, n + h.m, data.y, k0, 1, c);
    rows.block(0, n + h.m + h.p, c, n).noalias() = past_next.topRows(c) * map_next.transpose();
    acc.add_rows(rows.topRows(c));
    report(o, 0.8 + 0.15 * double(k0 + c - h.s) / double(N - h.s), "subspace: regressing the state sequence");
  }
  return acc;
}

struct Matrices {
  MatrixXd A, B, C, D;
};

// B and D (and x0) minimising the simulation error with A and C fixed: y[k] = C Aᵏ x0 + C Σ A^{k−1−τ} B u[τ] + D u[k]
// is linear in (vec B, x0, vec D); W[k] = ∂x[k]/∂(vec B, x0) follows W[k+1] = A W[k] + [u[k]ᵀ ⊗ I, 0].
// In A's modal form every n × n block of W (one per input, and x0's) stays block diagonal like Λ, so the
// recursion costs O(n m) a sample instead of O(n² (n m + n)) (the regression's parameters are then those of
// V⁻¹B and V⁻¹x0, an invertible change of variables with the same least-squares fit); the dense recursion is
// kept for an ill-conditioned V.
void output_error_input_matrices(const TimeMajor& data, Matrices& s, bool feedthrough) {
  const Index n = s.A.rows(), m = data.ut.rows(), p = data.yt.rows(), N = data.ut.cols();
  const Index q = n * m + n + (feedthrough ? p * m : 0);
  const std::optional<ModalForm> modal = modal_form(s.A);
  CompressedData acc(q + 1);
  const Index chunk = 1024;
  MatrixXd rows(chunk * p, q + 1), W = MatrixXd::Zero(n, n * m + n), W_next(n, n * m + n);
  W.rightCols(n).setIdentity();
  // Modal: M.block(0, 2 slot, n, 2) holds, in row i, W's slot block's entries in the columns of i's diagonal block.
  const MatrixXd Cm = modal ? MatrixXd(s.C * modal->V) : MatrixXd();
  MatrixXd M = MatrixXd::Zero(n, 2 * (m + 1));
  if (modal)
    for (std::size_t b = 0; b < modal->start.size(); ++b)
      M.block(modal->start[b], 2 * m, modal->size[b], modal->size[b]).setIdentity();
  for (Index k0 = 0; k0 < N; k0 += chunk) {
    const Index c = std::min(chunk, N - k0);
    for (Index r = 0; r < c; ++r) {
      const auto uk = data.ut.col(k0 + r);
      if (modal) {
        const ModalForm& f = *modal;
        for (Index slot = 0; slot <= m; ++slot)
          for (std::size_t b = 0; b < f.start.size(); ++b) {
            const Index o = f.start[b], z = f.size[b];
            for (Index col = 0; col < z; ++col)
              rows.block(r * p, slot * n + o + col, p, 1).noalias() =
                  Cm.middleCols(o, z).lazyProduct(M.block(o, 2 * slot + col, z, 1));
            double* w = &M(o, 2 * slot);  // column-major: w[0] = M(o, ·), w[1] = M(o + 1, ·), w[n] = next column
            const double input = slot < m ? uk(slot) : 0.0;
            if (z == 1) {
              w[0] = f.a[b] * w[0] + input;
            } else {  // [a b; −b a] times the 2×2 block, plus input·I
              const double a = f.a[b], bb = f.b[b];
              const double w00 = w[0], w10 = w[1], w01 = w[n], w11 = w[n + 1];
              w[0] = a * w00 + bb * w10 + input, w[1] = -bb * w00 + a * w10;
              w[n] = a * w01 + bb * w11, w[n + 1] = -bb * w01 + a * w11 + input;
            }
          }
      } else {
        // lazyProduct: for these small operands the general (packing, blocked) product cost more per sample
        // than the arithmetic itself.
        rows.block(r * p, 0, p, n * m + n).noalias() = s.C.lazyProduct(W);
        W_next.noalias() = s.A.lazyProduct(W);
        W.swap(W_next);
        for (Index j = 0; j < m; ++j) W.block(0, j * n, n, n).diagonal().array() += uk(j);
      }
      if (feedthrough)
        for (Index j = 0; j < m; ++j) rows.block(r * p, n * m + n + j * p, p, p) = uk(j) * MatrixXd::Identity(p, p);
      rows.block(r * p, q, p, 1) = data.yt.col(k0 + r);
    }
    acc.add_rows(rows.topRows(c * p));
  }
  const Eigen::VectorXd theta = solve_least_squares(acc.R().leftCols(q), acc.R().col(q), "subspace input matrices");
  s.B = theta.head(n * m).reshaped(n, m);
  if (modal) s.B = (modal->V * s.B).eval();
  s.D = feedthrough ? MatrixXd(theta.tail(p * m).reshaped(p, m)) : MatrixXd::Zero(p, m);
}

// A and C from the shift invariance Γ↑ A = Γ↓ and the first block row of Γ (both methods, as SLICOT's IB01BD);
// B and D by the simulation error when A is stable. An unstable A (a plant identified under feedback) makes
// the simulation regression meaningless; then all four come from the state-sequence regression
// [x̂[k+1]; y[k]] = [A B; C D] [x̂[k]; u[k]] (N4SID's first algorithm), which needs no simulation.
Matrices regress_system(const CompressedData& acc, const MatrixXd& gamma, const HankelLayout& h, Index n,
                        const TimeMajor& data, const SubspaceOptions& o) {
  const MatrixXd& R = acc.R();
  const Index m = h.m, p = h.p;
  Matrices s;
  const Index rows = (h.s - 1) * p;
  s.A = solve_least_squares(gamma.topRows(rows), gamma.bottomRows(rows), "subspace shift invariance");
  s.C = gamma.topRows(p);
  if (spectral_radius(s.A) < 1) {
    output_error_input_matrices(data, s, o.feedthrough);
    return s;
  }
  const MatrixXd X = R.leftCols(n), Y = R.middleCols(n + m, p), Xn = R.rightCols(n);
  const MatrixXd XU = R.leftCols(n + m);
  const MatrixXd AB = solve_least_squares(XU, Xn, "subspace state equation").transpose();
  s.A = AB.leftCols(n), s.B = AB.rightCols(m);
  if (o.feedthrough) {
    const MatrixXd CD = solve_least_squares(XU, Y, "subspace output equation").transpose();
    s.C = CD.leftCols(n), s.D = CD.rightCols(m);
  } else {
    s.C = solve_least_squares(X, Y, "subspace output equation").transpose();
    s.D = MatrixXd::Zero(p, m);
  }
  return s;
}

SubspaceWeighting resolved(const SubspaceOptions& o) {
  if (o.weighting != SubspaceWeighting::Default) return o.weighting;
  return o.method == SubspaceMethod::N4sid ? SubspaceWeighting::Cva : SubspaceWeighting::Moesp;
}

}  // namespace

const char* to_string(SubspaceMethod m) { return m == SubspaceMethod::N4sid ? "n4sid" : "moesp"; }

const char* to_string(HankelFactorisation f) {
  return f == HankelFactorisation::Cholesky ? "Cholesky of its correlations" : "QR";
}

const char* to_string(SubspaceWeighting w) {
  switch (w) {
    case SubspaceWeighting::Unit: return "unit";
    case SubspaceWeighting::Moesp: return "moesp";
    case SubspaceWeighting::Cva: return "cva";
    default: return "default";
  }
}

int order_from_singular_values(const Eigen::VectorXd& sv, int max_order) {
  const int last = std::min<int>(max_order, static_cast<int>(sv.size()) - 1);
  require(last >= 1, "order selection", "needs at least two singular values");
  const double floor = 1e-12 * sv(0);
  int best = 1;
  double best_gap = -1;
  for (int n = 1; n <= last; ++n) {
    const double gap = std::log(std::max(sv(n - 1), floor) / std::max(sv(n), floor));
    if (gap > best_gap) best_gap = gap, best = n;
  }
  return best;
}

namespace {

// subspace_identify on signals of unit spread (SignalScaling): every threshold below is relative.
SubspaceResult identify_scaled(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, double Ts,
                               const SubspaceOptions& o) {
  require(o.order >= 0 && o.max_order >= 1 && o.block_rows >= 0 && o.chunk_rows >= 1, "subspace identification",
          "order, max_order, block_rows and chunk_rows must be positive (order 0 = proposed)");
  require(o.cholesky_max_condition >= 0, "subspace identification",
          "cholesky_max_condition must be a condition number ≥ 0 (0 = always the QR), got " +
              format_number(o.cholesky_max_condition));
  const int s = o.block_rows > 0 ? o.block_rows : std::max((o.order > 0 ? o.order : o.max_order) + 1, 10);
  require(o.order < s, "subspace identification",
          "order " + std::to_string(o.order) + " must be less than the " + std::to_string(s) + " block rows");
  const HankelLayout h{s, u.cols(), y.cols()};
  IdentificationData d{u, y, Ts, {}, {}};
  check_identification_data(d, h.width() + 2 * s - 1, "subspace identification");
  const TimeMajor data{u, y, u.transpose(), y.transpose()};

  const HankelFactor factor = hankel_factor(data, h, o);
  const MatrixXd& R = factor.R;

  require_persistent_excitation(R, h);
  const SubspaceWeighting weighting = resolved(o);
  const Projection pr = weighted_projection(R, h, weighting);
  Eigen::BDCSVD<MatrixXd> svd(pr.weighted, Eigen::ComputeThinU);
  const Eigen::VectorXd sv = svd.singularValues();
  const bool proposed = o.order == 0;
  const int n = proposed ? order_from_singular_values(sv, std::min(o.max_order, s - 1)) : o.order;
  require(sv(n - 1) > 1e-12 * sv(0), "subspace identification",
          "the data determine only " + std::to_string((sv.array() > 1e-12 * sv(0)).count()) + " states; order " +
              std::to_string(n) + " is not identifiable from them");

  // Γ = W1⁻¹ U1 S1^{1/2}; Γ^† = S1^{-1/2} U1ᵀ W1.
  const Eigen::VectorXd root = sv.head(n).cwiseSqrt();
  const MatrixXd U1 = svd.matrixU().leftCols(n);
  const MatrixXd gamma = pr.w1_inv * U1 * root.asDiagonal();
  const MatrixXd map_now = solve_least_squares(gamma, pr.now, "subspace state sequence");
  const MatrixXd map_next = solve_least_squares(gamma.topRows((s - 1) * h.p), pr.next, "subspace state sequence");

  const CompressedData acc = state_regression_data(data, h, map_now, map_next, o);

  const Matrices sys = regress_system(acc, gamma, h, n, data, o);
  // Residual covariances of the two equations (their compressed rows), for the Kalman gain.
  const MatrixXd& Rs = acc.R();
  MatrixXd res_rows(Rs.rows(), n + h.p);
  res_rows << Rs.rightCols(n) - Rs.leftCols(n) * sys.A.transpose() - Rs.middleCols(n, h.m) * sys.B.transpose(),
      Rs.middleCols(n + h.m, h.p) - Rs.leftCols(n) * sys.C.transpose() - Rs.middleCols(n, h.m) * sys.D.transpose();
  const MatrixXd cov = res_rows.transpose() * res_rows / double(acc.rows_seen());
  MatrixXd Rv = cov.bottomRightCorner(h.p, h.p);
  Rv.diagonal().array() += 1e-12 * y.squaredNorm() / double(y.size());  // exact data: Rv = 0
  std::string gain_note = "K from the Riccati equation of the residual covariances";
  MatrixXd K;
  try {
    K = kalman_gain(sys.A, sys.C, cov.topLeftCorner(n, n), Rv, cov.topRightCorner(n, h.p));
  } catch (const NumericalFailure& e) {
    K = MatrixXd::Zero(n, h.p);
    gain_note = std::string("K = 0 (") + e.what() + ")";
  }
  const std::string description =
      std::string(o.method == SubspaceMethod::N4sid ? "N4SID" : "MOESP") + ", " + to_string(weighting) + " weighting, " +
      std::to_string(s) + " block rows, order " + std::to_string(n) + (proposed ? " (largest singular-value gap)" : "") +
      (o.feedthrough ? ", D estimated" : ", no feedthrough") + ", Hankel factor by " + to_string(factor.method) +
      hankel_condition_note(factor) + ", " + gain_note;
  report(o, 1.0, "subspace: done");
  return {InnovationsModel{lti::StateSpace(sys.A, sys.B, sys.C, sys.D, Ts), K, cov.bottomRightCorner(h.p, h.p)},
          sv, n, proposed, s, o.method, weighting, factor.method, factor.condition, description};
}

}  // namespace

SubspaceResult subspace_identify(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, double Ts,
                                 const SubspaceOptions& o) {
  const SignalScaling scaling = SignalScaling::of(u, y);
  SubspaceResult r = identify_scaled(scaling.scaled_inputs(u), scaling.scaled_outputs(y), Ts, o);
  r.model = scaling.to_signal_units(r.model);
  r.description += ", on signals scaled to unit spread";
  return r;
}

}  // namespace ambstudio::ident
