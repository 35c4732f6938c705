// Checked file writes: every error (a full disk, a folder that went away) is an exception naming
// the file and the reason, never a silently short file.
#pragma once

#include <filesystem>
#include <string>

namespace zerog {

// Writes `text` to a temporary file beside `path`, makes it durable (fsync) and renames it over
// `path`: a reader sees the old file or the whole new one, never half of it.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& text);

// "path: what went wrong: strerror(errno)".
[[noreturn]] void ThrowFileError(const std::filesystem::path& path, const std::string& what);

}  // namespace zerog
