#pragma once
// StateSpace: a continuous (Ts = 0) or discrete (Ts > 0, seconds) MIMO LTI system
//   continuous: x' = A x + B u,        y = C x + D u
//   discrete:   x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]
// with a name and unit for every input, output and state (reference (3.4)/(3.5), (D.1)).
#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

namespace ambstudio::lti {

/// A named signal of a system: an input, an output or a state. Units are SI symbols ("m", "A", "V").
struct Signal {
  std::string name;
  std::string unit;
};
inline bool operator==(const Signal& a, const Signal& b) { return a.name == b.name && a.unit == b.unit; }

class StateSpace {
 public:
  /// Checks the dimensions (A n×n, B n×m, C p×n, D p×m), finiteness and Ts ≥ 0;
  /// names default to u1…, y1…, x1… . Throws InvalidInput naming the offending matrix.
  StateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D, double Ts = 0.0);
  /// A static gain y = D u (no states).
  static StateSpace gain(const Eigen::MatrixXd& D, double Ts = 0.0);

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::MatrixXd& D() const { return D_; }
  double Ts() const { return Ts_; }
  bool is_discrete() const { return Ts_ > 0.0; }

  int num_states() const { return static_cast<int>(A_.rows()); }
  int num_inputs() const { return static_cast<int>(B_.cols()); }
  int num_outputs() const { return static_cast<int>(C_.rows()); }

  const std::vector<Signal>& inputs() const { return inputs_; }
  const std::vector<Signal>& outputs() const { return outputs_; }
  const std::vector<Signal>& states() const { return states_; }
  void set_inputs(std::vector<Signal> s);
  void set_outputs(std::vector<Signal> s);
  void set_states(std::vector<Signal> s);
  /// Renames signals only (units kept); sizes must match.
  void set_input_names(const std::vector<std::string>& names);
  void set_output_names(const std::vector<std::string>& names);

  /// Index of the input/output with this name; throws InvalidInput if absent.
  int input_index(const std::string& name) const;
  int output_index(const std::string& name) const;

  /// Free-form provenance ("method": "n4sid", "source": "file.csv", ...), written to model files.
  std::map<std::string, std::string> meta;

  /// Subsystem from the listed input and output indices (MATLAB's sys(outputs, inputs)).
  StateSpace select(const std::vector<int>& output_indices, const std::vector<int>& input_indices) const;

 private:
  Eigen::MatrixXd A_, B_, C_, D_;
  double Ts_ = 0.0;
  std::vector<Signal> inputs_, outputs_, states_;
};

/// Default names prefix1, prefix2, … with empty units.
std::vector<Signal> numbered_signals(const std::string& prefix, int count);

}  // namespace ambstudio::lti
