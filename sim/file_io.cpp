#include "sim/file_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace zerog {

void ThrowFileError(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what + ": " + std::strerror(errno));
}

void PrepareOutputFolder(const std::filesystem::path& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path marker = dir / ".zerog";
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw std::runtime_error(dir.string() + ": exists and is not a folder");
  }
  if (fs::exists(marker, ec)) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      if (e.path().filename() != ".zerog") fs::remove_all(e.path());
    }
  } else if (fs::exists(dir, ec) && !fs::is_empty(dir, ec) && !force) {
    throw std::runtime_error(dir.string() +
                             ": holds files that are not a zerog output: choose a new or empty "
                             "--out, or add --force to write into it anyway");
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the folder: " + ec.message());
  WriteFileAtomic(marker, "zerog output folder: a new run into it replaces what it holds\n");
}

bool WriteFully(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void WriteFileAtomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) ThrowFileError(tmp, "cannot open for writing");
  if (!WriteFully(fd, text)) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    errno = err;
    ThrowFileError(tmp, "cannot write");
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    errno = err;
    ThrowFileError(tmp, "cannot write");
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    errno = err;
    ThrowFileError(path, "cannot rename the written file into place");
  }
}

}  // namespace zerog
