#include "pipeline/amb_loop_model.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "lti/diagram.hpp"

namespace ambstudio::pipeline {
namespace {

bool has_input(const lti::StateSpace& block, const std::string& name) {
  const auto& in = block.inputs();
  return std::any_of(in.begin(), in.end(), [&](const lti::Signal& s) { return s.name == name; });
}

}  // namespace

lti::StateSpace close_amb_loop(const AmbLoopModels& m) {
  const bool self_sensing = m.amplifier.has_value() || m.self_sensing.has_value();
  require(!self_sensing || (m.amplifier && m.self_sensing), "closed loop",
          "a self-sensing loop needs both the amplifier and the DCM model");
  const double Ts = m.controller.Ts();
  lti::Diagram d;
  d.add("K", m.controller);
  d.add("G", m.plant);
  // The controller's other ports (an uncertainty's w and z) come first, as an upper LFT's channels do.
  std::vector<lti::Signal> inputs, outputs;
  for (const auto& s : m.controller.inputs())
    if (s.name != "e_x" && s.name != "e_y") d.expose_input(s.name, {"K." + s.name}), inputs.push_back(s);
  for (const auto& s : m.controller.outputs())
    if (s.name != "u_x" && s.name != "u_y") d.expose_output(s.name, "K." + s.name), outputs.push_back(s);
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
    d.add("P", *m.amplifier);
    d.add("S", *m.self_sensing);
    d.connect("u_x.out", "P.u_x");
    d.connect("u_y.out", "P.u_y");
    for (const char* axis : {"x", "y"})
      if (has_input(*m.amplifier, axis)) d.connect(std::string("G.") + axis, std::string("P.") + axis);
    for (const char* coil : {"i1", "i2", "i3", "i4"}) d.connect(std::string("P.") + coil, std::string("G.") + coil);
    d.connect("P.i1", "S.i1");
    if (has_input(*m.self_sensing, "y")) d.connect("G.y", "S.y");
    d.connect("S.y_dcm", "e_y.in2");
  }
  lti::StateSpace loop = d.build();
  inputs.insert(inputs.end(), {{"r1_x", "m"}, {"r1_y", "m"}, {"r2_x", "A"}, {"r2_y", "A"}});
  outputs.insert(outputs.end(), {{"x", "m"}, {"y", "m"}});
  loop.set_inputs(inputs);
  loop.set_outputs(outputs);
  return loop;
}

}  // namespace ambstudio::pipeline
