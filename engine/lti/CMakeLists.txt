# DESIGN.md: lti (and ident and mu, which build on it) never reach the simulator.
ambstudio_module(NAME lti
  SOURCES
    state_space.cpp
    frequency_response.cpp
    analysis.cpp
    norms.cpp
    lyapunov.cpp
    conversions.cpp
    transfer_function.cpp
    interconnect.cpp
    diagram.cpp
    simulate.cpp
    margins.cpp
  DEPENDS core
  LIBRARIES PUBLIC Eigen3::Eigen
  NEVER amb)
