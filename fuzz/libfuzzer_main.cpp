// libFuzzer's entry point for one target (IHU_FUZZ_TARGET, set per executable by
// fuzz/CMakeLists.txt under IHU_FUZZ=ON with clang; bench/fuzz.sh builds and runs them).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  ihu::fuzz::run_target(IHU_FUZZ_TARGET, data, size);
  return 0;
}
