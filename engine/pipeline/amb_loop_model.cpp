#include "pipeline/amb_loop_model.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "lti/diagram.hpp"

namespace ambstudio::pipeline {
namespace {

using Strings = std::vector<std::string>;

bool has_input(const lti::StateSpace& block, const std::string& name) {
  const auto& in = block.inputs();
  return std::any_of(in.begin(), in.end(), [&](const lti::Signal& s) { return s.name == name; });
}

bool listed(const Strings& names, const std::string& name) { return std::find(names.begin(), names.end(), name) != names.end(); }

/// A block of the loop and the ports the loop wires itself.
struct LoopBlock {
  std::string name;
  const lti::StateSpace* model;
  Strings wired_inputs, wired_outputs;
};

std::vector<LoopBlock> loop_blocks(const AmbLoopModels& m, bool self_sensing) {
  const Strings coils = {"i1", "i2", "i3", "i4"};
  std::vector<LoopBlock> b = {{"K", &m.controller, {"e_x", "e_y"}, {"u_x", "u_y"}}};
  if (!self_sensing) return b.push_back({"G", &m.plant, {"u_x", "u_y"}, {"x", "y"}}), b;
  b.push_back({"P", &*m.amplifier, {"u_x", "u_y", "x", "y"}, coils});
  b.push_back({"G", &m.plant, coils, {"x", "y"}});
  b.push_back({"S", &*m.self_sensing, {"i1", "y"}, {"y_dcm"}});
  return b;
}

}  // namespace

lti::StateSpace close_amb_loop(const AmbLoopModels& m, const AmbLoopOptions& options) {
  const bool self_sensing = m.amplifier.has_value() || m.self_sensing.has_value();
  require(!self_sensing || (m.amplifier && m.self_sensing), "closed loop",
          "a self-sensing loop needs both the amplifier and the DCM model");
  const double Ts = m.controller.Ts();
  lti::Diagram d;
  // The blocks' other ports (an uncertainty's w and z) come first, as an upper LFT's channels do.
  std::vector<lti::Signal> inputs, outputs;
  for (const LoopBlock& b : loop_blocks(m, self_sensing)) {
    d.add(b.name, *b.model);
    for (const auto& s : b.model->inputs())
      if (!listed(b.wired_inputs, s.name)) d.expose_input(s.name, {b.name + "." + s.name}), inputs.push_back(s);
    for (const auto& s : b.model->outputs())
      if (!listed(b.wired_outputs, s.name)) d.expose_output(s.name, b.name + "." + s.name), outputs.push_back(s);
  }
  for (const char* axis : {"x", "y"}) {
    const std::string a = axis;
    d.add("e_" + a, lti::sum_block("+-", Ts));  // e = r1 − measured
    d.add("u_" + a, lti::sum_block("++", Ts));  // u = K e + r2
    d.connect("e_" + a + ".out", "K.e_" + a);
    d.connect("K.u_" + a, "u_" + a + ".in1");
    d.expose_output(a, "G." + a);
  }
  d.expose_input("r1_x", {"e_x.in1"});
  d.expose_input("r1_y", {"e_y.in1"});
  d.expose_input("r2_x", {"u_x.in2"});
  d.expose_input("r2_y", {"u_y.in2"});
  d.connect("G.x", "e_x.in2");
  if (!self_sensing) {
    d.connect("G.y", "e_y.in2");
    d.connect("u_x.out", "G.u_x");
    d.connect("u_y.out", "G.u_y");
  } else {
    d.connect("u_x.out", "P.u_x");
    d.connect("u_y.out", "P.u_y");
    for (const char* axis : {"x", "y"})
      if (has_input(*m.amplifier, axis)) d.connect(std::string("G.") + axis, std::string("P.") + axis);
    for (const char* coil : {"i1", "i2", "i3", "i4"}) d.connect(std::string("P.") + coil, std::string("G.") + coil);
    d.connect("P.i1", "S.i1");
    if (has_input(*m.self_sensing, "y")) d.connect("G.y", "S.y");
    d.connect("S.y_dcm", "e_y.in2");
  }
  inputs.insert(inputs.end(), {{"r1_x", "m"}, {"r1_y", "m"}, {"r2_x", "A"}, {"r2_y", "A"}});
  outputs.insert(outputs.end(), {{"x", "m"}, {"y", "m"}});
  if (options.subsystem_signals) {
    for (const char* axis : {"x", "y"}) d.expose_output(std::string("u_") + axis, std::string("u_") + axis + ".out");
    outputs.insert(outputs.end(), {{"u_x", "A"}, {"u_y", "A"}});
    if (self_sensing) {
      for (const char* coil : {"i1", "i2", "i3", "i4"}) d.expose_output(coil, std::string("P.") + coil), outputs.push_back({coil, "A"});
      d.expose_output("y_dcm", "S.y_dcm"), outputs.push_back({"y_dcm", "m"});
    }
  }
  lti::StateSpace loop = d.build();
  loop.set_inputs(inputs);
  loop.set_outputs(outputs);
  return loop;
}

}  // namespace ambstudio::pipeline
