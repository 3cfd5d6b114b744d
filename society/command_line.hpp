#pragma once
// What every executable does with its command line's errors: one line on stderr, "command
// line: " and CLI11's message (without the "Run with --help" line CLI11 adds), and exit code 2
// (kExitBadInput);
// --help still prints the help and exits 0. Include only from a target that links CLI11.

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "ihu_version.h"
#include "society/input_error.hpp"

namespace ihu {

// Use as `try { cli.parse(argc, argv); } catch (const CLI::ParseError& e) { return
// command_line_exit(cli, e); }`.
// `--version`: the project's version and the commit it was configured from (CMake writes
// ihu_version.h).
inline void add_version_flag(CLI::App& app) { app.set_version_flag("--version", std::string("ihu_society ") + IHU_VERSION); }

inline int command_line_exit(const CLI::App& app, const CLI::ParseError& error) {
  if (error.get_exit_code() == 0) return app.exit(error);  // --help
  std::cerr << "command line: " << error.what() << std::endl;
  return kExitBadInput;
}

// A seed, count or id given as decimal digits: "-1" is refused instead of wrapping to 2^64 - 1.
inline const CLI::Validator kNonNegativeInteger(
    [](std::string& value) {
      return !value.empty() && value.find_first_not_of("0123456789") == std::string::npos
                 ? std::string()
                 : "must be a non-negative integer, not '" + value + "'";
    },
    "UINT");

}  // namespace ihu
