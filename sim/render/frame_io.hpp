// Where rendered frames go: numbered PNG files (libpng) and, where the `ffmpeg` command exists,
// an H.264 MP4 made by piping the raw frames to it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace zerog::render {

// Writes an 8-bit RGB image (top row first). Throws std::runtime_error naming the file.
void WritePng(const std::filesystem::path& path, int width, int height,
              const std::vector<std::uint8_t>& rgb);
// Reads an 8-bit RGB or RGBA PNG back (alpha dropped); for golden-image tests.
std::vector<std::uint8_t> ReadPng(const std::filesystem::path& path, int& width, int& height);

// Whether `ffmpeg` is on PATH (or at $ZEROG_FFMPEG).
std::string FindFfmpeg();

class VideoPipe {
 public:
  // Starts `ffmpeg` writing `path` (width and height must be even for yuv420p). A frame that
  // ffmpeg does not take within `stall_s` is an error (an ffmpeg that stopped reading).
  VideoPipe(const std::string& ffmpeg, const std::filesystem::path& path, int width, int height,
            double fps, double stall_s = 60.0);
  ~VideoPipe();
  VideoPipe(const VideoPipe&) = delete;
  VideoPipe& operator=(const VideoPipe&) = delete;
  void Write(const std::vector<std::uint8_t>& rgb);
  // Closes the pipe and waits for ffmpeg; throws if it failed (its log is in `log_path`).
  void Close();

 private:
  FILE* pipe_{nullptr};
  bool nonblocking_{false};
  std::size_t frame_bytes_;
  double stall_s_;
  std::filesystem::path log_path_;
};

}  // namespace zerog::render
