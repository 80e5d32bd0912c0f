find_package(GTest REQUIRED)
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
)
target_link_libraries(engine_tests PRIVATE ambengine GTest::gtest)
target_compile_definitions(engine_tests PRIVATE
  AMBSTUDIO_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
