find_package(benchmark REQUIRED)
add_executable(bench_lti bench_lti.cpp)
target_link_libraries(bench_lti PRIVATE ambengine benchmark::benchmark)
