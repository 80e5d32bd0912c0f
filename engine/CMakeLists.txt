find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)
find_package(Matio REQUIRED)
find_package(FFTW3 REQUIRED)
find_package(SUNDIALS 6 REQUIRED CONFIG COMPONENTS arkode nvecserial)

# Bundled system files, embedded into the library (engine/amb/bundled_systems.cpp.in).
set(AMB_SYSTEMS_DIR ${PROJECT_SOURCE_DIR}/resources/systems)
file(READ ${AMB_SYSTEMS_DIR}/sensed.json AMB_SENSED_JSON)
file(READ ${AMB_SYSTEMS_DIR}/self_sensing.json AMB_SELF_SENSING_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${AMB_SYSTEMS_DIR}/sensed.json ${AMB_SYSTEMS_DIR}/self_sensing.json)
configure_file(amb/bundled_systems.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/bundled_systems.cpp @ONLY)

add_library(ambengine
  amb/system_parameters.cpp
  amb/bearing_geometry.cpp
  amb/reluctance_network.cpp
  amb/magnetic_plant.cpp
  amb/position_controller.cpp
  amb/simulator.cpp
  amb/simulation_request.cpp
  amb/batch_runner.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/bundled_systems.cpp
  core/errors.cpp
  io/atomic_file.cpp
  io/time_series.cpp
  io/csv.cpp
  io/csv_stream.cpp
  io/mat_file.cpp
  io/model_file.cpp
  io/json_text.cpp
  lti/state_space.cpp
  lti/frequency_response.cpp
  lti/analysis.cpp
  lti/norms.cpp
  lti/lyapunov.cpp
  lti/conversions.cpp
  lti/transfer_function.cpp
  lti/interconnect.cpp
  lti/diagram.cpp
  lti/simulate.cpp
  lti/margins.cpp
  signals/excitation.cpp
  signals/excitation_spec.cpp
  spectral/fft.cpp
  spectral/window.cpp
  spectral/spectra.cpp
  spectral/fir_filter.cpp
  spectral/decimate.cpp
  spectral/streaming_decimator.cpp
  spectral/demodulate.cpp
  stats/moments.cpp
  stats/run_test.cpp
  stats/fit_measures.cpp
  jobs/thread_pool.cpp
)
target_include_directories(ambengine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ambengine
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb Matio::Matio FFTW3::fftw3
          SUNDIALS::arkode SUNDIALS::nvecserial)
target_compile_definitions(ambengine PUBLIC AMBSTUDIO_VERSION="${PROJECT_VERSION}")
