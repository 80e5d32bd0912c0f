# lti and mu: the LTI form (F_u(M, Δ) of a model with a block structure); amb and jobs: the nonlinear form
# on the simulator's batch runner, cancellation and progress; stats: the Clopper–Pearson interval; io: model
# files (their digest). nlohmann_json (through amb): the result file.
ambstudio_module(NAME validate
  SOURCES shard.cpp parameter_variation.cpp monte_carlo.cpp monte_carlo_json.cpp
  DEPENDS core io jobs lti mu amb stats
  LIBRARIES PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
