#pragma once
// Errors in what a user gave us (files, flags, configs). Thrown at start-up only; every
// message names the file, the field and the offending value, and mains exit with code 2.

#include <stdexcept>
#include <string>

namespace ihu {

class InputError : public std::runtime_error {
 public:
  // "FILE: FIELD: PROBLEM (value VALUE)"
  InputError(const std::string& file, const std::string& field, const std::string& problem,
             const std::string& value)
      : std::runtime_error(file + ": " + field + ": " + problem + " (value '" + value + "')") {}
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// Exit code of every executable for bad input.
inline constexpr int kExitBadInput = 2;

}  // namespace ihu
