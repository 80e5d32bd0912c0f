# Bundled system files, embedded into the library (bundled_systems.cpp.in).
set(AMB_SYSTEMS_DIR ${PROJECT_SOURCE_DIR}/resources/systems)
file(READ ${AMB_SYSTEMS_DIR}/sensed.json AMB_SENSED_JSON)
file(READ ${AMB_SYSTEMS_DIR}/self_sensing.json AMB_SELF_SENSING_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${AMB_SYSTEMS_DIR}/sensed.json ${AMB_SYSTEMS_DIR}/self_sensing.json)
configure_file(bundled_systems.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/bundled_systems.cpp @ONLY)

# io: system files, records, controller model files; jobs: the thread pool and cancellation; lti: the
# state-space controller; signals: a request's excitation; spectral: the recording's decimator; stats: the
# DCM calibration fit. nlohmann_json is public: requests and summaries are JSON (simulation_request.hpp).
ambstudio_module(NAME amb
  SOURCES
    system_parameters.cpp
    bearing_geometry.cpp
    reluctance_network.cpp
    magnetic_plant.cpp
    position_controller.cpp
    dcm_estimator.cpp
    signal_recorder.cpp
    simulator.cpp
    simulation_request.cpp
    batch_runner.cpp
    force_surface.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/bundled_systems.cpp
  DEPENDS core io jobs lti signals spectral stats
  LIBRARIES PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE SUNDIALS::arkode SUNDIALS::nvecserial)
