// contract_tests --cli=PATH --source=DIR --work=DIR [--shim=LIB] [--jobs=N] [gtest options]
#include <gtest/gtest.h>

#include <iostream>

#include "harness.hpp"

int main(int argc, char** argv) {
  // Before gtest: the parameterized suites read the case table (under --source) when gtest registers them.
  try {
    contract::parse_config(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
