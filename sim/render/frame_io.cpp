#include "sim/render/frame_io.hpp"

#include <fcntl.h>
#include <png.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace zerog::render {

namespace {

struct File {
  FILE* f;
  ~File() {
    if (f) std::fclose(f);
  }
};

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

}  // namespace

void WritePng(const std::filesystem::path& path, int w, int h,
              const std::vector<std::uint8_t>& rgb) {
  File file{std::fopen(path.c_str(), "wb")};
  if (!file.f) throw std::runtime_error(path.string() + ": cannot be written");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng could not start");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path.string() + ": libpng failed to write");
  }
  png_init_io(png, file.f);
  // Fast compression: frames are many and big. Measured on 640×480 frames of capture_tumble
  // (overview, follow, gripper): zlib level 1 without row filters encodes in 3.5–6.4 ms and
  // 77–165 kB, 25–45 % faster and 4–8 % smaller than level 1 with the Sub filter; levels 2 and
  // 3 save 2–4 % more bytes for as much more time, level 4 takes twice as long, level 6 (zlib's
  // default) 3.5 times. The frames are flat colours and repeated rows, which deflate's matches
  // find unfiltered; a filter only turns them into noisier residuals.
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) {
    png_write_row(png, rgb.data() + static_cast<std::size_t>(y) * w * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

std::vector<std::uint8_t> ReadPng(const std::filesystem::path& path, int& w, int& h) {
  File file{std::fopen(path.c_str(), "rb")};
  if (!file.f) throw std::runtime_error(path.string() + ": cannot be read");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error("libpng could not start");
  }
  std::vector<std::uint8_t> rgb;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path.string() + ": not a PNG libpng can read");
  }
  png_init_io(png, file.f);
  png_read_info(png, info);
  w = static_cast<int>(png_get_image_width(png, info));
  h = static_cast<int>(png_get_image_height(png, info));
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_palette_to_rgb(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<std::size_t>(w) * 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path.string() + ": not an 8-bit RGB image");
  }
  rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    png_read_row(png, rgb.data() + static_cast<std::size_t>(y) * w * 3, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return rgb;
}

std::string FindFfmpeg() {
  if (const char* f = std::getenv("ZEROG_FFMPEG")) return access(f, X_OK) == 0 ? f : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/ffmpeg";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

VideoPipe::VideoPipe(const std::string& ffmpeg, const std::filesystem::path& path, int w, int h,
                     double fps, double stall_s)
    : frame_bytes_(static_cast<std::size_t>(w) * h * 3), stall_s_(stall_s) {
  if (w % 2 != 0 || h % 2 != 0) {
    throw std::invalid_argument("video needs an even width and height (yuv420p)");
  }
  log_path_ = path;
  log_path_.replace_extension(".ffmpeg.log");
  std::ostringstream cmd;
  cmd.precision(10);
  // Frames arrive top-down already. -bitexact and one thread: the same frames make the same file.
  cmd << Quote(ffmpeg) << " -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " << w << "x" << h
      << " -r " << fps << " -i - -c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p "
      << "-threads 1 -fflags +bitexact -flags:v +bitexact -movflags +faststart "
      << Quote(path.string()) << " 2> " << Quote(log_path_.string());
  pipe_ = popen(cmd.str().c_str(), "w");
  if (!pipe_) throw std::runtime_error("cannot start " + ffmpeg);
}

VideoPipe::~VideoPipe() {
  if (pipe_) pclose(pipe_);
}

void VideoPipe::Write(const std::vector<std::uint8_t>& rgb) {
  if (!pipe_) return;
  if (rgb.size() != frame_bytes_) throw std::invalid_argument("frame of the wrong size");
  // Straight to the pipe, non-blocking, with a deadline: an ffmpeg that stops reading (stopped,
  // wedged) is an error after stall_s, not a render that blocks for ever.
  const int fd = fileno(pipe_);
  if (!nonblocking_) {
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    nonblocking_ = true;
  }
  std::size_t done = 0;
  while (done < rgb.size()) {
    const ssize_t n = ::write(fd, rgb.data() + done, rgb.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      throw std::runtime_error("ffmpeg stopped taking frames (see " + log_path_.string() + ")");
    }
    pollfd p{fd, POLLOUT, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(stall_s_ * 1000.0));
    if (ready == 0) {
      std::ostringstream s;
      s << stall_s_;
      throw std::runtime_error("ffmpeg took no frame data for " + s.str() +
                               " s: stopped or wedged (see " + log_path_.string() + ")");
    }
  }
}

void VideoPipe::Close() {
  if (!pipe_) return;
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  if (status != 0) {
    throw std::runtime_error("ffmpeg failed (exit " + std::to_string(WEXITSTATUS(status)) +
                             "; see " + log_path_.string() + ")");
  }
  std::error_code ec;
  if (std::filesystem::file_size(log_path_, ec) == 0) std::filesystem::remove(log_path_, ec);
}

}  // namespace zerog::render
