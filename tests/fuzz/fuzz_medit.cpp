// libFuzzer target: medit reader; every input is tried as .mesh and as .meshb.
#include "fuzz_target.hpp"
#include "io/medit.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lamina::fuzz;
  const std::string contents = fuzz_input(data, size);
  for (bool binary : {false, true}) {
    const std::string source = binary ? "fuzz-input.meshb" : "fuzz-input.mesh";
    try {
      check_sane(mesh_problem(lamina::io::parse_medit(contents, source, binary)));
    } catch (const lamina::Error& e) {
      check_error(e, source);
    }
  }
  return 0;
}
