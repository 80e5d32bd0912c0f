# The chains of the data flow (DESIGN.md) that join the simulator to the LTI tools, which never reach it
# themselves: amb runs the experiments, ident fits the subsystems, lti closes their loop, signals makes the
# excitations, stats the closed-loop R², mu the margins, validate the gain-variation syntax, spectral and
# uncertainty the ETFEs and weights of dynamic uncertainty. nlohmann_json (through ident): the summary.
ambstudio_module(NAME pipeline
  SOURCES amb_experiment.cpp amb_loop_model.cpp subsystem_identification.cpp controller_uncertainty.cpp
          simulator_discrepancy.cpp dynamic_uncertainty.cpp augmented_sweep.cpp position_information.cpp
  DEPENDS core io jobs lti signals spectral stats ident amb mu uncertainty validate discrepancy
  LIBRARIES PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
