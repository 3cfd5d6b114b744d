#pragma once
// Reading protobuf text files with errors that name the file, line, column and problem.

#include <filesystem>
#include <string>

#include <google/protobuf/message.h>

namespace ihu {

// Reads the whole file; throws InputError if it cannot be read.
std::string read_file(const std::filesystem::path& file);

// Parses text-format `file` into `message`; unknown fields and syntax errors throw InputError
// ("FILE:LINE:COL: problem"), and so does any number that is not finite (nan, inf: every
// double and float field of the project's files is a measure, a weight or a setting).
void parse_text_proto(const std::filesystem::path& file, google::protobuf::Message& message);

// Throws InputError naming `file`, the field path (e.g. "device[3].origin_m.x") and the value of
// the first double or float in `message` that is NaN or infinite.
void require_finite(const std::string& file, const google::protobuf::Message& message);

// Writes `message` in text format to `file` atomically (temporary file, then rename).
void write_text_proto(const std::filesystem::path& file, const google::protobuf::Message& message);

// Writes bytes to `file` atomically (temporary file, fsync, then rename).
void write_file_atomically(const std::filesystem::path& file, const std::string& bytes);
// Makes what was written to `file` (through any stream, flushed) durable: fsync.
void sync_file(const std::filesystem::path& file);

}  // namespace ihu
