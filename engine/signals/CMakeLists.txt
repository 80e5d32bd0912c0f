# io: excitation spec files (JSON, CSV); spectral: the FFT.
ambstudio_module(NAME signals
  SOURCES excitation.cpp excitation_spec.cpp
  DEPENDS core io spectral
  LIBRARIES PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
