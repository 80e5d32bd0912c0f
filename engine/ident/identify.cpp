#include "ident/identify.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "lti/analysis.hpp"

namespace ambstudio::ident {
namespace {

SubspaceOptions subspace_options(const IdentificationRequest& r) {
  SubspaceOptions o;
  o.method = r.method == Method::Moesp ? SubspaceMethod::Moesp : SubspaceMethod::N4sid;
  o.weighting = r.weighting;
  o.order = r.order;
  o.block_rows = r.block_rows;
  o.feedthrough = r.feedthrough;
  o.progress = r.progress;
  o.cancel = r.cancel;
  return o;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

Method method_from_string(const std::string& text) {
  if (text == "n4sid") return Method::N4sid;
  if (text == "moesp") return Method::Moesp;
  if (text == "pem") return Method::Pem;
  if (text == "arx") return Method::Arx;
  throw InvalidInput("method '" + text + "': expected n4sid, moesp, pem or arx");
}

const char* to_string(Method m) {
  switch (m) {
    case Method::N4sid: return "n4sid";
    case Method::Moesp: return "moesp";
    case Method::Pem: return "pem";
    default: return "arx";
  }
}

IdentificationResult identify(const IdentificationData& est, const IdentificationData& val, const IdentificationRequest& r) {
  require(r.order >= 0, "identify", "the order must be ≥ 0 (0 = proposed)");
  check_identification_data(est, 2, "estimation data");
  check_identification_data(val, 2, "validation data");
  require(val.u.cols() == est.u.cols() && val.y.cols() == est.y.cols(), "identify",
          "estimation and validation data must have the same inputs and outputs");
  IdentificationResult res{InnovationsModel{lti::StateSpace::gain(Eigen::MatrixXd::Zero(est.y.cols(), est.u.cols()), est.Ts),
                                            Eigen::MatrixXd(0, est.y.cols()), Eigen::MatrixXd()},
                           to_string(r.method), 0, {}, 0, false, {}, {}, {}, false, {}};
  if (r.method == Method::Arx) {
    require(r.order >= 1, "identify", "ARX needs an order ≥ 1 (no order proposal for ARX)");
    const ArxOrders orders = ArxOrders::uniform(static_cast<int>(est.y.cols()), static_cast<int>(est.u.cols()), r.order,
                                                r.order, r.feedthrough ? 0 : 1);
    res.model = arx(est.u, est.y, orders, est.Ts).to_innovations_model();
    res.description = "ARX, na = nb = " + std::to_string(r.order) + ", nk = " + (r.feedthrough ? "0" : "1") +
                      " for every channel, least squares";
  } else {
    const SubspaceResult s = subspace_identify(est.u, est.y, est.Ts, subspace_options(r));
    res.model = s.model;
    res.singular_values = s.singular_values;
    res.proposed_order = order_from_singular_values(s.singular_values, std::min(SubspaceOptions{}.max_order, s.block_rows - 1));
    res.order_proposed = s.order_proposed;
    res.description = s.description;
    if (r.method == Method::Pem) {
      PemOptions po;
      po.focus = r.focus;
      po.progress = r.progress;
      po.cancel = r.cancel;
      const PemResult p = pem_refine(s.model, est.u, est.y, r.feedthrough, po);
      res.model = p.model;
      res.loss_before = p.loss_before;
      res.loss_after = p.loss_after;
      res.description += "; then " + p.description;
    }
  }
  res.order = res.model.plant.num_states();
  res.stable = lti::is_stable(res.model.plant);
  CompareOptions co;
  co.horizon = res.stable ? 0 : 1;  // an unstable model is validated by its one-step prediction
  res.validation = compare(res.model, val.u, val.y, co);
  return res;
}

nlohmann::json summary_to_json(const IdentificationResult& r) {
  nlohmann::json j;
  j["method"] = r.method;
  j["order"] = r.order;
  j["stable"] = r.stable;
  nlohmann::json poles = nlohmann::json::array();
  for (const auto& p : lti::poles(r.model.plant)) poles.push_back({p.real(), p.imag()});
  j["poles"] = poles;
  j["fit_percent"] = vector_json(r.validation.fit_percent);
  j["fit_percent_zero_state"] = vector_json(r.validation.fit_percent_zero_state);
  j["r2"] = vector_json(r.validation.r2);
  j["r2_all"] = r.validation.r2_all;
  j["validation_horizon"] = r.validation.horizon;
  j["singular_values"] = vector_json(r.singular_values);
  j["proposed_order"] = r.singular_values.size() > 0 ? nlohmann::json(r.proposed_order) : nlohmann::json(nullptr);
  j["loss"] = r.loss_before ? nlohmann::json{{"before", *r.loss_before}, {"after", *r.loss_after}} : nlohmann::json(nullptr);
  j["description"] = r.description;
  return j;
}

}  // namespace ambstudio::ident
