# One library per module (DESIGN.md, "Layout"), declared with ambstudio_module() in its folder; the
# links there are the module dependency graph that the module_dependencies test enforces.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)
find_package(Matio REQUIRED)
find_package(FFTW3 REQUIRED)
find_package(SUNDIALS 6 REQUIRED CONFIG COMPONENTS arkode nvecserial)
# OpenBLAS for the identification's dense kernels (ident/blas_kernels.hpp), by its generic name: the variant
# (serial, pthread, openmp) is the one update-alternatives selects, the one any LAPACK user in the same
# process (the SLICOT oracle) gets too; blas_kernels.cpp runs it single-threaded either way.
find_library(OPENBLAS_LIBRARY NAMES openblas REQUIRED)

add_subdirectory(core)
add_subdirectory(stats)
add_subdirectory(lti)
add_subdirectory(io)
add_subdirectory(spectral)
add_subdirectory(signals)
add_subdirectory(jobs)
add_subdirectory(ident)
add_subdirectory(amb)
add_subdirectory(fagraph)
add_subdirectory(uncertainty)
add_subdirectory(mu)
add_subdirectory(validate)
add_subdirectory(discrepancy)
add_subdirectory(pipeline)
