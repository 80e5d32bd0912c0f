#pragma once
// The structure of the uncertainty Δ = diag(Δ_1, …, Δ_k) in the loop w = Δ z, z = M w (reference (4.5)–(4.9),
// DESIGN.md "Block structures"): each block a repeated real scalar δI_K (rK), a repeated complex scalar
// δI_K (cK), or a full complex matrix Δ_i of M outputs by N inputs (fMxN). M then has Σ inputs-of-Δ rows
// (its outputs z feed Δ) and Σ outputs-of-Δ columns.
#include <string>
#include <vector>

namespace ambstudio::mu {

enum class BlockKind { RepeatedReal, RepeatedComplex, FullComplex };

struct UncertaintyBlock {
  BlockKind kind = BlockKind::RepeatedReal;
  int outputs = 1;  ///< rows of Δ_i (the repeat count K for a scalar block)
  int inputs = 1;   ///< columns of Δ_i (= outputs for a scalar block)

  bool is_real() const { return kind == BlockKind::RepeatedReal; }
  bool is_scalar() const { return kind != BlockKind::FullComplex; }
  /// "r2", "c1", "f2x3".
  std::string text() const;
};

class BlockStructure {
 public:
  BlockStructure() = default;
  /// Checks every block (sizes ≥ 1, scalar blocks square). Throws InvalidInput naming the block.
  explicit BlockStructure(std::vector<UncertaintyBlock> blocks);
  /// Parses "r2,r2,c1,f4x2" (case and blanks around commas ignored). Throws InvalidInput naming the item
  /// and what was expected.
  static BlockStructure parse(const std::string& spec);

  const std::vector<UncertaintyBlock>& blocks() const { return blocks_; }
  int size() const { return static_cast<int>(blocks_.size()); }
  /// Σ rows of the blocks: the number of Δ outputs = the number of M inputs (w).
  int delta_outputs() const { return delta_outputs_; }
  /// Σ columns of the blocks: the number of Δ inputs = the number of M outputs (z).
  int delta_inputs() const { return delta_inputs_; }
  /// First row (Δ output) and column (Δ input) of block k inside Δ.
  int output_offset(int k) const { return output_offsets_.at(k); }
  int input_offset(int k) const { return input_offsets_.at(k); }
  bool has_real_blocks() const;
  bool all_real() const;
  /// "r2,r2,f4x2".
  std::string text() const;

  /// Throws InvalidInput unless an M with these many outputs and inputs fits (where names M, e.g. a file).
  void require_fits(int m_outputs, int m_inputs, const std::string& where) const;

 private:
  std::vector<UncertaintyBlock> blocks_;
  std::vector<int> output_offsets_, input_offsets_;
  int delta_outputs_ = 0, delta_inputs_ = 0;
};

}  // namespace ambstudio::mu
