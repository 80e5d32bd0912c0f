#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "core/errors.hpp"
#include "core/message_text.hpp"

namespace ambstudio::io {
namespace {

// The open temporaries, in fixed slots: a signal handler may read them without locks or allocation. A slot is
// published (`used` set) only after its path is complete; more simultaneous temporaries than slots are not
// tracked for signals (they are still removed on every normal path).
struct TemporarySlot {
  std::atomic<bool> used{false};
  char path[4096];
};
std::array<TemporarySlot, 64> open_temporaries;
std::mutex slot_mutex;  // serialises registration (never taken by the signal handler)

void remember(const std::string& tmp) {
  if (tmp.size() >= sizeof(TemporarySlot::path)) return;
  std::lock_guard<std::mutex> lock(slot_mutex);
  for (auto& slot : open_temporaries) {
    if (slot.used.load()) continue;
    std::memcpy(slot.path, tmp.c_str(), tmp.size() + 1);
    slot.used.store(true);
    return;
  }
}

void forget(const std::string& tmp) {
  std::lock_guard<std::mutex> lock(slot_mutex);
  for (auto& slot : open_temporaries)
    if (slot.used.load() && tmp == slot.path) slot.used.store(false);
}

std::string errno_text(int error) { return std::strerror(error); }

// Flushes the file's data to the disk: on filesystems that delay allocation a full disk shows only here.
void sync_file(const std::string& tmp, const std::string& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InvalidInput(path + ": cannot write file (" + errno_text(errno) + ")");
  const bool ok = ::fsync(fd) == 0;
  const int error = errno;
  ::close(fd);
  if (!ok && error != EINVAL) throw InvalidInput(path + ": cannot write file (" + errno_text(error) + ")");
}

// The rename itself is made durable by syncing the directory (best effort: not every filesystem allows it).
void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

std::filesystem::path directory_of(const std::string& path) {
  const std::filesystem::path target(path);
  return target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
}

// Writes all of `content` to `fd`, retrying short writes; false on the first error (errno set).
bool write_all(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

std::string temporary_path_beside(const std::string& path) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  require(!path.empty(), "output", "empty file name");
  const fs::path dir = directory_of(path);
  if (!fs::is_directory(dir)) throw InvalidInput(path + ": directory '" + dir.string() + "' does not exist");
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw InvalidInput(path + ": exists and is not a regular file (a device, directory or pipe is never replaced)");
  std::string name = ".";  // (appends: GCC 12's -Wrestrict misfires on "literal" + std::string&&)
  name.append(fs::path(path).filename().string()).append(".tmp-").append(std::to_string(::getpid())).append("-");
  name.append(std::to_string(counter++));
  const std::string tmp = (dir / name).string();
  remember(tmp);
  return tmp;
}

void require_free_space(const std::string& path, double bytes) {
  struct statvfs fs;
  if (::statvfs(directory_of(path).c_str(), &fs) != 0) return;  // unknown: the writes are checked anyway
  const double free_bytes = double(fs.f_bavail) * double(fs.f_frsize);
  if (bytes > free_bytes)
    throw InvalidInput(path + ": the output needs about " + format_number(bytes / 1e9, 3) + " GB, and its disk has " +
                       format_number(free_bytes / 1e9, 3) + " GB free");
}

void discard_temporary(const std::string& temporary_path) {
  ::unlink(temporary_path.c_str());
  forget(temporary_path);
}

void remove_open_temporaries() noexcept {
  for (auto& slot : open_temporaries)
    if (slot.used.load()) ::unlink(slot.path);
}

void move_into_place(const std::string& temporary_path, const std::string& path) {
  try {
    sync_file(temporary_path, path);
    std::error_code ec;
    std::filesystem::rename(temporary_path, path, ec);
    if (ec) throw InvalidInput(path + ": cannot write file (" + ec.message() + ")");
  } catch (...) {
    discard_temporary(temporary_path);
    throw;
  }
  forget(temporary_path);
  sync_directory(directory_of(path));
}

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string tmp = temporary_path_beside(path);
  try {
    write(tmp);
  } catch (...) {
    discard_temporary(tmp);
    throw;
  }
  move_into_place(tmp, path);
}

void write_text_atomically(const std::string& path, std::string_view content) {
  write_atomically(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) throw InvalidInput(path + ": cannot create file (" + errno_text(errno) + ")");
    const bool written = write_all(fd, content);
    const int error = errno;
    if (::close(fd) != 0 || !written)
      throw InvalidInput(path + ": write failed (" + errno_text(written ? errno : error) + ")");
  });
}

std::size_t require_regular_file(const std::string& path) {
  require(!path.empty(), "input", "empty file name");
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw InvalidInput(path + ": cannot open file for reading (" + errno_text(errno) + ")");
  if (!S_ISREG(st.st_mode)) throw InvalidInput(path + ": not a regular file");
  return std::size_t(st.st_size);
}

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  const std::size_t size = require_regular_file(path);
  if (size > max_bytes)
    throw InvalidInput(path + ": " + std::to_string(size) + " bytes, larger than the " + std::to_string(max_bytes) +
                       " bytes accepted");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InvalidInput(path + ": cannot open file for reading (" + errno_text(errno) + ")");
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw InvalidInput(path + ": read failed (" + errno_text(error) + ")");
    }
    if (n == 0) break;
    if (text.size() + std::size_t(n) > max_bytes) {
      ::close(fd);
      throw InvalidInput(path + ": larger than the " + std::to_string(max_bytes) + " bytes accepted");
    }
    text.append(buffer, std::size_t(n));
  }
  ::close(fd);
  return text;
}

std::string extension_of(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace ambstudio::io
