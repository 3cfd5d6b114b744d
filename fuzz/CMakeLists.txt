# Fuzz targets (fuzz/fuzz_targets.hpp). fuzz_replay, in every build, runs them on the seed
# corpora (fuzz/corpus/TARGET) and fixed mutations (FuzzTest in ctest); with IHU_FUZZ=ON and
# clang (bench/fuzz.sh), one libFuzzer executable per target, with ASan and UBSan.
add_library(ihu_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(ihu_fuzz_targets PUBLIC ihu::evolver PRIVATE ihu::composer ihu::dds ihu::dds_types)
target_compile_definitions(ihu_fuzz_targets PRIVATE IHU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ihu_warnings(ihu_fuzz_targets)

add_executable(fuzz_replay replay_main.cpp)
target_link_libraries(fuzz_replay PRIVATE ihu_fuzz_targets CLI11::CLI11)
set_target_properties(fuzz_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
ihu_warnings(fuzz_replay)

if(IHU_FUZZ)
  foreach(target robot experiment champion checkpoint dds society)
    add_executable(fuzz_${target} libfuzzer_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE IHU_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE ihu_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  endforeach()
endif()
