#pragma once
// Doubles as text that reads back to the same bits (17 significant digits), for files and
// JSON lines that must compare byte for byte across runs.

#include <cstdio>
#include <string>

namespace ihu {

inline std::string exact_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace ihu
