# DESIGN.md: uncertainty builds on lti (the weight's zero-pole-gain form and its realization) and io (ETFE
# files), and never reaches the simulator.
ambstudio_module(NAME uncertainty
  SOURCES
    magnitude_data.cpp
    peak_envelope.cpp
    weight_fit.cpp
    thesis_weight_fit.cpp
    lowest_order_weight_fit.cpp
  DEPENDS core io lti
  LIBRARIES PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  NEVER amb)
