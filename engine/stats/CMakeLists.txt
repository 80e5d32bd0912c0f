# Boost.Math (header-only): the inverse regularized incomplete beta of the Clopper–Pearson interval.
find_package(Boost 1.74 REQUIRED)
ambstudio_module(NAME stats
  SOURCES moments.cpp run_test.cpp fit_measures.cpp binomial_interval.cpp
  DEPENDS core
  LIBRARIES PUBLIC Eigen3::Eigen PRIVATE Boost::headers)
