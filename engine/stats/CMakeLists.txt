ambstudio_module(NAME stats
  SOURCES moments.cpp run_test.cpp fit_measures.cpp
  DEPENDS core
  LIBRARIES PUBLIC Eigen3::Eigen)
