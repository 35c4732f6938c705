// Checked file writes: every error (a full disk, a folder that went away) is an exception naming
// the file and the reason, never a silently short file.
#pragma once

#include <filesystem>
#include <string>

namespace zerog {

// Writes `text` to a temporary file beside `path`, makes it durable (fsync) and renames it over
// `path`: a reader sees the old file or the whole new one, never half of it.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& text);

// The folder a run or a render writes into. New: created. Empty, or marked as zerog's (a
// `.zerog` file, written here): taken, and a marked one is emptied first, so that no file of an
// earlier run (emulated/, ideal/, frames, figures) is read as this one's. Anything else holds a
// user's files: an error naming it, unless `force` (then written into, nothing removed).
void PrepareOutputFolder(const std::filesystem::path& dir, bool force);

// Writes all of `text` to `fd`, going on after short writes and signals: false (errno set) on
// an error.
bool WriteFully(int fd, const std::string& text);

// "path: what went wrong: strerror(errno)".
[[noreturn]] void ThrowFileError(const std::filesystem::path& path, const std::string& what);

}  // namespace zerog
