#pragma once
// Atomic file output (DESIGN.md: "no partially written output files"): everything is written to a
// temporary file in the destination's directory and renamed over the destination only when complete.
#include <functional>
#include <string>

namespace ambstudio::io {

/// Calls write(temporary_path), then renames the temporary file to `path`. If write throws, the temporary
/// is removed and `path` is left untouched. Throws InvalidInput if the directory is not writable.
void write_atomically(const std::string& path, const std::function<void(const std::string& temporary_path)>& write);

/// A fresh temporary path in `path`'s directory (for writers that stream into it and rename on completion).
/// Throws InvalidInput if the directory does not exist.
std::string temporary_path_beside(const std::string& path);

/// Renames the finished temporary onto `path`; if that fails, removes the temporary and throws InvalidInput.
void move_into_place(const std::string& temporary_path, const std::string& path);

/// Writes `content` to `path` atomically.
void write_text_atomically(const std::string& path, const std::string& content);

/// Whole file as a string; throws InvalidInput naming the file if it cannot be read.
std::string read_text_file(const std::string& path);

/// Lower-case extension without the dot ("csv", "mat", "json"), or "" if none.
std::string extension_of(const std::string& path);

}  // namespace ambstudio::io
