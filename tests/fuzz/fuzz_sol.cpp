// libFuzzer target: medit solution reader; every input is tried as .sol and as .solb.
#include "fuzz_target.hpp"
#include "io/sol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lamina::fuzz;
  const std::string contents = fuzz_input(data, size);
  for (bool binary : {false, true}) {
    const std::string source = binary ? "fuzz-input.solb" : "fuzz-input.sol";
    try {
      check_sane(sol_problem(lamina::io::parse_sol(contents, source, binary)));
    } catch (const lamina::Error& e) {
      check_error(e, source);
    }
  }
  return 0;
}
