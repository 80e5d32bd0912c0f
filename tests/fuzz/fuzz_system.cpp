// System files (amb/system_parameters.hpp): the bytes are a system file, loaded by path as the CLI and
// the GUI load one. A file may start from a bundled system ("base": "sensed"), which the seeds do, so that
// the fuzzer reaches the validation of complete systems and not only the "key is missing" check.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ambstudio::fuzz::TempFile file(data, size, ".json");
  ambstudio::amb::SystemParameters p;
  if (ambstudio::fuzz::expect_documented([&] { p = ambstudio::amb::load_system(file.path()); }))
    ambstudio::fuzz::check_system(p);
  return 0;
}
