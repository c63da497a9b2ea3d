// main() of a fuzz target's replay test (dvpf_add_fuzzer without DVPF_FUZZ): runs the target's
// LLVMFuzzerTestOneInput once on every file of the directories given as arguments (its seed
// corpus and its crash regressions), so every input that once crashed stays a test of the
// normal build. A crash, a sanitizer report or an escaping exception fails the test.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  std::size_t n = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path dir(argv[i]);
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& f : std::filesystem::directory_iterator(dir)) {
      if (!f.is_regular_file() || f.path().filename() == "README.md") continue;
      std::ifstream in(f.path(), std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      const std::string bytes = text.str();
      std::fprintf(stderr, "replay %s (%zu bytes)\n", f.path().c_str(), bytes.size());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++n;
    }
  }
  std::fprintf(stderr, "replayed %zu inputs\n", n);
  return n > 0 ? 0 : 1;
}
