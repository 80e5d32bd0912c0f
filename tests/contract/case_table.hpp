#pragma once
// The table of bad (and a few good) command lines, kept as data in cases.txt; its format is described at the
// top of that file.
#include <map>
#include <string>
#include <vector>

namespace contract {

struct Case {
  int line = 0;
  std::string name;                       // for the gtest name (from name= or the arguments)
  std::vector<int> exits;                 // accepted exit codes (usually one)
  std::string regex;                      // the message (JSON "message", or stderr without --json) must match
  std::string not_regex;                  // ... and must not match this (empty: no such check)
  std::vector<std::string> args;          // after the binary
  std::vector<std::string> with;          // input files (defined by `file`) created in the scratch directory
  std::vector<std::string> expect;        // outputs a successful run must create (regular, non-empty)
  std::map<std::string, std::string> special;  // name -> chardev | fifo | dir | emptydir: pre-existing odd entries
  double timeout_s = 30;
  long memlimit_mb = 0;
  bool plain = false;                     // --help/--version: plain text on stdout even under --json
  bool json() const;
};

struct Table {
  std::map<std::string, std::string> files;  // name -> content
  std::vector<Case> cases;
};

/// Parses the table; `source_dir` resolves `source PATH` contents. Throws std::runtime_error naming the line.
Table parse_table(const std::string& text, const std::string& source_dir);

}  // namespace contract
