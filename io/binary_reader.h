#pragma once
// Internal to io/: bounds-checked reading of binary numbers in either byte order.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/error.h"

namespace polyhex::io_detail {

class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, size_t offset, std::string path, bool big_endian)
      : bytes_(bytes), pos_(offset), path_(std::move(path)), swap_(big_endian != (std::endian::native == std::endian::big)) {}

  template <class T>
  T read(const char* what) {
    if (pos_ + sizeof(T) > bytes_.size())
      throw InvalidInput(path_ + ": truncated at byte " + std::to_string(pos_) + " while reading " + what);
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + pos_, sizeof(T));
    if (swap_)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    T value;
    std::memcpy(&value, raw, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  void skip(size_t n, const char* what) {
    if (pos_ + n > bytes_.size())
      throw InvalidInput(path_ + ": truncated at byte " + std::to_string(pos_) + " while reading " + what);
    pos_ += n;
  }
  size_t offset() const { return pos_; }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  size_t pos_;
  std::string path_;
  bool swap_;
};

}  // namespace polyhex::io_detail
