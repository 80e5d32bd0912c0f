#include "mu/appendix_c.hpp"

#include <sstream>

#include "lti/interconnect.hpp"
#include "lti/transfer_function.hpp"

namespace ambstudio::mu {
namespace {

lti::StateSpace plant() { return lti::to_state_space(lti::TransferFunction{{0.368, 0.264}, {1.0, -1.368, 0.368}, 1.0}); }

lti::StateSpace gain(double k) { return lti::StateSpace::gain(Eigen::MatrixXd::Constant(1, 1, k), 1.0); }

}  // namespace

lti::StateSpace appendix_c_closed_loop(double K) { return lti::feedback(lti::series(gain(K), plant()), gain(1.0)); }

ParametricStudy appendix_c_study() {
  const double K0 = 0.5 * 2.39;  // the midpoint of the reference's stable interval 0 < K < 2.39
  ParametricStudy s;
  s.name = "appendix-c";
  s.M = lti::series(appendix_c_closed_loop(K0), gain(-1.0));  // M = −K₀G/(1 + K₀G)
  s.M.set_input_names({"w_K"});
  s.M.set_output_names({"z_K"});
  s.blocks = BlockStructure::parse("r1");
  s.parameters = {"K"};
  s.nominal = {K0};
  s.description = "G_P(z) = (0.368 z + 0.264)/(z^2 - 1.368 z + 0.368), T = 1 s (C.1); K = 1.195 (1 + delta)";
  s.fmin_hz = 1e-4, s.fmax_hz = 0.5;  // T = 1 s: up to Nyquist
  return s;
}

std::string margin_in_units(const ParametricStudy& s, double margin) {
  std::ostringstream t;
  for (std::size_t i = 0; i < s.parameters.size(); ++i) {
    const double p0 = s.nominal[i];
    t << (i ? "; " : "") << s.parameters[i] << " may vary by \u00b1" << 100 * margin << " % about " << p0 << " ("
      << p0 * (1 - margin) << " < " << s.parameters[i] << " < " << p0 * (1 + margin) << ")";
  }
  return t.str();
}

}  // namespace ambstudio::mu
