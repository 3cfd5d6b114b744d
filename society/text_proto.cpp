#include "society/text_proto.hpp"

#include <fcntl.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "society/input_error.hpp"

namespace ihu {
namespace {

// Keeps the first parse error with its position.
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (message_.empty()) {
      message_ = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    }
  }
  const std::string& message() const { return message_; }

 private:
  std::string message_;
};

// The first non-finite double or float in `m`, as "field.sub[2].x" and its value; empty if none.
bool first_non_finite(const google::protobuf::Message& m, const std::string& prefix,
                      std::string& field, double& value) {
  using google::protobuf::FieldDescriptor;
  const google::protobuf::Reflection& r = *m.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  r.ListFields(m, &fields);  // the fields that are set, in field-number order
  for (const FieldDescriptor* f : fields) {
    const std::string name = prefix + f->name();
    const int n = f->is_repeated() ? r.FieldSize(m, f) : 1;
    for (int i = 0; i < n; ++i) {
      const std::string at = f->is_repeated() ? name + "[" + std::to_string(i) + "]" : name;
      double v = 0;
      switch (f->cpp_type()) {
        case FieldDescriptor::CPPTYPE_DOUBLE:
          v = f->is_repeated() ? r.GetRepeatedDouble(m, f, i) : r.GetDouble(m, f);
          break;
        case FieldDescriptor::CPPTYPE_FLOAT:
          v = f->is_repeated() ? r.GetRepeatedFloat(m, f, i) : r.GetFloat(m, f);
          break;
        case FieldDescriptor::CPPTYPE_MESSAGE: {
          const auto& sub = f->is_repeated() ? r.GetRepeatedMessage(m, f, i) : r.GetMessage(m, f);
          if (first_non_finite(sub, at + ".", field, value)) return true;
          continue;
        }
        default:
          continue;
      }
      if (!std::isfinite(v)) {
        field = at;
        value = v;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

void require_finite(const std::string& file, const google::protobuf::Message& message) {
  std::string field;
  double value = 0;
  if (first_non_finite(message, "", field, value)) {
    std::ostringstream v;
    v << value;
    throw InputError(file, field, "must be a finite number", v.str());
  }
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(file.string() + ": cannot be read");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void parse_text_proto(const std::filesystem::path& file, google::protobuf::Message& message) {
  const std::string text = read_file(file);
  FirstError errors;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &message)) {
    throw InputError(file.string() + ":" + errors.message());
  }
  require_finite(file.string(), message);
}

void write_file_atomically(const std::filesystem::path& file, const std::string& bytes) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    throw std::runtime_error(tmp.string() + ": cannot be written");
  }
  // a failure leaves neither the file half-written nor the temporary behind
  const auto fail = [&tmp](const std::string& why) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(why);
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      ::close(fd);
      fail(tmp.string() + ": write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) fail(tmp.string() + ": could not be made durable");
  std::error_code renamed;
  std::filesystem::rename(tmp, file, renamed);
  if (renamed) fail(file.string() + ": cannot be written (" + renamed.message() + ")");
}

void sync_file(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error(file.string() + ": cannot be opened to sync");
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced) throw std::runtime_error(file.string() + ": could not be made durable");
}

void write_text_proto(const std::filesystem::path& file, const google::protobuf::Message& message) {
  std::string text;
  google::protobuf::TextFormat::Printer printer;
  printer.PrintToString(message, &text);
  write_file_atomically(file, text);
}

}  // namespace ihu
