#include "talus/io/stl_file.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "talus/core/error.hpp"
#include "talus/io/input_file.hpp"
#include "talus/io/toml_reader.hpp"

namespace talus::io {

using core::Vec3;

namespace {

constexpr std::size_t kHeader = 84, kRecord = 50;

StlFile read_binary(const std::string& bytes) {
  StlFile out;
  out.binary = true;
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  out.facets.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    float v[12];
    std::memcpy(v, bytes.data() + kHeader + k * kRecord, sizeof v);
    // v[0..2] is the file's normal, not read.
    out.facets[k] = {{v[3], v[4], v[5]}, {v[6], v[7], v[8]}, {v[9], v[10], v[11]}};
  }
  return out;
}

// Whitespace-separated words with their lines.
class Words {
 public:
  Words(std::string_view text, const std::string& path, const std::string& key)
      : text_(text), path_(path), key_(key) {}
  bool next(std::string_view& word) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    word = text_.substr(start, pos_ - start);
    return true;
  }
  // The rest of the line (a solid's name).
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  std::string_view expect(std::string_view what) {
    std::string_view w;
    if (!next(w)) fail(fmt::format("the file ends where '{}' was expected", what));
    return w;
  }
  void expect_word(std::string_view want) {
    const std::string_view w = expect(want);
    if (w != want) fail(fmt::format("expected '{}', found '{}'", want, w.substr(0, 40)));
  }
  double number() {
    const std::string_view w = expect("a number");
    double v = 0.0;
    const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || p != w.data() + w.size())
      fail(fmt::format("'{}' is not a number", w.substr(0, 40)));
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw core::InputError(key_, 0, fmt::format("{} = {}:{}: {}", key_, path_, line_, what));
  }
  int line() const { return line_; }

 private:
  std::string_view text_;
  const std::string& path_;
  const std::string& key_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

StlFile read_ascii(std::string_view text, const std::string& path, const std::string& key) {
  StlFile out;
  Words in(text, path, key);
  std::string_view w;
  bool solid = false;
  while (in.next(w)) {
    if (!solid) {
      if (w != "solid") in.fail(fmt::format("expected 'solid', found '{}'", w.substr(0, 40)));
      in.skip_line();
      solid = true;
      continue;
    }
    if (w == "endsolid") {
      in.skip_line();
      solid = false;
      continue;
    }
    if (w != "facet")
      in.fail(fmt::format("expected 'facet' or 'endsolid', found '{}'", w.substr(0, 40)));
    out.line.push_back(in.line());
    in.expect_word("normal");
    for (int a = 0; a < 3; ++a) in.number();
    in.expect_word("outer");
    in.expect_word("loop");
    geometry::Facet f;
    for (Vec3* corner : {&f.a, &f.b, &f.c}) {
      const std::string_view v = in.expect("vertex");
      if (v != "vertex")
        in.fail(fmt::format("expected 'vertex' (a facet has three), found '{}'", v.substr(0, 40)));
      corner->x = in.number();
      corner->y = in.number();
      corner->z = in.number();
    }
    const std::string_view end = in.expect("endloop");
    if (end != "endloop")
      in.fail(
          fmt::format("expected 'endloop' after three vertices (a facet is a triangle), "
                      "found '{}'",
                      end.substr(0, 40)));
    in.expect_word("endfacet");
    out.facets.push_back(f);
  }
  if (solid) in.fail("the file ends without 'endsolid'");
  return out;
}

}  // namespace

StlFile read_stl(const std::string& path, const std::string& key) {
  require_regular_file(path, key);
  std::string bytes;
  try {
    bytes = read_text_file(path);
  } catch (const core::InputError&) {
    throw core::InputError(key, 0, fmt::format("{} = {}: cannot open the file", key, path));
  }
  if (bytes.size() >= kHeader) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (bytes.size() == kHeader + kRecord * static_cast<std::size_t>(count)) {
      StlFile f = read_binary(bytes);
      if (f.facets.empty())
        throw core::InputError(key, 0, fmt::format("{} = {}: the mesh has no facets", key, path));
      return f;
    }
  }
  std::size_t start = 0;
  while (start < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[start]))) ++start;
  if (bytes.compare(start, 5, "solid") != 0) {
    std::string binary;
    if (bytes.size() >= kHeader) {
      std::uint32_t count = 0;
      std::memcpy(&count, bytes.data() + 80, 4);
      binary = fmt::format(
          ", nor a binary one ({} bytes, where one of the {} facets its header "
          "gives has {})",
          bytes.size(), count, kHeader + kRecord * std::uint64_t{count});
    }
    throw core::InputError(
        key, 0,
        fmt::format("{} = {}: not an STL file: not an ASCII one (it does not begin with "
                    "'solid'){}",
                    key, path, binary));
  }
  StlFile f = read_ascii(bytes, path, key);
  if (f.facets.empty())
    throw core::InputError(key, 0, fmt::format("{} = {}: the mesh has no facets", key, path));
  return f;
}

std::string facet_place(const StlFile& file, std::size_t k) {
  if (k < file.line.size()) return fmt::format("facet {}, line {}", k + 1, file.line[k]);
  return fmt::format("facet {} of {}", k + 1, file.facets.size());
}

std::string ascii_stl(const std::vector<geometry::Facet>& facets, const std::string& name) {
  std::string s = fmt::format("solid {}\n", name);
  for (const geometry::Facet& f : facets) {
    const Vec3 n = core::normalized(core::cross(f.b - f.a, f.c - f.a));
    s += fmt::format("  facet normal {:.9g} {:.9g} {:.9g}\n    outer loop\n", n.x, n.y, n.z);
    for (const Vec3& v : {f.a, f.b, f.c})
      s += fmt::format("      vertex {:.17g} {:.17g} {:.17g}\n", v.x, v.y, v.z);
    s += "    endloop\n  endfacet\n";
  }
  s += fmt::format("endsolid {}\n", name);
  return s;
}

}  // namespace talus::io
