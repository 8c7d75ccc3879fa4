#include "talus/io/lammps_dump.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "talus/core/error.hpp"
#include "talus/io/input_file.hpp"

namespace talus::io {

namespace {

// Reads lines from a plain or gzip file (zlib reads both).
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), file_(open(path)) {
    if (!file_)
      throw core::InputError("initial_state.file", 0,
                             fmt::format("{}: cannot open the dump file", path));
  }
  ~LineReader() { gzclose(file_); }
  static gzFile open(const std::string& path) {
    require_regular_file(path, "initial_state.file");
    return gzopen(path.c_str(), "rb");
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  bool next(std::string& line) {
    line.clear();
    char buf[4096];
    while (gzgets(file_, buf, sizeof buf)) {
      line += buf;
      if (!line.empty() && line.back() == '\n') break;
    }
    if (line.empty()) return false;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    ++number_;
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw core::InputError("initial_state.file", number_,
                           fmt::format("{}:{}: {}", path_, number_, what));
  }
  std::string expect(const std::string& prefix) {
    std::string line;
    if (!next(line)) fail(fmt::format("the file ends where '{}' was expected", prefix));
    if (line.rfind(prefix, 0) != 0)
      fail(fmt::format("expected '{}', found '{}'", prefix, line.substr(0, 60)));
    return line.substr(prefix.size());
  }

 private:
  std::string path_;
  gzFile file_;
  int number_ = 0;
};

}  // namespace

Dump read_lammps_dump(const std::string& path) {
  LineReader in(path);
  Dump d;
  std::string line;
  in.expect("ITEM: TIMESTEP");
  if (!in.next(line) || !(std::istringstream(line) >> d.timestep)) in.fail("expected the timestep");
  in.expect("ITEM: NUMBER OF ATOMS");
  std::int64_t n = 0;
  if (!in.next(line) || !(std::istringstream(line) >> n) || n < 0)
    in.fail("expected the number of atoms");
  std::istringstream flags(in.expect("ITEM: BOX BOUNDS"));
  for (int a = 0; a < 3; ++a) {
    std::string f;
    flags >> f;
    d.periodic[a] = f == "pp";
    if (!in.next(line) || !(std::istringstream(line) >> d.box_lo[a] >> d.box_hi[a]))
      in.fail("expected the box bounds: lo hi");
  }
  std::istringstream head(in.expect("ITEM: ATOMS"));
  std::vector<std::string> cols;
  for (std::string c; head >> c;) cols.push_back(c);
  auto col = [&](const std::string& name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
  };
  for (const char* req : {"id", "type", "x", "y", "z", "radius"}) {
    if (col(req) < 0) in.fail(fmt::format("the ATOMS columns lack '{}'", req));
  }
  const int cid = col("id"), ctype = col("type"), cr = col("radius");
  const int cx[3] = {col("x"), col("y"), col("z")};
  const int cv[3] = {col("vx"), col("vy"), col("vz")};
  const int cw[3] = {col("omegax"), col("omegay"), col("omegaz")};
  std::vector<double> vals(cols.size());
  d.atoms.reserve(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) {
    if (!in.next(line)) in.fail(fmt::format("the file ends after {} of {} atoms", k, n));
    std::istringstream row(line);
    for (double& v : vals) {
      if (!(row >> v)) in.fail(fmt::format("expected {} numbers on the line", cols.size()));
    }
    if (!std::all_of(vals.begin(), vals.end(), [](double v) { return std::isfinite(v); }))
      in.fail("a value is not finite");
    DumpAtom a;
    a.id = static_cast<std::int64_t>(vals[cid]);
    a.type = static_cast<int>(vals[ctype]);
    a.radius = vals[cr];
    if (!(a.radius > 0.0)) in.fail("the radius must be > 0");
    for (int c = 0; c < 3; ++c) {
      a.x[c] = vals[cx[c]];
      if (cv[c] >= 0) a.v[c] = vals[cv[c]];
      if (cw[c] >= 0) a.w[c] = vals[cw[c]];
    }
    d.atoms.push_back(a);
  }
  return d;
}

}  // namespace talus::io
