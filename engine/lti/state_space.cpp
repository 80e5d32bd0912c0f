#include "lti/state_space.hpp"

#include "core/errors.hpp"

namespace ambstudio::lti {
namespace {

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

void require_finite(const Eigen::MatrixXd& M, const char* name) {
  require(M.allFinite(), std::string("StateSpace matrix ") + name, "contains NaN or Inf");
}

void require_count(const std::vector<Signal>& s, int expected, const char* what) {
  require(static_cast<int>(s.size()) == expected, std::string("StateSpace ") + what,
          std::to_string(s.size()) + " names given, expected " + std::to_string(expected));
}

int find_signal(const std::vector<Signal>& s, const std::string& name, const char* what) {
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i].name == name) return static_cast<int>(i);
  throw InvalidInput(std::string("StateSpace: no ") + what + " named '" + name + "'");
}

}  // namespace

std::vector<Signal> numbered_signals(const std::string& prefix, int count) {
  std::vector<Signal> s;
  for (int i = 0; i < count; ++i) s.push_back({prefix + std::to_string(i + 1), ""});
  return s;
}

StateSpace::StateSpace(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D,
                       double Ts)
    : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)), D_(std::move(D)), Ts_(Ts) {
  const auto n = A_.rows();
  require(A_.cols() == n, "StateSpace matrix A", "is " + dims(A_) + ", expected square");
  require(B_.rows() == n, "StateSpace matrix B", "is " + dims(B_) + ", expected " + std::to_string(n) + " rows");
  require(C_.cols() == n, "StateSpace matrix C", "is " + dims(C_) + ", expected " + std::to_string(n) + " columns");
  require(D_.rows() == C_.rows() && D_.cols() == B_.cols(), "StateSpace matrix D",
          "is " + dims(D_) + ", expected " + std::to_string(C_.rows()) + "x" + std::to_string(B_.cols()));
  require_finite(A_, "A");
  require_finite(B_, "B");
  require_finite(C_, "C");
  require_finite(D_, "D");
  require(std::isfinite(Ts_) && Ts_ >= 0.0, "StateSpace Ts", "must be 0 (continuous) or a positive period in seconds");
  inputs_ = numbered_signals("u", num_inputs());
  outputs_ = numbered_signals("y", num_outputs());
  states_ = numbered_signals("x", num_states());
}

StateSpace StateSpace::gain(const Eigen::MatrixXd& D, double Ts) {
  return StateSpace(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, D.cols()), Eigen::MatrixXd(D.rows(), 0), D, Ts);
}

void StateSpace::set_inputs(std::vector<Signal> s) {
  require_count(s, num_inputs(), "inputs");
  inputs_ = std::move(s);
}
void StateSpace::set_outputs(std::vector<Signal> s) {
  require_count(s, num_outputs(), "outputs");
  outputs_ = std::move(s);
}
void StateSpace::set_states(std::vector<Signal> s) {
  require_count(s, num_states(), "states");
  states_ = std::move(s);
}
void StateSpace::set_input_names(const std::vector<std::string>& names) {
  require(static_cast<int>(names.size()) == num_inputs(), "StateSpace inputs", "wrong number of names");
  for (size_t i = 0; i < names.size(); ++i) inputs_[i].name = names[i];
}
void StateSpace::set_output_names(const std::vector<std::string>& names) {
  require(static_cast<int>(names.size()) == num_outputs(), "StateSpace outputs", "wrong number of names");
  for (size_t i = 0; i < names.size(); ++i) outputs_[i].name = names[i];
}

int StateSpace::input_index(const std::string& name) const { return find_signal(inputs_, name, "input"); }
int StateSpace::output_index(const std::string& name) const { return find_signal(outputs_, name, "output"); }

StateSpace StateSpace::select(const std::vector<int>& output_indices, const std::vector<int>& input_indices) const {
  for (int i : output_indices) require(i >= 0 && i < num_outputs(), "StateSpace::select", "output index out of range");
  for (int j : input_indices) require(j >= 0 && j < num_inputs(), "StateSpace::select", "input index out of range");
  const Eigen::Index n = num_states();
  Eigen::MatrixXd B(n, input_indices.size()), C(output_indices.size(), n), D(output_indices.size(), input_indices.size());
  std::vector<Signal> in, out;
  for (size_t j = 0; j < input_indices.size(); ++j) {
    B.col(j) = B_.col(input_indices[j]);
    in.push_back(inputs_[input_indices[j]]);
  }
  for (size_t i = 0; i < output_indices.size(); ++i) {
    C.row(i) = C_.row(output_indices[i]);
    out.push_back(outputs_[output_indices[i]]);
    for (size_t j = 0; j < input_indices.size(); ++j) D(i, j) = D_(output_indices[i], input_indices[j]);
  }
  StateSpace s(A_, B, C, D, Ts_);
  s.set_inputs(in);
  s.set_outputs(out);
  s.set_states(states_);
  s.meta = meta;
  return s;
}

}  // namespace ambstudio::lti
