#include "talus/io/lammps_dump.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <unordered_set>

#include "talus/core/error.hpp"
#include "talus/core/stop_signal.hpp"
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

// Particle ids are 32-bit in Talus, and the sign bit is kept clear.
constexpr double kMaxId = 2147483647.0;

// The numbers of an ATOMS line into vals, one per column, each a finite number: a word, a
// NaN or an infinity is named with its column.
void read_row(LineReader& in, const std::string& line, const std::vector<std::string>& cols,
              std::vector<double>& vals) {
  std::istringstream row(line);
  std::string word;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (!(row >> word))
      in.fail(fmt::format("{} values on the line, for the {} ATOMS columns", c, cols.size()));
    const char* begin = word.c_str();
    char* end = nullptr;
    vals[c] = std::strtod(begin, &end);
    if (end == begin || *end != '\0')
      in.fail(fmt::format("column '{}' holds '{}', not a number", cols[c], word));
    if (!std::isfinite(vals[c]))
      in.fail(fmt::format("column '{}' holds '{}', not a finite number", cols[c], word));
  }
  if (row >> word)
    in.fail(fmt::format("more values on the line than the {} ATOMS columns", cols.size()));
}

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
  if (n > static_cast<std::int64_t>(kMaxId) + 1)
    in.fail(fmt::format("{} atoms: more than Talus numbers (2^31)", n));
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
  // Room for the atoms as they come, not for what the header claims: a damaged count must
  // not allocate terabytes before the file runs out.
  d.atoms.reserve(static_cast<std::size_t>(std::min<std::int64_t>(n, 1 << 16)));
  std::unordered_set<std::int64_t> ids;
  for (std::int64_t k = 0; k < n; ++k) {
    if ((k & 0xffff) == 0) core::stop_if_requested("reading the dump of [initial_state]");
    if (!in.next(line)) in.fail(fmt::format("the file ends after {} of {} atoms", k, n));
    read_row(in, line, cols, vals);
    DumpAtom a;
    const double id = vals[cid];
    if (!(id >= 0.0 && id <= kMaxId) || id != std::floor(id))
      in.fail(fmt::format("id {} is not an integer from 0 to 2^31 - 1", vals[cid]));
    a.id = static_cast<std::int64_t>(id);
    if (!ids.insert(a.id).second) in.fail(fmt::format("id {} again", a.id));
    if (!(vals[ctype] >= 1.0 && vals[ctype] <= kMaxId) || vals[ctype] != std::floor(vals[ctype]))
      in.fail(fmt::format("type {} is not an integer >= 1", vals[ctype]));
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
  // Nothing may follow but blank lines: more atom lines mean a wrong count, another ITEM a
  // second snapshot, and either would be read silently as something it is not.
  while (in.next(line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line.rfind("ITEM:", 0) == 0)
      in.fail(
          "a second snapshot: the file must hold only the state to start from (keep one "
          "snapshot, e.g. LAMMPS' write_dump)");
    in.fail(fmt::format("more atom lines than NUMBER OF ATOMS = {}", n));
  }
  return d;
}

}  // namespace talus::io
