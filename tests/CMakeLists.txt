find_package(GTest REQUIRED)
# Tests fill options structs with designated initializers and leave the rest at their defaults.
add_compile_options(-Wno-missing-field-initializers)
include(GoogleTest)

# Third-party measured data: ../shared/data beside the checkout, or beside the repository it was cloned from
# (a local clone, as CI makes); AMBSTUDIO_SHARED_DATA overrides. Tests that need it skip, saying so, when it
# is absent.
set(AMBSTUDIO_SHARED_DATA "$ENV{AMBSTUDIO_SHARED_DATA}")
set(candidates "${CMAKE_SOURCE_DIR}/../shared/data")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${CMAKE_SOURCE_DIR} config --get remote.origin.url
                  OUTPUT_VARIABLE origin OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(origin AND IS_DIRECTORY "${origin}")
    list(APPEND candidates "${origin}/../shared/data")
  endif()
endif()
foreach(candidate ${candidates})
  if(NOT AMBSTUDIO_SHARED_DATA AND EXISTS "${candidate}/README.md")
    set(AMBSTUDIO_SHARED_DATA "${candidate}")
  endif()
endforeach()

# Engine suites, no Qt: test_<module> from SOURCES, linking that module and the LIBRARIES the tests use
# besides (e.g. another module to generate their input).
function(ambstudio_engine_test module)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;LIBRARIES")
  add_executable(test_${module} engine/test_main.cpp ${ARG_SOURCES})
  target_link_libraries(test_${module} PRIVATE ambstudio::${module} ${ARG_LIBRARIES} GTest::gtest)
  target_compile_definitions(test_${module} PRIVATE AMBSTUDIO_SHARED_DATA="${AMBSTUDIO_SHARED_DATA}")
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60)
endfunction()

find_package(Matio REQUIRED)
ambstudio_engine_test(io SOURCES engine/test_io.cpp LIBRARIES Matio::Matio)
ambstudio_engine_test(lti SOURCES engine/test_lti.cpp LIBRARIES ambstudio::io)  # io: the fixtures' model files
target_compile_definitions(test_lti PRIVATE AMBSTUDIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ambstudio_engine_test(signals SOURCES engine/test_signals.cpp)
ambstudio_engine_test(spectral SOURCES engine/test_spectral.cpp LIBRARIES ambstudio::lti ambstudio::signals)
ambstudio_engine_test(stats SOURCES engine/test_stats.cpp)
ambstudio_engine_test(jobs SOURCES engine/test_jobs.cpp)
ambstudio_engine_test(fagraph SOURCES engine/test_fagraph.cpp engine/test_fagraph_diagnosis.cpp LIBRARIES ambstudio::ident)
ambstudio_engine_test(ident SOURCES engine/test_ident.cpp engine/test_ident_scaling.cpp engine/test_data_diagnosis.cpp)
ambstudio_engine_test(mu SOURCES engine/test_mu.cpp)
# SLICOT's AB13MD as an oracle for μ upper bounds (libslicot-dev, installed by scripts/install-deps.sh).
find_library(SLICOT_LIBRARY slicot REQUIRED)
find_package(LAPACK REQUIRED)
add_executable(test_mu_slicot engine/test_main.cpp engine/test_mu_slicot.cpp)
target_link_libraries(test_mu_slicot PRIVATE ambstudio::mu ${SLICOT_LIBRARY} LAPACK::LAPACK gfortran GTest::gtest)
gtest_discover_tests(test_mu_slicot DISCOVERY_TIMEOUT 60)
ambstudio_engine_test(uncertainty SOURCES engine/test_uncertainty.cpp)
target_compile_definitions(test_uncertainty PRIVATE AMBSTUDIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # the bundled example
ambstudio_engine_test(validate SOURCES engine/test_validate.cpp)
ambstudio_engine_test(discrepancy SOURCES engine/test_discrepancy.cpp)
if(AMBSTUDIO_SANITIZE)  # Silverbox's 87,000 samples take minutes instrumented
  target_compile_definitions(test_discrepancy PRIVATE AMBSTUDIO_SANITIZED_BUILD=1)
endif()
ambstudio_engine_test(pipeline SOURCES engine/test_pipeline.cpp engine/test_simulator_discrepancy.cpp engine/test_dynamic_uncertainty.cpp)
if(AMBSTUDIO_SANITIZE)  # the self-sensing chain's 9 PEM fits take minutes instrumented; the release run has them
  target_compile_definitions(test_pipeline PRIVATE AMBSTUDIO_SANITIZED_BUILD=1)
endif()
ambstudio_engine_test(amb SOURCES engine/test_amb_magnetics.cpp engine/test_amb_force_surface.cpp engine/test_amb_simulator.cpp
                      engine/test_amb_controller.cpp)

# The fuzz targets' corpora and crashers, replayed (fuzz/README.md).
add_subdirectory(fuzz)

# Qt suites (widgets, command line, GUI), on the offscreen platform.
if(NOT AMBSTUDIO_ENGINE_ONLY)
  add_executable(qt_tests
    qt/qt_test_main.cpp
    qt/test_widgets.cpp
    qt/test_frequency_amplitude_plot.cpp
    qt/test_force_surface.cpp
    qt/test_cli.cpp
    qt/test_gui.cpp
    qt/test_main_window.cpp
    qt/test_analysis_docks.cpp
    qt/test_diagnosis_dock.cpp
    qt/test_discrepancy.cpp
  )
  set_target_properties(qt_tests PROPERTIES CXX_STANDARD 17)
  find_package(OSMesa REQUIRED)
  target_link_libraries(qt_tests PRIVATE ambstudio_gui ambstudio_cli_commands ambstudio_reports ambwidgets ambstudio::core
                        ambstudio::io ambstudio::lti OSMesa::OSMesa GTest::gtest)
  target_compile_definitions(qt_tests PRIVATE AMBSTUDIO_SHARED_DATA="${AMBSTUDIO_SHARED_DATA}" AMBSTUDIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(qt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # "qt/qt_test_support.hpp"
  gtest_discover_tests(qt_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  add_test(NAME cli_headless
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:ambstudio-cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_headless
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_headless.cmake)
endif()
add_subdirectory(contract)

# Includes against the link graph (cmake/AmbstudioModule.cmake); the fixture's wrong includes show that the
# check fails on them, naming file and line, and passes the allowed one.
set(module_graph ${CMAKE_CURRENT_BINARY_DIR}/module_graph.cmake)
ambstudio_write_module_graph(${module_graph})
set(checker ${PROJECT_SOURCE_DIR}/cmake/check_module_includes.cmake)
add_test(NAME module_dependencies
         COMMAND ${CMAKE_COMMAND} -DGRAPH=${module_graph} -DROOT=${PROJECT_SOURCE_DIR} -P ${checker})
add_test(NAME module_dependencies_detects_violation
         COMMAND ${CMAKE_COMMAND} -DGRAPH=${module_graph} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/module_violation
                 -P ${checker})
set(expected "engine/lti/closed_loop.cpp:5: includes \"amb/simulator.hpp\".*")
string(APPEND expected "engine/lti/closed_loop.cpp:6: includes <QString>")
if(TARGET ambwidgets)
  string(APPEND expected ".*widgets/main_window_plot.cpp:3: includes \"app/gui/main_window.hpp\"")
endif()
set_tests_properties(module_dependencies_detects_violation PROPERTIES
  PASS_REGULAR_EXPRESSION "${expected}" FAIL_REGULAR_EXPRESSION "core/errors.hpp")

if(AMBSTUDIO_BENCHMARKS)
  add_subdirectory(bench)
endif()
