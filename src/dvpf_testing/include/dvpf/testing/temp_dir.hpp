// A temporary folder per test: unique on the host (process id, a per-process counter and a
// random part), so concurrent test processes and checkouts never share one; removed with
// everything in it when the object goes (unless kept).
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <string_view>

namespace dvpf::testing {

class TempDir {
 public:
  /// `prefix` names the folder (e.g. the test's package) to make leftovers recognisable.
  explicit TempDir(std::string_view prefix = "dvpf_test") {
    static std::atomic<unsigned> counter{0};
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            (std::string(prefix) + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter.fetch_add(1)) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    if (keep_) {
      std::cerr << "[dvpf_testing] kept " << path_.string() << "\n";
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Leaves the folder on disk (e.g. a failed test's logs); its path is printed at the end.
  void keep() { keep_ = true; }
  /// path() / name.
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }
  /// Writes `content` (bytes as given) to path() / name, creating parent folders; returns it.
  std::filesystem::path write(const std::filesystem::path& name, std::string_view content) const {
    const std::filesystem::path p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }

 private:
  std::filesystem::path path_;
  bool keep_ = false;
};

}  // namespace dvpf::testing
