#include "talus/io/checkpoint_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "talus/core/archive.hpp"
#include "talus/io/write_error.hpp"

namespace talus::io {

namespace {

constexpr char kMagic[8] = {'T', 'A', 'L', 'U', 'S', 'C', 'K', 'P'};
constexpr std::size_t kHeader = 16;

std::uint32_t crc_of(const char* data, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths: feed it in pieces.
  while (n > 0) {
    const auto piece = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), piece);
    data += piece;
    n -= piece;
  }
  return static_cast<std::uint32_t>(crc);
}

void write_all(int fd, const std::string& bytes, const std::filesystem::path& file) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) throw write_failed(file);
    done += static_cast<std::size_t>(n);
  }
}

bool is_checkpoint_name(const std::filesystem::path& p) {
  const std::string n = p.filename().string();
  return n.size() > 9 && n.rfind("ckpt-", 0) == 0 && p.extension() == ".tck";
}

}  // namespace

std::string encode_checkpoint(std::uint64_t step, const std::string& fingerprint,
                              const std::string& state) {
  core::ArchiveWriter body;
  body.put(step);
  body.put_string(fingerprint);
  body.put_string(state);
  const std::string& b = body.data();
  std::string out(kHeader, '\0');
  std::memcpy(out.data(), kMagic, 8);
  const std::uint32_t version = kCheckpointVersion, crc = crc_of(b.data(), b.size());
  std::memcpy(out.data() + 8, &version, 4);
  std::memcpy(out.data() + 12, &crc, 4);
  out += b;
  return out;
}

Checkpoint decode_checkpoint(const std::string& bytes, const std::string& expected_fingerprint) {
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw CheckpointError("not a Talus checkpoint (no TALUSCKP header)");
  std::uint32_t version = 0, crc = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&crc, bytes.data() + 12, 4);
  if (version != kCheckpointVersion)
    throw CheckpointError(fmt::format("checkpoint format version {}, this Talus reads version {}",
                                      version, kCheckpointVersion));
  if (crc_of(bytes.data() + kHeader, bytes.size() - kHeader) != crc)
    throw CheckpointError("checksum mismatch: the file is corrupt or truncated");
  Checkpoint c;
  try {
    core::ArchiveReader in(std::string_view(bytes).substr(kHeader));
    c.step = in.get<std::uint64_t>();
    c.fingerprint = in.get_string();
    c.state = in.get_string();
    if (!in.at_end()) throw CheckpointError("trailing bytes after the state");
  } catch (const core::ArchiveError& e) {
    throw CheckpointError(e.what());
  }
  if (c.fingerprint != expected_fingerprint)
    throw CheckpointError(
        fmt::format("written by a different case (fingerprint {}, this case {}): only end_time and "
                    "[checkpoint] may change between a run and its resumption",
                    c.fingerprint, expected_fingerprint));
  return c;
}

Checkpoint read_checkpoint(const std::filesystem::path& file,
                           const std::string& expected_fingerprint) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError("cannot read " + file.string());
  std::ostringstream s;
  s << in.rdbuf();
  Checkpoint c = decode_checkpoint(s.str(), expected_fingerprint);
  c.file = file;
  return c;
}

std::filesystem::path write_checkpoint(const std::filesystem::path& dir, std::uint64_t step,
                                       const std::string& fingerprint, const std::string& state,
                                       int keep) {
  std::filesystem::create_directories(dir);
  const auto file = dir / fmt::format("ckpt-{:012d}.tck", step);
  const auto part = std::filesystem::path(file.string() + ".part");
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw write_failed(part);
  // A write that fails leaves no part file behind, and the checkpoints before it as they were.
  try {
    write_all(fd, encode_checkpoint(step, fingerprint, state), part);
    if (::fsync(fd) != 0) throw write_failed(part);
  } catch (...) {
    ::close(fd);
    std::error_code ec;
    std::filesystem::remove(part, ec);
    throw;
  }
  ::close(fd);
  std::filesystem::rename(part, file);
  const auto all = list_checkpoints(dir);
  for (std::size_t k = static_cast<std::size_t>(std::max(keep, 1)); k < all.size(); ++k) {
    std::error_code ec;
    std::filesystem::remove(all[k], ec);
  }
  return file;
}

std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && is_checkpoint_name(e.path())) out.push_back(e.path());
  }
  // The step is zero-padded in the name: the names sort as the steps do.
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a > b; });
  return out;
}

std::string fingerprint_of(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace talus::io
