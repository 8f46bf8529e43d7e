// Writes the seed corpora of the libFuzzer targets:
//   fuzz_seeds OUTDIR  ->  OUTDIR/{msh,medit,sol}/<seed name>
// Seeds are the ones of the mutation test (seeds.hpp), made by our writers.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>

#include "seeds.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  try {
    const fs::path out = argv[1];
    const auto seeds = lamina::fuzz::make_seeds((out / "work").string());
    for (const auto& s : seeds) {
      const fs::path dir = out / lamina::fuzz::format_family(s.format);
      fs::create_directories(dir);
      std::ofstream(dir / s.name, std::ios::binary) << s.contents;
    }
    fs::remove_all(out / "work");
    std::printf("wrote %zu seeds under %s\n", seeds.size(), out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
