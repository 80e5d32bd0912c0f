find_package(benchmark REQUIRED)
add_executable(bench_lti bench_lti.cpp)
target_link_libraries(bench_lti PRIVATE ambstudio::lti benchmark::benchmark)
add_executable(bench_amb bench_amb.cpp)
target_link_libraries(bench_amb PRIVATE ambstudio::amb benchmark::benchmark)
find_package(SUNDIALS 6 REQUIRED CONFIG COMPONENTS arkode nvecserial sunmatrixdense sunlinsoldense)
add_executable(bench_integrators bench_integrators.cpp)
target_link_libraries(bench_integrators PRIVATE ambstudio::amb benchmark::benchmark SUNDIALS::arkode
                      SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
