#include "io/atomic_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"

namespace ambstudio::io {

std::string temporary_path_beside(const std::string& path) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw InvalidInput(path + ": directory '" + dir.string() + "' does not exist");
  std::string name = ".";  // (appends: GCC 12's -Wrestrict misfires on "literal" + std::string&&)
  name.append(target.filename().string()).append(".tmp-").append(std::to_string(::getpid())).append("-");
  name.append(std::to_string(counter++));
  return (dir / name)
      .string();
}

void move_into_place(const std::string& temporary_path, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temporary_path, path, ec);
  if (!ec) return;
  std::error_code ignore;
  std::filesystem::remove(temporary_path, ignore);
  throw InvalidInput(path + ": cannot write file (" + ec.message() + ")");
}

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string tmp = temporary_path_beside(path);
  try {
    write(tmp);
  } catch (...) {
    std::error_code ignore;
    std::filesystem::remove(tmp, ignore);
    throw;
  }
  move_into_place(tmp, path);
}

void write_text_atomically(const std::string& path, const std::string& content) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InvalidInput(path + ": cannot create file");
    out << content;
    out.flush();
    if (!out) throw InvalidInput(path + ": write failed (disk full?)");
  });
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string extension_of(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace ambstudio::io
