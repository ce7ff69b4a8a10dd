#include "text_scanner.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.h"

namespace polyhex::io_detail {

std::string read_file_bytes(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw IoError(path + ": no such file");
  if (fs::is_directory(status)) throw IoError(path + ": is a directory, not a mesh file");
  if (!fs::is_regular_file(status)) throw IoError(path + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot be opened for reading (permission denied?)");
  const auto size = fs::file_size(path, ec);
  if (ec) throw IoError(path + ": cannot determine its size");
  if (size == 0) throw InvalidInput(path + ": the file is empty");
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<size_t>(in.gcount()) != size) throw IoError(path + ": read error");
  return bytes;
}

std::string located(const std::string& path, size_t line, const std::string& message) {
  return line ? path + ":" + std::to_string(line) + ": " + message : path + ": " + message;
}

LineScanner::LineScanner(std::string_view text, std::string path) : text_(text), path_(std::move(path)) {}

bool LineScanner::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const size_t end = text_.find_first_of("\r\n", pos_);
  ++line_;
  if (end == std::string_view::npos) {
    line = text_.substr(pos_);
    pos_ = text_.size();
    return true;
  }
  line = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  if (text_[end] == '\r' && pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
  return true;
}

bool LineScanner::next_content(std::string_view& line, char comment) {
  while (next(line)) {
    const size_t c = line.find(comment);
    if (c != std::string_view::npos) line = line.substr(0, c);
    if (line.find_first_not_of(" \t\f\v") != std::string_view::npos) return true;
  }
  return false;
}

void LineScanner::fail(const std::string& message) const { throw InvalidInput(located(path_, line_, message)); }

TokenScanner::TokenScanner(std::string_view text, const std::string& path, char comment)
    : scanner_(text, path), comment_(comment) {}

bool TokenScanner::next(std::string_view& token) {
  while (i_ >= tokens_.size()) {
    std::string_view line;
    if (!(comment_ ? scanner_.next_content(line, comment_) : scanner_.next(line))) return false;
    tokens_ = split_tokens(line);
    i_ = 0;
  }
  token = tokens_[i_++];
  return true;
}

std::string_view TokenScanner::expect(const std::string& what) {
  std::string_view token;
  if (!next(token)) scanner_.fail("unexpected end of file, expected " + what);
  return token;
}

int64_t TokenScanner::integer(const std::string& what) { return parse_integer(expect(what), scanner_, what.c_str()); }

double TokenScanner::number(const std::string& what) { return parse_double(expect(what), scanner_, what.c_str()); }

double TokenScanner::coordinate(int64_t vertex) {
  return parse_coordinate(expect("a coordinate of vertex " + std::to_string(vertex)), scanner_, vertex);
}

void TokenScanner::expect_marker(const char* marker) {
  const std::string_view token = expect(marker);
  if (token != marker) fail(std::string("expected ") + marker + ", got '" + std::string(token.substr(0, 40)) + "'");
}

void TokenScanner::skip_lines_until(const std::string& marker, const std::string& section) {
  tokens_.clear();
  i_ = 0;
  std::string_view line;
  while (scanner_.next(line)) {
    const auto t = split_tokens(line);
    if (t.size() == 1 && t[0] == marker) return;
  }
  fail("unexpected end of file in section " + section + ", expected " + marker);
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (true) {
    i = line.find_first_not_of(" \t\f\v\r\n", i);
    if (i == std::string_view::npos) break;
    size_t j = line.find_first_of(" \t\f\v\r\n", i);
    if (j == std::string_view::npos) j = line.size();
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

double parse_double(std::string_view token, const LineScanner& where, const char* what) {
  double value = 0;
  const char* first = token.data();
  if (!token.empty() && token[0] == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range) value = token[0] == '-' ? -HUGE_VAL : HUGE_VAL;
  else if (ec != std::errc() || ptr != token.data() + token.size() || token.empty())
    where.fail(std::string("expected a number for ") + what + ", got '" + std::string(token.substr(0, 40)) + "'");
  return value;
}

double parse_coordinate(std::string_view token, const LineScanner& where, int64_t vertex) {
  const double x = parse_double(token, where, "a coordinate");
  if (!std::isfinite(x))
    where.fail("vertex " + std::to_string(vertex) + " has a non-finite coordinate '" + std::string(token.substr(0, 40)) +
               "'");
  return x;
}

int64_t parse_integer(std::string_view token, const LineScanner& where, const char* what) {
  int64_t value = 0;
  const char* first = token.data();
  if (!token.empty() && token[0] == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range)
    where.fail(std::string(what) + " '" + std::string(token.substr(0, 40)) + "' is out of range");
  if (ec != std::errc() || ptr != token.data() + token.size() || token.empty())
    where.fail(std::string("expected an integer for ") + what + ", got '" + std::string(token.substr(0, 40)) + "'");
  return value;
}

void check_count(int64_t count, size_t min_bytes, size_t file_bytes, const std::string& path, size_t line,
                 const char* what) {
  if (count < 0) throw InvalidInput(located(path, line, std::string("negative number of ") + what));
  if (count > std::numeric_limits<int>::max() ||
      (min_bytes > 0 && static_cast<uint64_t>(count) > file_bytes / min_bytes + 1))
    throw InvalidInput(located(path, line,
                               "the header claims " + std::to_string(count) + " " + what + ", more than the " +
                                   std::to_string(file_bytes) + "-byte file can hold"));
}

std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace polyhex::io_detail
