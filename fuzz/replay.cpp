// A libFuzzer target's entry point driven without libFuzzer: every file of its corpus, then
// seeded random mutations of each (bit flips, bytes set to values parsers care about, inserted
// digit runs, deleted, duplicated and truncated ranges). This is what the sanitizer build runs
// in CI (g++ has no libFuzzer; .ci/sanitize), so that the corpus and its regression inputs are
// checked on every change at the cost of four small programs; coverage-guided fuzzing is
// .ci/fuzz (clang), by hand. docs/reliability.md.
//
// usage: fuzz_replay_<target> CORPUS_DIR [MUTATIONS_PER_FILE (default 2000)] [SEED (default 1)]
// A crash, a sanitizer report or an exception the target lets escape ends the program (non-zero)
// and leaves the input it was given in ./replay-crash-<corpus folder name>.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
// AddressSanitizer's hook, called before it ends the process (sanitizer_common's interface).
extern "C" void __sanitizer_set_death_callback(void (*callback)(void));

namespace {

std::string g_input;       // what the target is being given now
std::string g_crash_path;  // where it goes when the target dies on it

void SaveInput() {
  if (std::FILE* f = std::fopen(g_crash_path.c_str(), "wb")) {
    std::fwrite(g_input.data(), 1, g_input.size(), f);
    std::fclose(f);
  }
}

void Run(const std::string& input) {
  g_input = input;
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(g_input.data()), g_input.size());
}

std::string Mutate(std::string s, std::mt19937_64* rng) {
  static const char kBytes[] = {'\0', '\n', '\r', ',', '=', '-', '+',    '.',    'e', '9',
                                '0',  '#',  '[',  ']', '"', ' ', '\xff', '\x80', '{', '}'};
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>((*rng)() % (n == 0 ? 1 : n)); };
  const int edits = 1 + static_cast<int>(pick(4));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = pick(s.size() + 1);
    switch (pick(6)) {
      case 0:
        if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1u << pick(8));
        break;
      case 1:
        if (!s.empty()) s[pick(s.size())] = kBytes[pick(sizeof kBytes)];
        break;
      case 2:
        s.insert(at, std::string(1 + pick(24), static_cast<char>('0' + pick(10))));
        break;
      case 3:
        s.erase(at, pick(16));
        break;
      case 4:
        if (at < s.size()) s.insert(at, s.substr(at, 1 + pick(32)));
        break;
      default:
        s.resize(at);
        break;
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::cerr << "usage: " << argv[0] << " CORPUS_DIR [MUTATIONS_PER_FILE] [SEED]\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const long mutations = argc > 2 ? std::strtol(argv[2], nullptr, 10) : 2000;
  const unsigned long long seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  g_crash_path = "replay-crash-" + dir.filename().string();
  __sanitizer_set_death_callback(SaveInput);
  std::set_terminate([] {
    SaveInput();
    std::cerr << "replay: the target let an exception escape; input in " << g_crash_path << "\n";
    std::abort();
  });
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::cerr << "replay: no corpus files in " << dir << "\n";
    return 2;
  }
  long runs = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::ifstream in(files[i], std::ios::binary);
    const std::string original{std::istreambuf_iterator<char>(in), {}};
    Run(original);
    std::mt19937_64 rng(seed * 1000003ULL + i);
    for (long m = 0; m < mutations; ++m) Run(Mutate(original, &rng));
    runs += 1 + mutations;
  }
  std::cout << "replay: " << files.size() << " corpus files, " << runs << " inputs, no finding\n";
  return 0;
}
