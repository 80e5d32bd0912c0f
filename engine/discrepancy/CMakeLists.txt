# DESIGN.md: the residual-to-effect workflow stands on ident (the nominal fit), lti, spectral and stats. It
# never reaches the simulator (the simulator-backed effects are the pipeline's).
ambstudio_module(NAME discrepancy
  SOURCES augmented_model.cpp residual_signature.cpp effects.cpp effects_dynamic.cpp selection_rule.cpp discrepancy_analysis.cpp
  DEPENDS core io lti spectral stats ident jobs
  LIBRARIES PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  NEVER amb)
