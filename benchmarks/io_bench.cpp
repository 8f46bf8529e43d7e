// Mesh I/O throughput on a box of >= 1M tets: write and read of MSH 4.1
// ASCII and binary, .mesh and .meshb. Files go to $LAMINA_BENCH_DIR (/tmp).
// Reads parse only (no adjacency build). Rates use process CPU time (user +
// system), which is robust on a shared machine; wall time is printed too.
// See README.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <functional>

#include "bench_mesh.hpp"
#include "io/medit.hpp"
#include "io/msh.hpp"

namespace lamina::bench {
namespace {

struct Format {
  const char* name;
  std::function<void(const Mesh&, const std::string&)> write;
  std::function<Mesh(const std::string&)> read;
};

Mesh read_msh(const std::string& path) { return io::read_msh(path); }

const Format kFormats[] = {
    {"msh41_ascii.msh", [](const Mesh& m, const std::string& p) { io::write_msh(m, p); }, read_msh},
    {"msh41_binary.msh",
     [](const Mesh& m, const std::string& p) {
       io::MshWriteOptions o;
       o.binary = true;
       io::write_msh(m, p, o);
     },
     read_msh},
    {"medit.mesh", io::write_medit, io::read_medit},
    {"medit.meshb", io::write_medit, io::read_medit},
};

void set_bytes(benchmark::State& state, const std::string& path) {
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  state.SetBytesProcessed(bytes * static_cast<std::int64_t>(state.iterations()));
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}

void BM_Write(benchmark::State& state, const Format& f) {
  const Mesh& m = big_mesh();
  const std::string path = bench_path(f.name);
  for (auto _ : state) f.write(m, path);
  set_bytes(state, path);
  count_tets(state, m);
}

void BM_Read(benchmark::State& state, const Format& f) {
  const Mesh& m = big_mesh();
  const std::string path = bench_path(f.name);
  if (!std::filesystem::exists(path)) f.write(m, path);
  Index ntets = 0;
  for (auto _ : state) {
    const Mesh r = f.read(path);
    ntets = r.num_live_tets();
  }
  if (ntets != m.num_live_tets()) state.SkipWithError("read back a different number of tets");
  set_bytes(state, path);
  count_tets(state, m);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace lamina::bench

int main(int argc, char** argv) {
  using namespace lamina::bench;
  for (const Format& f : kFormats) {
    benchmark::RegisterBenchmark((std::string("BM_Write/") + f.name).c_str(), BM_Write, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("BM_Read/") + f.name).c_str(), BM_Read, f)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
