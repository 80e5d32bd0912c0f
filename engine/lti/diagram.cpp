#include "lti/diagram.hpp"

#include "core/errors.hpp"
#include "lti/interconnect.hpp"

namespace ambstudio::lti {
namespace {
constexpr int kExternal = -1;
}

StateSpace sum_block(const std::string& signs, double Ts) {
  require(!signs.empty(), "sum_block", "needs at least one sign");
  Eigen::MatrixXd D(1, signs.size());
  std::vector<Signal> in;
  for (size_t i = 0; i < signs.size(); ++i) {
    require(signs[i] == '+' || signs[i] == '-', "sum_block", "signs must be '+' or '-', got '" + signs + "'");
    D(0, i) = signs[i] == '+' ? 1.0 : -1.0;
    in.push_back({"in" + std::to_string(i + 1), ""});
  }
  StateSpace s = StateSpace::gain(D, Ts);
  s.set_inputs(in);
  s.set_outputs({{"out", ""}});
  return s;
}

void Diagram::add(const std::string& name, StateSpace block) {
  require(!name.empty() && name.find('.') == std::string::npos, "Diagram::add",
          "block name '" + name + "' must be non-empty and contain no '.'");
  for (const auto& n : names_) require(n != name, "Diagram::add", "duplicate block name '" + name + "'");
  names_.push_back(name);
  blocks_.push_back(std::move(block));
}

Diagram::PortRef Diagram::resolve(const std::string& port) const {
  const auto dot = port.find('.');
  require(dot != std::string::npos, "Diagram port '" + port + "'", "expected 'block.port'");
  const std::string b = port.substr(0, dot), p = port.substr(dot + 1);
  for (size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] != b) continue;
    const auto& blk = blocks_[i];
    for (int k = 0; k < blk.num_outputs(); ++k)
      if (blk.outputs()[k].name == p) return {int(i), k, true};
    for (int k = 0; k < blk.num_inputs(); ++k)
      if (blk.inputs()[k].name == p) return {int(i), k, false};
    throw InvalidInput("Diagram port '" + port + "': block '" + b + "' has no port named '" + p + "'");
  }
  throw InvalidInput("Diagram port '" + port + "': no block named '" + b + "'");
}

void Diagram::connect(const std::string& from, const std::string& to) {
  const PortRef src = resolve(from), dst = resolve(to);
  require(src.is_output, "Diagram::connect", "'" + from + "' is an input port; a connection starts at an output");
  require(!dst.is_output, "Diagram::connect", "'" + to + "' is an output port; a connection ends at an input");
  require(!sources_.count({dst.block, dst.index}), "Diagram::connect",
          "input '" + to + "' is already connected (use sum_block to add signals)");
  sources_[{dst.block, dst.index}] = src;
}

void Diagram::expose_input(const std::string& name, const std::vector<std::string>& to) {
  for (const auto& n : external_inputs_) require(n != name, "Diagram::expose_input", "duplicate input '" + name + "'");
  const int index = static_cast<int>(external_inputs_.size());
  external_inputs_.push_back(name);
  for (const auto& port : to) {
    const PortRef dst = resolve(port);
    require(!dst.is_output, "Diagram::expose_input", "'" + port + "' is an output port");
    require(!sources_.count({dst.block, dst.index}), "Diagram::expose_input", "input '" + port + "' is already connected");
    sources_[{dst.block, dst.index}] = {kExternal, index, true};
  }
}

void Diagram::expose_output(const std::string& name, const std::string& port) {
  external_outputs_.emplace_back(name, resolve(port));
}

StateSpace Diagram::build(const BuildOptions& options) const {
  require(!blocks_.empty(), "Diagram::build", "the diagram has no blocks");
  // Prefix every signal with its block name so the appended system's names stay unique.
  std::vector<int> in_offset, out_offset;
  StateSpace all = blocks_.front();
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (i > 0) all = append(all, blocks_[i]);
  }
  int mi = 0, po = 0;
  std::vector<Signal> states;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    in_offset.push_back(mi);
    out_offset.push_back(po);
    mi += blocks_[i].num_inputs();
    po += blocks_[i].num_outputs();
    for (auto s : blocks_[i].states()) states.push_back({names_[i] + "." + s.name, s.unit});
  }
  auto row_of = [&](const PortRef& r) { return (r.is_output ? out_offset : in_offset)[r.block] + r.index; };

  std::vector<std::pair<std::string, PortRef>> outs = external_outputs_;
  std::vector<Signal> out_signals;
  for (const auto& [name, ref] : outs) {
    const auto& blk = blocks_[ref.block];
    out_signals.push_back({name, (ref.is_output ? blk.outputs() : blk.inputs())[ref.index].unit});
  }
  if (options.expose_internal_signals) {
    for (size_t i = 0; i < blocks_.size(); ++i) {
      for (int k = 0; k < blocks_[i].num_outputs(); ++k) {
        outs.push_back({"", {int(i), k, true}});
        out_signals.push_back({names_[i] + "." + blocks_[i].outputs()[k].name, blocks_[i].outputs()[k].unit});
      }
      for (int k = 0; k < blocks_[i].num_inputs(); ++k) {
        outs.push_back({"", {int(i), k, false}});
        out_signals.push_back({names_[i] + "." + blocks_[i].inputs()[k].name, blocks_[i].inputs()[k].unit});
      }
    }
  }

  const Eigen::Index nw = external_inputs_.size(), nz = outs.size();
  Wiring w{Eigen::MatrixXd::Zero(mi, po), Eigen::MatrixXd::Zero(mi, nw), Eigen::MatrixXd::Zero(nz, po),
           Eigen::MatrixXd::Zero(nz, mi), Eigen::MatrixXd::Zero(nz, nw)};
  for (size_t i = 0; i < blocks_.size(); ++i)
    for (int k = 0; k < blocks_[i].num_inputs(); ++k) {
      const auto it = sources_.find({int(i), k});
      require(it != sources_.end(), "Diagram::build",
              "input '" + names_[i] + "." + blocks_[i].inputs()[k].name + "' is not connected");
      const PortRef& src = it->second;
      if (src.block == kExternal)
        w.F(in_offset[i] + k, src.index) = 1.0;
      else
        w.E(in_offset[i] + k, row_of(src)) = 1.0;
    }
  for (Eigen::Index r = 0; r < nz; ++r) {
    const PortRef& ref = outs[r].second;
    (ref.is_output ? w.Gy : w.Gu)(r, row_of(ref)) = 1.0;
  }
  StateSpace result = close_wiring(all, w);
  std::vector<Signal> in_signals;
  for (const auto& n : external_inputs_) in_signals.push_back({n, ""});
  result.set_inputs(in_signals);
  result.set_outputs(out_signals);
  result.set_states(states);
  return result;
}

}  // namespace ambstudio::lti
