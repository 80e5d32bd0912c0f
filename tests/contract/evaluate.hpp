#pragma once
// One contract case run and judged: setup of the scratch directory, the run, and every check of the contract.
#include <functional>
#include <string>
#include <vector>

#include "case_table.hpp"
#include "harness.hpp"

namespace contract {

struct Outcome {
  RunResult run;
  nlohmann::json json;              // stdout's object when it parsed
  std::vector<std::string> problems;  // each starts with its class: "crash", "hang", "wrong exit code",
                                      // "JSON contract", "file left behind", "destination touched", "message", ...
  std::string skipped;              // non-empty: why the case could not be set up here
  std::string summary() const;      // actual behaviour in one line
};

/// Extra checks for a case, given its run and parsed JSON (may be null); returns problems.
using ExtraCheck = std::function<std::vector<std::string>(const Case&, const RunResult&, const nlohmann::json&)>;

/// Sets up `dir` (fresh) with the case's files and odd entries, runs the CLI there, and checks it.
Outcome evaluate(const Case& c, const std::map<std::string, std::string>& files, const std::string& dir,
                 const ExtraCheck& extra = {});

}  // namespace contract
