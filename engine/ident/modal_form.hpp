#pragma once
// The real modal form A = V Λ V⁻¹ of a state matrix, in which a state recursion costs O(n) a sample instead
// of O(n²): Λ is block diagonal with a 1×1 block λ per real eigenvalue and a 2×2 block [a b; −b a] per
// complex pair a ± ib (V's columns Re v, Im v). The simulation-error regression of B and D (subspace.cpp)
// and PEM's sensitivity recursion (pem.cpp) run in it.
#include <Eigen/Dense>
#include <optional>
#include <vector>

namespace ambstudio::ident {

struct ModalForm {
  Eigen::MatrixXd V;
  std::vector<Eigen::Index> start, size;  ///< the diagonal blocks
  std::vector<double> a, b;               ///< block k: λ = a (1×1) or a ± ib (2×2)
};

/// Empty when V is ill-conditioned (σ_min(V) ≤ 1e-6 σ_max(V): repeated or nearly defective eigenvalues), where
/// computing in that basis would lose accuracy.
std::optional<ModalForm> modal_form(const Eigen::MatrixXd& A);

}  // namespace ambstudio::ident
