// Result files are written whole or not at all.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace rct {

/// Writes `content` to `path` through a temporary file in the same directory and a rename, so a
/// reader never sees a partial file. Creates missing parent directories. Throws
/// std::runtime_error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// The whole file, or nothing when it cannot be read (callers say which file it was meant to be).
std::optional<std::string> read_text_file(const std::filesystem::path& path);

}  // namespace rct
