// Checkpoints: the container refuses what it cannot trust, keeps the newest files, and a
// simulation restored from its own archive goes on bit for bit as the original.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "support.hpp"
#include "talus/core/archive.hpp"
#include "talus/io/checkpoint_file.hpp"

using namespace talus;

namespace {

std::string decode_error(const std::string& bytes, const std::string& fingerprint) {
  try {
    io::decode_checkpoint(bytes, fingerprint);
  } catch (const io::CheckpointError& e) {
    return e.what();
  }
  return "";
}

engine::Simulation bed(std::uint32_t seed) {
  std::vector<geometry::Wall> walls{test::floor_wall()};
  auto s = test::make_sim(test::glass_table(0.9, 0.3, 0.01), walls, 1e-5, {0.5, 0.0, -9.81}, 3e-4);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jit(-2e-4, 2e-4);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 6; ++k)
        s.add_particle({0,
                        0,
                        (i + j + k) % 3 ? 0.001 : 0.0015,
                        {0.0035 * i + jit(rng), 0.0035 * j + jit(rng), 0.002 + 0.0035 * k},
                        {},
                        {},
                        false});
  return s;
}

}  // namespace

TEST(Checkpoint, ContainerRoundTripsAndRefusesDamage) {
  const std::string bytes = io::encode_checkpoint(1234, "abc", std::string("state\0bytes", 11));
  const io::Checkpoint c = io::decode_checkpoint(bytes, "abc");
  EXPECT_EQ(c.step, 1234u);
  EXPECT_EQ(c.state, std::string("state\0bytes", 11));

  std::string flipped = bytes;
  flipped[20] ^= 1;
  EXPECT_NE(decode_error(flipped, "abc").find("checksum mismatch"), std::string::npos);
  EXPECT_NE(decode_error(bytes.substr(0, bytes.size() - 3), "abc").find("checksum"),
            std::string::npos);
  EXPECT_NE(decode_error(bytes.substr(0, 10), "abc").find("not a Talus checkpoint"),
            std::string::npos);
  std::string version = bytes;
  version[8] = 99;
  EXPECT_NE(decode_error(version, "abc").find("format version 99"), std::string::npos);
  EXPECT_NE(decode_error(bytes, "xyz").find("different case"), std::string::npos);
}

TEST(Checkpoint, KeepsTheNewest) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("talus-ckpt-test-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  for (std::uint64_t step : {100u, 2000u, 30000u}) io::write_checkpoint(dir, step, "f", "s", 2);
  const auto files = io::list_checkpoints(dir);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(io::read_checkpoint(files[0], "f").step, 30000u);
  EXPECT_EQ(io::read_checkpoint(files[1], "f").step, 2000u);
  std::filesystem::remove_all(dir);
}

TEST(Checkpoint, ARestoredSimulationGoesOnBitForBit) {
  engine::Simulation a = bed(5);
  for (int n = 0; n < 10000; ++n) a.step();  // settled into a bed on the floor
  ASSERT_GT(a.contact_count(), 30u);
  core::ArchiveWriter w;
  a.save(w);

  engine::Simulation b = bed(6);  // other positions: everything must come from the archive
  core::ArchiveReader r(w.data());
  b.restore(r);
  EXPECT_TRUE(r.at_end());
  for (int n = 0; n < 3000; ++n) {
    a.step();
    b.step();
  }
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa.x[i], pb.x[i]) << i;
    EXPECT_EQ(pa.w[i], pb.w[i]) << i;
  }
  EXPECT_EQ(a.pair_history(), b.pair_history());
  EXPECT_EQ(a.neighbor_builds(), b.neighbor_builds());
}

TEST(Checkpoint, AnArchiveOfAnotherSetUpIsRefused) {
  engine::Simulation a = bed(5);
  a.step();
  core::ArchiveWriter w;
  a.save(w);
  // A different time step.
  auto other = test::make_sim(test::glass_table(0.9, 0.3, 0.01), {test::floor_wall()}, 2e-5);
  core::ArchiveReader r(w.data());
  EXPECT_THROW(other.restore(r), core::ArchiveError);
  // Cut short anywhere: refused, never read past the end.
  for (std::size_t cut : {std::size_t{3}, w.data().size() / 2, w.data().size() - 1}) {
    engine::Simulation c = bed(5);
    core::ArchiveReader t(std::string_view(w.data()).substr(0, cut));
    EXPECT_THROW(c.restore(t), core::ArchiveError) << cut;
  }
}
