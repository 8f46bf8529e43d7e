// libFuzzer target: Gmsh MSH reader (2.2 and 4.1, ASCII and binary).
#include "fuzz_target.hpp"
#include "io/msh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lamina::fuzz;
  const std::string source = "fuzz-input.msh";
  try {
    check_sane(mesh_problem(lamina::io::parse_msh(fuzz_input(data, size), source)));
  } catch (const lamina::Error& e) {
    check_error(e, source);
  }
  return 0;
}
