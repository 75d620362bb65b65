#pragma once
// Scratch files for the sensor tests: a per-process folder and byte builders for binary formats.
#include <unistd.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace voxprm::testing {

/// A scratch folder for this test process, removed at exit.
inline std::filesystem::path sensorScratch() {
  struct Dir {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("voxprm_sensor_test_" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

inline void writeBytes(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream(file, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string readBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Appends values in little- or big-endian byte order.
struct Bytes {
  std::string s;
  template <class T>
  Bytes& le(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    s.append(b, sizeof b);
    return *this;
  }
  template <class T>
  Bytes& be(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    for (std::size_t i = sizeof(T); i-- > 0;) s.push_back(b[i]);
    return *this;
  }
  Bytes& text(std::string_view t) {
    s.append(t);
    return *this;
  }
};

}  // namespace voxprm::testing
