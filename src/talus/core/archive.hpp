#pragma once
// A flat binary archive for checkpoints: values and arrays of trivially copyable types in
// native byte order, with named sections so that a reader out of step with the writer fails
// at once, naming where. Every read is bounds-checked: a truncated or corrupt archive throws
// ArchiveError, never reads past its end.

#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace talus::core {

class ArchiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArchiveWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* b = reinterpret_cast<const char*>(&v);
    data_.append(b, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    data_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_vector(const std::vector<bool>&) = delete;
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    data_.append(s);
  }
  // A section marker: the reader checks it with expect_section.
  void section(std::string_view name) { put_string(name); }

  const std::string& data() const { return data_; }

 private:
  std::string data_;
};

class ArchiveReader {
 public:
  explicit ArchiveReader(std::string_view data) : data_(data) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T), "a value"), sizeof(T));
    return v;
  }
  template <class T>
  void get(T& v) {
    v = get<T>();
  }
  template <class T>
  std::vector<T> get_vector() {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get<std::uint64_t>();
    if (n > (data_.size() - pos_) / sizeof(T))
      throw ArchiveError("an array of " + std::to_string(n) + " entries runs past the end");
    std::vector<T> v(n);
    const char* from = take(n * sizeof(T), "an array");
    if (n > 0) std::memcpy(v.data(), from, n * sizeof(T));  // an empty vector's data() may be null
    return v;
  }
  template <class T>
  void get_vector(std::vector<T>& v) {
    v = get_vector<T>();
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > data_.size() - pos_)
      throw ArchiveError("a string of " + std::to_string(n) + " bytes runs past the end");
    return std::string(take(n, "a string"), n);
  }
  void expect_section(std::string_view name) {
    const std::size_t at = pos_;
    std::string got;
    try {
      got = get_string();
    } catch (const ArchiveError&) {
      got = "(nothing readable)";
    }
    if (got != name)
      throw ArchiveError("expected section '" + std::string(name) + "' at byte " +
                         std::to_string(at) + ", found '" + got.substr(0, 40) + "'");
  }
  bool at_end() const { return pos_ == data_.size(); }

 private:
  const char* take(std::size_t n, const char* what) {
    if (n > data_.size() - pos_)
      throw ArchiveError(std::string("truncated: ") + what + " runs past the end at byte " +
                         std::to_string(pos_));
    const char* p = data_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::string_view data_;
  std::size_t pos_ = 0;
};

}  // namespace talus::core
