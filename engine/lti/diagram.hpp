#pragma once
// Diagram: named LTI blocks with named input and output ports, wired port to port and reduced to one
// StateSpace (the composition style of Drake's DiagramBuilder; MATLAB's connect). Ports are addressed as
// "block.port", where port is the block's input or output signal name. This is how the closed loop of
// figure 3.14 (controller, amplifier, plant, self-sensing module) is assembled.
#include <map>
#include <string>
#include <vector>

#include "lti/state_space.hpp"

namespace ambstudio::lti {

/// A static summing junction: output "out" = Σ signs[i] · input "in<i+1>"; signs is a string of '+'/'-'.
StateSpace sum_block(const std::string& signs, double Ts = 0.0);

class Diagram {
 public:
  /// Adds a block; its name must be unique and contain no '.'.
  void add(const std::string& name, StateSpace block);
  /// Feeds block output `from` ("G.y") into block input `to` ("K.e"). Each input takes exactly one source.
  void connect(const std::string& from, const std::string& to);
  /// Declares an external input that feeds the listed block inputs.
  void expose_input(const std::string& name, const std::vector<std::string>& to);
  /// Declares an external output equal to a block's output or to a block's input signal.
  void expose_output(const std::string& name, const std::string& port);

  struct BuildOptions {
    /// Also expose every block output and block input as outputs named "block.port" (after the declared
    /// ones), so that a simulation can return the internal signals of the interconnection.
    bool expose_internal_signals = false;
  };
  /// Reduces the wiring to one StateSpace. Throws InvalidInput for unknown or unconnected ports and
  /// NumericalFailure for a singular algebraic loop.
  StateSpace build(const BuildOptions& options) const;
  StateSpace build() const { return build(BuildOptions{}); }

 private:
  struct PortRef {
    int block;
    int index;
    bool is_output;
  };
  PortRef resolve(const std::string& port) const;

  std::vector<std::string> names_;
  std::vector<StateSpace> blocks_;
  std::map<std::pair<int, int>, PortRef> sources_;  ///< (block, input) → output source (or external input)
  std::vector<std::string> external_inputs_;
  std::vector<std::pair<std::string, PortRef>> external_outputs_;
};

}  // namespace ambstudio::lti
