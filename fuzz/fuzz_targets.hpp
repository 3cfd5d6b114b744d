#pragma once
// Fuzz targets (issue 19, item 5; docs/reliability.md "Fuzzing"): every loader of the project
// and the decoding of every DDS topic's samples, each a function of one input's bytes:
//   robot       a robot folder "fuzzed": robot.pbtxt (name: "fuzzed"), then a line "%%URDF%%",
//               then robot.urdf
//   experiment  an experiment config (text), checked against the robots of the source tree
//   champion    a champion file (text)
//   checkpoint  a run's checkpoint.pb (binary)
//   dds         byte 0 picks a topic (idl/society.idl, in Topic order), the rest is its CDR
//               sample as it arrives from the wire (encapsulation header first), decoded and
//               turned into the society's message (dds/translate.hpp)
//   society     samples as the dds target decodes them, each framed as [topic byte][length,
//               2 bytes little-endian][CDR], fed on into a running in-process society of the
//               two-wheeled robot (bridge and 4 IHUs) by a stranger who may say every topic
// A target may refuse its input (any std::exception, as the binaries report it: one line);
// what it must not do is crash, trip a sanitizer or hang. Two drivers run them: libFuzzer
// (fuzz/libfuzzer_main.cpp, built with clang by bench/fuzz.sh) and fuzz_replay (the project's
// own build: the seed corpora and a fixed number of mutations of them, a ctest test).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ihu::fuzz {

const std::vector<std::string>& target_names();
// Runs `target` on one input; returns 0 if the input was taken, 1 if refused. Throws
// std::invalid_argument for an unknown target.
int run_target(std::string_view target, const uint8_t* data, std::size_t size);
// For the dds target's seeds: one valid sample of every topic, as run_target wants it.
std::vector<std::string> dds_seed_inputs();
// For the society target's seeds: a champion's evaluation as the evolver sends it, and the
// same with a stranger's samples in the middle of its episode.
std::vector<std::string> society_seed_inputs();

}  // namespace ihu::fuzz
