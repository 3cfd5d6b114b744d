// fuzz_replay: a fuzz target run by the project's own build, no libFuzzer: every file of a seed
// corpus, then a fixed number of mutations of them (byte flips, insertions, deletions, splices
// of two seeds), drawn from --seed, so a test reruns exactly the same inputs every time.
//   fuzz_replay --target T --corpus DIR [--mutations N] [--seed S]
//   fuzz_replay --write-dds-seeds DIR    (the dds target's seed corpus)
//   fuzz_replay --write-society-seeds DIR    (the society target's)
// Prints "fuzz_replay: T: K seeds and N mutations (R refused), no crash"; exits 1 if a seed is
// refused (the target would test nothing); a crash is the process's own death.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fuzz/fuzz_targets.hpp"
#include "society/command_line.hpp"

namespace {

std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string mutate(std::string s, const std::vector<std::string>& seeds, std::mt19937_64& rng) {
  const auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < edits; ++k) {
    switch (rng() % 5) {
      case 0:  // flip a bit
        if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1:  // an interesting byte
        if (!s.empty()) s[pick(s.size())] = "\x00\xff\x7f\x80-09.e\"{}:\n"[rng() % 15];
        break;
      case 2:  // delete a run
        if (!s.empty()) {
          const std::size_t at = pick(s.size());
          s.erase(at, 1 + pick(std::min<std::size_t>(64, s.size() - at)));
        }
        break;
      case 3:  // duplicate a run
        if (!s.empty()) {
          const std::size_t at = pick(s.size());
          s.insert(pick(s.size() + 1), s.substr(at, 1 + pick(std::min<std::size_t>(64, s.size() - at))));
        }
        break;
      default: {  // splice another seed's tail
        const std::string& other = seeds[pick(seeds.size())];
        s = s.substr(0, pick(s.size() + 1)) + other.substr(pick(other.size() + 1));
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Runs a fuzz target on its seed corpus and a fixed set of mutations (no libFuzzer)"};
  ihu::add_version_flag(cli);
  std::string target;
  std::filesystem::path corpus, write_dds, write_society;
  int mutations = 1000;
  uint64_t seed = 1;
  cli.add_option("--target", target, "robot, experiment, champion, checkpoint, dds or society");
  cli.add_option("--corpus", corpus, "the seed corpus folder");
  cli.add_option("--mutations", mutations, "mutated inputs after the seeds")->check(CLI::Range(0, 100000000));
  cli.add_option("--seed", seed, "the mutations' seed")->check(ihu::kNonNegativeInteger);
  cli.add_option("--write-dds-seeds", write_dds, "write the dds target's seed corpus into this folder and exit");
  cli.add_option("--write-society-seeds", write_society,
                 "write the society target's seed corpus into this folder and exit");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& bad) {
    return ihu::command_line_exit(cli, bad);
  }
  if (!write_dds.empty()) {
    std::filesystem::create_directories(write_dds);
    int n = 0;
    for (const std::string& s : ihu::fuzz::dds_seed_inputs()) {
      std::ofstream(write_dds / ("topic" + std::to_string(n++) + ".bin"), std::ios::binary) << s;
    }
    std::cout << "fuzz_replay: " << n << " dds seeds in " << write_dds.string() << std::endl;
    return 0;
  }
  if (!write_society.empty()) {
    std::filesystem::create_directories(write_society);
    int n = 0;
    for (const std::string& s : ihu::fuzz::society_seed_inputs()) {
      std::ofstream(write_society / ("evaluation" + std::to_string(n++) + ".bin"), std::ios::binary)
          << s;
    }
    std::cout << "fuzz_replay: " << n << " society seeds in " << write_society.string()
              << std::endl;
    return 0;
  }
  bool known = false;
  for (const std::string& t : ihu::fuzz::target_names()) known = known || t == target;
  if (!known) {
    std::cerr << "command line: --target: no such fuzz target (value '" << target << "')" << std::endl;
    return ihu::kExitBadInput;
  }
  if (!std::filesystem::is_directory(corpus)) {
    std::cerr << "command line: --corpus: not a folder (value '" << corpus.string() << "')" << std::endl;
    return ihu::kExitBadInput;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(corpus))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<std::string> seeds;
  for (const auto& f : files) seeds.push_back(read_bytes(f));
  if (seeds.empty()) seeds.emplace_back();
  // every seed is a valid input: a seed the target refuses means the target tests nothing
  int refused_seeds = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (ihu::fuzz::run_target(target, reinterpret_cast<const uint8_t*>(seeds[i].data()), seeds[i].size()) != 0) {
      std::cerr << "fuzz_replay: " << target << ": seed " << files[i].string() << " is refused" << std::endl;
      ++refused_seeds;
    }
  }
  std::mt19937_64 rng(seed);
  int refused = 0;
  for (int i = 0; i < mutations; ++i) {
    const std::string input = mutate(seeds[rng() % seeds.size()], seeds, rng);
    refused += ihu::fuzz::run_target(target, reinterpret_cast<const uint8_t*>(input.data()), input.size());
  }
  std::cout << "fuzz_replay: " << target << ": " << files.size() << " seeds and " << mutations
            << " mutations (" << refused << " refused), no crash" << std::endl;
  return refused_seeds == 0 ? 0 : 1;
}
