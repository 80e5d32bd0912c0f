find_package(GTest REQUIRED)
# Tests fill options structs with designated initializers and leave the rest at their defaults.
add_compile_options(-Wno-missing-field-initializers)
include(GoogleTest)

# Engine suites: no Qt. Each file mirrors an engine module.
add_executable(engine_tests
  engine/test_main.cpp
  engine/test_lti.cpp
  engine/test_io.cpp
  engine/test_signals.cpp
  engine/test_stats.cpp
  engine/test_spectral.cpp
  engine/test_jobs.cpp
  engine/test_amb_magnetics.cpp
  engine/test_amb_simulator.cpp
  engine/test_amb_controller.cpp
)
find_package(Matio REQUIRED)
target_link_libraries(engine_tests PRIVATE ambengine Matio::Matio GTest::gtest)
# Third-party measured data (../shared/data beside the checkout; AMBSTUDIO_SHARED_DATA overrides). Tests that
# need it skip, saying so, when it is absent.
set(AMBSTUDIO_SHARED_DATA "$ENV{AMBSTUDIO_SHARED_DATA}")
foreach(candidate "${CMAKE_SOURCE_DIR}/../shared/data" "/work/shared/data")
  if(NOT AMBSTUDIO_SHARED_DATA AND EXISTS "${candidate}/README.md")
    set(AMBSTUDIO_SHARED_DATA "${candidate}")
  endif()
endforeach()
target_compile_definitions(engine_tests PRIVATE AMBSTUDIO_SHARED_DATA="${AMBSTUDIO_SHARED_DATA}")
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

# Qt suites (widgets, command line, GUI), on the offscreen platform.
if(NOT AMBSTUDIO_ENGINE_ONLY)
  add_executable(qt_tests
    qt/qt_test_main.cpp
    qt/test_widgets.cpp
    qt/test_cli.cpp
    qt/test_gui.cpp
  )
  set_target_properties(qt_tests PROPERTIES CXX_STANDARD 17)
  find_package(OSMesa REQUIRED)
  target_link_libraries(qt_tests PRIVATE ambstudio_gui ambstudio_cli_commands OSMesa::OSMesa GTest::gtest)
  gtest_discover_tests(qt_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endif()

if(AMBSTUDIO_BENCHMARKS)
  add_subdirectory(bench)
endif()
