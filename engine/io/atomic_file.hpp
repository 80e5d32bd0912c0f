#pragma once
// Atomic file output (DESIGN.md: "no partially written output files"), as SQLite and the Unix tools promise:
// the user's file is either the old one or a complete new one. Everything is written to a temporary file in
// the destination's directory, flushed to the disk (fsync) and only then renamed over the destination.
// Temporaries still open are remembered, so that a signal handler can remove them (remove_open_temporaries).
#include <functional>
#include <string>
#include <string_view>

namespace ambstudio::io {

/// Calls write(temporary_path), then moves the temporary into place (move_into_place). If write throws, the
/// temporary is removed and `path` is left untouched.
void write_atomically(const std::string& path, const std::function<void(const std::string& temporary_path)>& write);

/// A fresh temporary path in `path`'s directory (for writers that stream into it and move it into place on
/// completion), registered as open. Throws InvalidInput if the directory does not exist, or if `path` exists
/// and is not a regular file (a device, a directory, a FIFO: renaming over it would destroy it).
std::string temporary_path_beside(const std::string& path);

/// Flushes the finished temporary to the disk and renames it onto `path`; if either fails (a full disk shows
/// here at the latest), removes the temporary and throws InvalidInput.
void move_into_place(const std::string& temporary_path, const std::string& path);

/// Throws InvalidInput, with both figures, if `path`'s file system has less than `bytes` free (checked
/// before a long run, so that a record that cannot fit is refused at once rather than after hours).
void require_free_space(const std::string& path, double bytes);

/// Removes an unfinished temporary (a writer that failed or was abandoned) and forgets it.
void discard_temporary(const std::string& temporary_path);

/// Removes every temporary still registered as open. Async-signal-safe (unlink only): for SIGINT/SIGTERM.
void remove_open_temporaries() noexcept;

/// Writes `content` to `path` atomically, every write and the close checked.
void write_text_atomically(const std::string& path, std::string_view content);

/// Throws InvalidInput naming the file unless it exists and is a regular file (a FIFO would block a reader,
/// a directory or device is no data file). Returns its size in bytes.
std::size_t require_regular_file(const std::string& path);

/// Whole file as a string; throws InvalidInput naming the file if it cannot be read or is not a regular
/// file (a directory, a FIFO that would block), or is larger than `max_bytes`.
std::string read_text_file(const std::string& path, std::size_t max_bytes = std::size_t(1) << 30);

/// Lower-case extension without the dot ("csv", "mat", "json"), or "" if none.
std::string extension_of(const std::string& path);

}  // namespace ambstudio::io
