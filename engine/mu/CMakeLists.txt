# DESIGN.md: mu builds on lti and never reaches the simulator.
ambstudio_module(NAME mu
  SOURCES
    block_structure.cpp
    square_structure.cpp
    upper_bound.cpp
    lower_bound.cpp
    mu_sweep.cpp
    exact_margin.cpp
    appendix_c.cpp
    mu_json.cpp
    sensitivity.cpp
  DEPENDS core lti jobs
  LIBRARIES PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  NEVER amb)
