#pragma once
// Internal to io/: loading a whole input file and scanning it with line numbers, so every reader
// reports "path:line: what" and never trusts a count it has not checked against the file size.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace polyhex::io_detail {

/// The bytes of a regular, readable, non-empty file.
/// @throws IoError if it does not exist, is a directory or cannot be read; InvalidInput if empty.
std::string read_file_bytes(const std::string& path);

/// "path:line: message" (line omitted when 0).
std::string located(const std::string& path, size_t line, const std::string& message);

/// Splits text into lines; accepts \n, \r\n and lone \r endings, mixed in one file.
class LineScanner {
 public:
  LineScanner(std::string_view text, std::string path);
  /// Next line without its ending; false at the end of the text.
  bool next(std::string_view& line);
  /// Next line that is not blank once text from `comment` on is removed; false at the end.
  bool next_content(std::string_view& line, char comment = '#');
  size_t line_number() const { return line_; }
  /// Offset of the first byte not yet scanned.
  size_t offset() const { return pos_; }
  const std::string& path() const { return path_; }
  /// InvalidInput located at the current line.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::string_view text_;
  std::string path_;
  size_t pos_ = 0, line_ = 0;
};

/// Whitespace-separated tokens over lines, for formats where line breaks do not matter (MEDIT,
/// Gmsh); with a comment character, text from it to the end of its line is ignored.
class TokenScanner {
 public:
  TokenScanner(std::string_view text, const std::string& path, char comment = '\0');
  /// The next token; false at the end of the text.
  bool next(std::string_view& token);
  /// The next token, or InvalidInput naming `what` was expected.
  std::string_view expect(const std::string& what);
  int64_t integer(const std::string& what);
  double number(const std::string& what);
  /// A finite coordinate of `vertex`.
  double coordinate(int64_t vertex);
  /// The next token must be `marker` (e.g. "$EndNodes").
  void expect_marker(const char* marker);
  /// Skips whole lines up to and including the one that is only `marker`.
  void skip_lines_until(const std::string& marker, const std::string& section);
  const LineScanner& where() const { return scanner_; }
  size_t line() const { return scanner_.line_number(); }
  [[noreturn]] void fail(const std::string& message) const { scanner_.fail(message); }

 private:
  LineScanner scanner_;
  char comment_;
  std::vector<std::string_view> tokens_;
  size_t i_ = 0;
};

/// ASCII case-insensitive equality (format keywords).
bool iequals(std::string_view a, std::string_view b);

/// Whitespace-separated tokens of a line.
std::vector<std::string_view> split_tokens(std::string_view line);

/// Strict number parsing: the whole token must be the number. Throw InvalidInput via `where`.
double parse_double(std::string_view token, const LineScanner& where, const char* what);
/// A finite coordinate; NaN and Inf are rejected with a message naming `vertex`.
double parse_coordinate(std::string_view token, const LineScanner& where, int64_t vertex);
/// An integer; "1.5", "1e3", "x" and values beyond int64 are rejected.
int64_t parse_integer(std::string_view token, const LineScanner& where, const char* what);

/// Rejects a count that the file cannot hold (each item needs at least `min_bytes` bytes) or that
/// exceeds the int range, before anything is allocated for it.
void check_count(int64_t count, size_t min_bytes, size_t file_bytes, const std::string& path, size_t line,
                 const char* what);

/// Lower-case file extension with its dot (".obj"), "" when none.
std::string extension(const std::string& path);

}  // namespace polyhex::io_detail
