// Internal: line-by-line reading of text files through zlib (gzip-compressed or plain, detected by zlib),
// with the file name and line number for error messages.
#pragma once

#include <carepath/mdp/model.hpp>

#include <zlib.h>

#include <charconv>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

namespace carepath::mdp::detail {

class LineReader {
 public:
  explicit LineReader(const std::filesystem::path& path) : name_(path.string()) {
    file_ = gzopen(name_.c_str(), "rb");
    if (file_ == nullptr) throw ModelError(name_ + ": cannot open the file for reading");
    gzbuffer(file_, 1 << 17);
  }
  ~LineReader() {
    if (file_ != nullptr) gzclose(file_);
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// Next line without its end; false at end of file. Throws on a read error.
  bool next(std::string_view& line) {
    buffer_.clear();
    for (;;) {
      char chunk[8192];
      if (gzgets(file_, chunk, sizeof chunk) == nullptr) {
        int code = 0;
        const char* message = gzerror(file_, &code);
        if (code != Z_OK && code != Z_STREAM_END) fail(std::string("read error: ") + message);
        if (buffer_.empty()) return false;
        break;
      }
      buffer_ += chunk;
      if (!buffer_.empty() && buffer_.back() == '\n') break;
    }
    ++line_number_;
    while (!buffer_.empty() && (buffer_.back() == '\n' || buffer_.back() == '\r')) buffer_.pop_back();
    line = buffer_;
    return true;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw ModelError(name_ + ":" + std::to_string(line_number_) + ": " + what);
  }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] std::size_t line_number() const { return line_number_; }

 private:
  std::string name_;
  gzFile file_ = nullptr;
  std::string buffer_;
  std::size_t line_number_ = 0;
};

/// Splits whitespace-separated fields.
class Fields {
 public:
  explicit Fields(std::string_view line) : rest_(line) {}
  bool next(std::string_view& field) {
    std::size_t i = 0;
    while (i < rest_.size() && (rest_[i] == ' ' || rest_[i] == '\t')) ++i;
    rest_.remove_prefix(i);
    if (rest_.empty()) return false;
    std::size_t j = 0;
    while (j < rest_.size() && rest_[j] != ' ' && rest_[j] != '\t') ++j;
    field = rest_.substr(0, j);
    rest_.remove_prefix(j);
    return true;
  }
  [[nodiscard]] std::string_view rest() const { return rest_; }

 private:
  std::string_view rest_;
};

inline bool parse_uint(std::string_view s, std::uint64_t& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

inline bool parse_double(std::string_view s, double& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

/// A whole signed 64-bit integer ("-3"): false when empty, out of range or followed by anything.
inline bool parse_int(std::string_view s, std::int64_t& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && ec == std::errc() && p == s.data() + s.size();
}

/// A PRISM identifier: a letter or '_', then letters, digits and '_' (variable, constant names).
inline bool is_identifier(std::string_view s) {
  auto letter = [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch == '_'; };
  if (s.empty() || !letter(s[0])) return false;
  for (const char ch : s) {
    if (!letter(ch) && !(ch >= '0' && ch <= '9')) return false;
  }
  return true;
}

}  // namespace carepath::mdp::detail
