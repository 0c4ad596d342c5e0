// Replays files through a fuzz target's LLVMFuzzerTestOneInput in the normal build (no
// libFuzzer): the regression inputs kept by tools/setup/fuzz.sh and the seeds. Usage:
//   fuzz_replay_<target> DIR...    (every regular file of every DIR; missing DIRs are fine)
// A file that crashes or throws anything but strata::Error fails the run (uncaught: abort).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::size_t files = 0;
  for (int i = 1; i < argc; ++i) {
    std::error_code ec;
    if (!fs::is_directory(argv[i], ec)) continue;
    std::vector<fs::path> list;
    for (const auto& e : fs::directory_iterator(argv[i], ec))
      if (e.is_regular_file()) list.push_back(e.path());
    std::sort(list.begin(), list.end());
    for (const fs::path& p : list) {
      std::ifstream f(p, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(f)), {});
      std::printf("replay %s (%zu bytes)\n", p.string().c_str(), bytes.size());
      std::fflush(stdout);
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
      ++files;
    }
  }
  std::printf("replayed %zu files: each loaded or was refused with a message\n", files);
  return 0;
}
