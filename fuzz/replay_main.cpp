// Replays fuzz inputs through a fuzz target without libFuzzer, so the normal (gcc) build's ctest
// re-checks every kept finding and seed: `fuzz_replay_TARGET FILE_OR_DIR...`. A broken contract
// aborts (fuzz_support.h Finding), which fails the test. An input that makes a reader grow
// without bound fails too: the address space is capped at scripts/fuzz's -rss_limit_mb (2 GB,
// not under AddressSanitizer, whose shadow memory reserves terabytes), so it ends in a
// std::bad_alloc, which the targets report as a finding; ctest's TIMEOUT bounds the time.

#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MAMBOSIM_REPLAY_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(MAMBOSIM_REPLAY_ASAN)
constexpr bool kBoundAddressSpace = false;
#else
constexpr bool kBoundAddressSpace = true;
#endif
constexpr rlim_t kMaxAddressSpace = rlim_t{2048} << 20;  // bytes: scripts/fuzz's -rss_limit_mb=2048

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (kBoundAddressSpace) {
    const rlimit limit{kMaxAddressSpace, kMaxAddressSpace};
    if (::setrlimit(RLIMIT_AS, &limit) != 0) std::perror("replay: setrlimit(RLIMIT_AS)");
  }
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const fs::path p = argv[i];
    if (fs::is_directory(p)) {
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file() && e.path().filename().string().front() != '.') files.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "replay: %s: no such file or directory\n", p.c_str());
      return 2;
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "replay: no inputs\n");
    return 2;
  }
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string data = ss.str();
    std::fprintf(stderr, "replay: %s (%zu bytes)\n", f.c_str(), data.size());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  }
  std::printf("replayed %zu inputs, all within the contract\n", files.size());
  return 0;
}
