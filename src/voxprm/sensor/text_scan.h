#pragma once
// Small text helpers shared by the sensor readers (not part of the layer's interface).
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace voxprm::sensor_detail {

/// The shortest text that reads back as the same double ("0.1", "1e+300", "inf", "nan").
inline std::string numberText(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// Parses all of `tok` as a double (a leading '+' allowed; "nan" and "inf" accepted).
inline bool parseDouble(std::string_view tok, double& v) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

/// Parses all of `tok` as an unsigned 64-bit count (decimal digits only).
inline bool parseCount(std::string_view tok, std::uint64_t& v) {
  if (tok.empty()) return false;
  const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return ec == std::errc() && ptr == tok.data() + tok.size();
}

inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// The line without surrounding spaces, tabs and a trailing '\r'.
inline std::string_view trimmed(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits at runs of spaces and tabs into `out` (cleared first).
inline void splitWords(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    const std::size_t b = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
}

/// Reads lines one at a time ('\n' ends a line; a trailing '\r' stays, trimmed() drops it),
/// counting them from 1 and remembering where the rest of the text starts.
class LineReader {
 public:
  explicit LineReader(std::string_view text, std::size_t start = 0) : text_(text), pos_(start) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++line_no_;
    return true;
  }
  [[nodiscard]] std::uint64_t lineNo() const { return line_no_; }
  [[nodiscard]] std::size_t position() const { return pos_; }
  [[nodiscard]] bool ended() const { return pos_ >= text_.size(); }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::uint64_t line_no_{0};
};

}  // namespace voxprm::sensor_detail
