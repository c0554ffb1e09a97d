// Internal: line-by-line reading of text files through zlib (gzip-compressed or plain, detected by zlib),
// with the file name and line number for error messages.
#pragma once

#include <carepath/mdp/model.hpp>

#include "inflate_ahead.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace carepath::mdp::detail {

/// The longest line the explicit readers accept (bytes, without its end): a longer one is an error naming
/// the file and line, so that a line of a gigabyte (in a megabyte of .gz) is not read into memory.
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 24;

/// Lines of a file, each a view into one block buffer (no copy, no allocation per line). A line may not
/// hold a NUL or another control byte other than a tab (nor a CR but at its end): either is an error
/// naming the line and column, with the byte written escaped, since it would change what the line says.
class LineReader {
 public:
  /// With `inflate_ahead`, a gzip file of kInflateAheadBytes or more is inflated on a second thread
  /// (InflateAhead) while this one parses: the same lines, and the same errors but for the line at which
  /// zlib's error on a corrupt file is reported.
  explicit LineReader(const std::filesystem::path& path, bool inflate_ahead = false) : name_(path.string()) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw ModelError(name_ + ": is a folder, not a file");
    file_ = gzopen(name_.c_str(), "rb");
    if (file_ == nullptr) throw ModelError(name_ + ": cannot open the file for reading");
    gzbuffer(file_, 1u << 16);
    buffer_.resize(kFirstBlock);  // small files stay small; a large one grows the buffer to 2 kBlock
    if (inflate_ahead) {
      const auto size = std::filesystem::file_size(path, ec);
      // gzdirect reads the file's first bytes to tell gzip from plain text (which needs no second thread).
      if (!ec && size >= kInflateAheadBytes && gzdirect(file_) == 0) {
        try {
          ahead_ = std::make_unique<InflateAhead>(file_);
        } catch (const std::exception&) {  // no thread (or no memory for its blocks) to be had: read on this one
        }
      }
    }
  }
  ~LineReader() {
    ahead_.reset();  // the worker stops before its file closes
    if (file_ != nullptr) gzclose(file_);
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// Next line without its end (LF or CRLF); false at end of file. Throws on a read error, a line longer
  /// than kMaxLineBytes, or a control byte.
  bool next(std::string_view& line) {
    std::size_t scanned = begin_;  // no line end nor forbidden byte in [begin_, scanned)
    for (;;) {
      const char* data = buffer_.data();
      bool cr_at_block_end = false;
      for (std::size_t at = special_at(data, scanned, end_); at < end_; at = special_at(data, at + 1, end_)) {
        const char c = data[at];
        if (c == '\n') {
          line = take(at, at + 1);
          return true;
        }
        if (c == '\t') continue;
        if (c == '\r' && at + 1 < end_ && data[at + 1] == '\n') continue;  // CRLF
        if (c == '\r' && at + 1 == end_ && !eof_) {
          scanned = at;  // a CR at the end of the block: decided once the next block is read
          cr_at_block_end = true;
          break;
        }
        if (c == '\r' && at + 1 == end_) continue;  // a CR ending the file
        ++line_number_;
        fail_control(std::string_view(data + begin_, at + 1 - begin_));
      }
      if (!cr_at_block_end) scanned = end_;
      if (eof_) {
        if (begin_ == end_) return false;
        line = take(end_, end_);
        return true;
      }
      fill();
      scanned -= shifted_;
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw ModelError(name_ + ":" + std::to_string(line_number_) + ": " + what);
  }
  [[nodiscard]] const std::string& name() const { return name_; }
  /// Whether a second thread inflates the file (the constructor's choice).
  [[nodiscard]] bool inflating_ahead() const { return ahead_ != nullptr; }
  [[nodiscard]] std::size_t line_number() const { return line_number_; }

 private:
  static constexpr unsigned kBlock = 1u << 18;                    // the most read at once
  static constexpr std::uintmax_t kInflateAheadBytes = 1u << 20;  // gzip files from this size, when asked
  static constexpr unsigned kFirstBlock = 1u << 14;               // the buffer's first size

  // The line [begin_, stop), the next one starting at `after`; checks its bytes.
  std::string_view take(std::size_t stop, std::size_t after) {
    ++line_number_;
    std::size_t length = stop - begin_;
    if (length > kMaxLineBytes) fail_long();
    const char* text = buffer_.data() + begin_;
    if (length > 0 && text[length - 1] == '\r') --length;
    begin_ = after;
    return {text, length};
  }

  // The first byte in [from, to) below 0x20 (a line end, a tab, a CR or a forbidden byte) or equal to 0x7f,
  // or `to`: eight bytes at a time. In each word such a byte sets its high bit in `flags`, and the borrow's
  // false alarms only ever sit above a true one, so the lowest set bit is the byte sought.
  static std::size_t special_at(const char* data, std::size_t from, std::size_t to) noexcept {
    static_assert(std::endian::native == std::endian::little, "the lowest flagged byte is the first in memory");
    constexpr std::uint64_t kOnes = 0x0101010101010101ull, kHigh = 0x8080808080808080ull;
    std::size_t i = from;
    for (; i + 8 <= to; i += 8) {
      std::uint64_t x = 0;
      std::memcpy(&x, data + i, 8);
      const std::uint64_t del = x ^ (0x7f * kOnes);
      const std::uint64_t flags = (((x - 0x20 * kOnes) & ~x) | ((del - kOnes) & ~del)) & kHigh;
      if (flags != 0) return i + static_cast<std::size_t>(__builtin_ctzll(flags) >> 3);
    }
    for (; i < to; ++i) {
      const auto byte = static_cast<unsigned char>(data[i]);
      if (byte < 0x20 || byte == 0x7f) return i;
    }
    return to;
  }

  // Moves the unread part to the front (growing the buffer when one line fills it) and reads a block.
  void fill() {
    const std::size_t pending = end_ - begin_;
    if (pending > kMaxLineBytes) {
      ++line_number_;
      fail_long();
    }
    if (begin_ > 0) std::memmove(buffer_.data(), buffer_.data() + begin_, pending);
    shifted_ = begin_;
    begin_ = 0;
    end_ = pending;
    // Double the buffer when the last read filled it (a large file: reads grow to kBlock, the buffer to
    // 2 kBlock) or when the pending line leaves less than kFirstBlock free (a long line, up to kMaxLineBytes).
    if ((grow_ && buffer_.size() < 2 * std::size_t{kBlock}) || buffer_.size() - end_ < kFirstBlock)
      buffer_.resize(2 * buffer_.size());
    const auto room = static_cast<unsigned>(std::min<std::size_t>(buffer_.size() - end_, kBlock));
    const BlockRead read = ahead_ != nullptr ? ahead_->read(buffer_.data() + end_, room)
                                             : read_gz_block(file_, buffer_.data() + end_, room);
    const int got = read.got;
    grow_ = got > 0 && static_cast<unsigned>(got) == room;
    if (got < 0) fail(std::string("read error: ") + read.message);
    if (got == 0) {
      if (read.code != Z_OK && read.code != Z_STREAM_END && read.code != Z_BUF_ERROR)
        fail(std::string("read error: ") + read.message);
      eof_ = true;
    }
    end_ += static_cast<std::size_t>(got);
  }

  [[noreturn]] void fail_long() const {
    fail("line longer than " + std::to_string(kMaxLineBytes) + " bytes (the most a line may hold)");
  }
  [[noreturn]] void fail_control(std::string_view text) const {
    for (std::size_t i = 0; i < text.size(); ++i) {
      const auto byte = static_cast<unsigned char>(text[i]);
      if ((byte < 0x20 && byte != '\t') || byte == 0x7f) {
        constexpr char kHex[] = "0123456789abcdef";
        const std::string escaped = {'\\', 'x', kHex[byte >> 4], kHex[byte & 15]};
        fail("column " + std::to_string(i + 1) + " holds the control byte " + escaped +
             (byte == 0 ? " (a NUL: not a text file?)" : ""));
      }
    }
    fail("a control byte");
  }

  std::string name_;
  gzFile file_ = nullptr;
  std::unique_ptr<InflateAhead> ahead_;  // the reads of file_, when a second thread inflates it
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  // the unread bytes of buffer_
  std::size_t shifted_ = 0;          // how far the last fill() moved the unread bytes down
  bool eof_ = false;
  bool grow_ = false;  // the last read filled the room it had
  std::size_t line_number_ = 0;
};

/// A whole text file in one string (one copy in memory: the file's size is reserved before reading). Throws
/// ModelError naming the file for a folder, a file that cannot be read, or a NUL byte (naming its line).
inline std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ModelError(path.string() + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path.string() + ": cannot open the file for reading");
  std::string text;
  if (const auto size = std::filesystem::file_size(path, ec); !ec) text.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw ModelError(path.string() + ": read error");
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw ModelError(path.string() + ":" + std::to_string(line) + ": not a text file (it holds a NUL byte)");
  }
  return text;
}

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

  /// The next field read as a number in place (one pass over its digits, not a split and then a parse):
  /// true when there is a field and all of it is the number; false with the field in `field` otherwise
  /// (empty when there is none).
  template <class Number>
  bool number(Number& out, std::string_view& field) {
    std::size_t i = 0;
    while (i < rest_.size() && (rest_[i] == ' ' || rest_[i] == '\t')) ++i;
    rest_.remove_prefix(i);
    const char* begin = rest_.data();
    const char* end = begin + rest_.size();
    if constexpr (std::is_floating_point_v<Number>) {
      if (const char* stop = simple_decimal(begin, end, out)) {
        rest_.remove_prefix(static_cast<std::size_t>(stop - begin));
        return true;
      }
    }
    const auto [stop, ec] = std::from_chars(begin, end, out);
    if (ec == std::errc() && stop != begin && (stop == end || *stop == ' ' || *stop == '\t')) {
      if constexpr (std::is_floating_point_v<Number>) {
        if (!std::isfinite(out)) return fail_field(field);
      }
      rest_.remove_prefix(static_cast<std::size_t>(stop - begin));
      return true;
    }
    return fail_field(field);
  }

 private:
  // Clinger's fast path for the decimals explicit files hold ("0.98", "1", "0.3333333333333333"): digits
  // with at most one '.', at most 19 significant digits forming an integer below 2^53, and at most 22
  // after the point, so that integer / 10^k (both exact doubles) is one correctly rounded division, the
  // value std::from_chars gives. Returns where the field ends, or nullptr to leave it to std::from_chars
  // (signs, exponents, longer digit strings, anything else).
  template <class Number>
  static const char* simple_decimal(const char* p, const char* end, Number& out) noexcept {
    static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                         1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    std::uint64_t mantissa = 0;
    int digits = 0, after_point = -1;
    const char* q = p;
    for (; q != end; ++q) {
      const char c = *q;
      if (c >= '0' && c <= '9') {
        if (++digits > 19) return nullptr;
        mantissa = mantissa * 10 + static_cast<std::uint64_t>(c - '0');
        if (after_point >= 0) ++after_point;
      } else if (c == '.' && after_point < 0) {
        after_point = 0;
      } else if (c == ' ' || c == '\t') {
        break;
      } else {
        return nullptr;
      }
    }
    if (digits == 0 || after_point == 0 || mantissa > (std::uint64_t{1} << 53) || after_point > 22) return nullptr;
    const auto value = static_cast<double>(mantissa);
    out = static_cast<Number>(after_point > 0 ? value / kPowers[after_point] : value);
    return q;
  }

  bool fail_field(std::string_view& field) {
    std::size_t j = 0;
    while (j < rest_.size() && rest_[j] != ' ' && rest_[j] != '\t') ++j;
    field = rest_.substr(0, j);
    return false;
  }

 public:
 private:
  std::string_view rest_;
};

inline bool parse_uint(std::string_view s, std::uint64_t& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

/// A whole finite number: false for "nan", "inf" and the like, which no explicit file may hold (a DRN
/// reward [nan] was read and `check` printed "value nan" with exit 0).
inline bool parse_double(std::string_view s, double& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(out);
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
