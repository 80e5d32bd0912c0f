#include "mu/block_structure.hpp"

#include <algorithm>
#include <cctype>

#include "core/errors.hpp"

namespace ambstudio::mu {
namespace {

// A positive count of at most 4 digits: larger blocks are not a μ problem this tool can solve in time.
bool parse_count(const std::string& s, int& value) {
  if (s.empty() || s.size() > 4 || !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  value = std::stoi(s);
  return value >= 1;
}

std::string trimmed_lower(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  std::string t = b == std::string::npos ? "" : s.substr(b, e - b + 1);
  for (char& c : t) c = char(std::tolower(static_cast<unsigned char>(c)));
  return t;
}

UncertaintyBlock parse_block(const std::string& item, int index) {
  const std::string where = "--blocks item " + std::to_string(index + 1) + " '" + item + "'";
  const std::string t = trimmed_lower(item);
  UncertaintyBlock b;
  const std::string rest = t.empty() ? "" : t.substr(1);
  if (!t.empty() && (t[0] == 'r' || t[0] == 'c')) {
    b.kind = t[0] == 'r' ? BlockKind::RepeatedReal : BlockKind::RepeatedComplex;
    require(parse_count(rest, b.outputs), where, "expected rK or cK with a repeat count K ≥ 1 (r1, c2)");
    b.inputs = b.outputs;
    return b;
  }
  if (!t.empty() && t[0] == 'f') {
    b.kind = BlockKind::FullComplex;
    const auto x = rest.find('x');
    require(x != std::string::npos && parse_count(rest.substr(0, x), b.outputs) &&
                parse_count(rest.substr(x + 1), b.inputs),
            where, "expected fMxN with sizes M, N ≥ 1 (f2x2)");
    return b;
  }
  throw InvalidInput(where + ": expected a block rK (repeated real), cK (repeated complex) or fMxN (full complex)");
}

}  // namespace

std::string UncertaintyBlock::text() const {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "r" + std::to_string(…) here.
  std::string s(1, kind == BlockKind::RepeatedReal ? 'r' : kind == BlockKind::RepeatedComplex ? 'c' : 'f');
  s += std::to_string(outputs);
  if (kind == BlockKind::FullComplex) {
    s += 'x';
    s += std::to_string(inputs);
  }
  return s;
}

BlockStructure::BlockStructure(std::vector<UncertaintyBlock> blocks) : blocks_(std::move(blocks)) {
  require(!blocks_.empty(), "block structure", "expected at least one block");
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const auto& b = blocks_[k];
    const std::string where = "block " + std::to_string(k + 1) + " (" + b.text() + ")";
    require(b.outputs >= 1 && b.inputs >= 1, where, "expected sizes ≥ 1");
    require(!b.is_scalar() || b.outputs == b.inputs, where, "a scalar block δI is square");
    output_offsets_.push_back(delta_outputs_);
    input_offsets_.push_back(delta_inputs_);
    delta_outputs_ += b.outputs;
    delta_inputs_ += b.inputs;
  }
}

BlockStructure BlockStructure::parse(const std::string& spec) {
  std::vector<UncertaintyBlock> blocks;
  std::size_t start = 0;
  for (int index = 0;; ++index) {
    const auto comma = spec.find(',', start);
    blocks.push_back(parse_block(spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start), index));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return BlockStructure(std::move(blocks));
}

bool BlockStructure::has_real_blocks() const {
  return std::any_of(blocks_.begin(), blocks_.end(), [](const UncertaintyBlock& b) { return b.is_real(); });
}

bool BlockStructure::all_real() const {
  return std::all_of(blocks_.begin(), blocks_.end(), [](const UncertaintyBlock& b) { return b.is_real(); });
}

std::string BlockStructure::text() const {
  std::string s;
  for (const auto& b : blocks_) {
    if (!s.empty()) s += ',';
    s += b.text();
  }
  return s;
}

void BlockStructure::require_fits(int m_outputs, int m_inputs, const std::string& where) const {
  require(m_outputs == delta_inputs_ && m_inputs == delta_outputs_, where,
          "the blocks " + text() + " take a system with " + std::to_string(delta_inputs_) + " outputs and " +
              std::to_string(delta_outputs_) + " inputs (z to Δ, w from Δ); it has " + std::to_string(m_outputs) +
              " outputs and " + std::to_string(m_inputs) + " inputs");
}

}  // namespace ambstudio::mu
