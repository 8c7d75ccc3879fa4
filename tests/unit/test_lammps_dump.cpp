// Initial states from LAMMPS/LIGGGHTS text dumps, plain and gzip, mapped to materials by type.

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "talus/config/case_file.hpp"
#include "talus/core/error.hpp"
#include "talus/io/lammps_dump.hpp"

using namespace talus;

namespace {

const std::string kDump = R"(ITEM: TIMESTEP
30001
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS pp pp ff
0 0.099
0 0.099
-0.002 0.1
ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius mass
1 3 0.0015 0.0015 0 0 0 0 0 0 0 0.0015 3.53429173529e-05
2 1 0.01 0.02 0.01 0.5 0 -0.1 0 3 0 0.001 1.047e-05
3 2 0.03 0.02 0.01 0.4 0.1 0 1 0 0 0.0015 3.534e-05
)";

std::filesystem::path dir() {
  const auto d = std::filesystem::temp_directory_path() / "talus_dump_tests";
  std::filesystem::create_directories(d);
  return d;
}

std::string write_plain(const std::string& name, const std::string& text) {
  const auto p = dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string write_gzip(const std::string& name, const std::string& text) {
  const auto p = dir() / name;
  gzFile f = gzopen(p.string().c_str(), "wb");
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
  return p.string();
}

std::string case_text(const std::string& dump) {
  return R"([simulation]
time_step = 1e-6
end_time = 1e-5

[[materials]]
name = "glass"
density = 2500.0
youngs_modulus = 5e6
poisson_ratio = 0.45

[[contacts]]
between = ["glass", "glass"]
restitution = 0.9
friction = 0.3

[initial_state]
file = ")" +
         dump + R"("
format = "lammps-dump"
types = [ { type = 1, material = "glass" }, { type = 2, material = "glass" },
          { type = 3, material = "glass", fixed = true } ]
)";
}

}  // namespace

TEST(LammpsDump, ReadsColumnsByName) {
  for (const std::string& path : {write_plain("a.dump", kDump), write_gzip("a.dump.gz", kDump)}) {
    const io::Dump d = io::read_lammps_dump(path);
    EXPECT_EQ(d.timestep, 30001);
    ASSERT_EQ(d.atoms.size(), 3u);
    EXPECT_TRUE(d.periodic[0] && d.periodic[1] && !d.periodic[2]);
    EXPECT_EQ(d.box_hi.x, 0.099);
    EXPECT_EQ(d.box_lo.z, -0.002);
    EXPECT_EQ(d.atoms[1].type, 1);
    EXPECT_EQ(d.atoms[1].v.x, 0.5);
    EXPECT_EQ(d.atoms[1].v.z, -0.1);
    EXPECT_EQ(d.atoms[1].w.y, 3.0);
    EXPECT_EQ(d.atoms[2].radius, 0.0015);
  }
}

TEST(LammpsDump, InitialStateMapsTypesToMaterials) {
  const config::Case c = config::parse_case(case_text(write_gzip("b.dump.gz", kDump)), "case.toml");
  ASSERT_EQ(c.particles.size(), 3u);
  EXPECT_TRUE(c.particles[0].fixed);
  EXPECT_FALSE(c.particles[1].fixed);
  EXPECT_EQ(c.particles[1].velocity.x, 0.5);
  EXPECT_EQ(c.particles[1].radius, 0.001);
  // Glass 3 mm glued (type 3), glass 2 mm and glass 3 mm moving: a glued bead is a species of
  // its own, apart from the moving ones of its size.
  ASSERT_EQ(c.species.size(), 3u);
  EXPECT_TRUE(c.species[c.particles[0].species].fixed);
  EXPECT_FALSE(c.species[c.particles[1].species].fixed);
  EXPECT_EQ(state::species_label(c.species[c.particles[0].species], "glass"), "glass_3mm_fixed");
  // The dump's "pp pp ff" box becomes the periodic box.
  EXPECT_TRUE(c.settings.box.periodic[0] && c.settings.box.periodic[1] &&
              !c.settings.box.periodic[2]);
  EXPECT_EQ(c.settings.box.hi.x, 0.099);
  EXPECT_EQ(c.settings.box.lo.z, -0.002);
}

TEST(LammpsDump, BadDumpsNameTheLine) {
  auto fails = [](const std::string& text, const std::string& part) {
    try {
      io::read_lammps_dump(write_plain("bad.dump", text));
      ADD_FAILURE() << "no error for " << part;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  fails(kDump.substr(0, kDump.rfind("3 2 0.03")), "ends after 2 of 3 atoms");
  fails("ITEM: TIMESTEP\nx\n", "bad.dump:2: expected the timestep");
  std::string no_radius = kDump;
  no_radius.replace(no_radius.find(" radius"), 7, "");
  fails(no_radius, "lack 'radius'");
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kDump;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  fails(with("0.5 0 -0.1", "nan 0 -0.1"), "bad.dump:11: column 'vx' holds 'nan', not a finite");
  fails(with("0.5 0 -0.1", "inf 0 -0.1"), "bad.dump:11: column 'vx' holds 'inf', not a finite");
  fails(with("0.5 0 -0.1", "fast 0 -0.1"), "bad.dump:11: column 'vx' holds 'fast', not a number");
  fails(with("0 3 0 0.001", "0 3 0"), "bad.dump:11: 12 values on the line, for the 13 ATOMS");
  // The count, the ids and the types.
  fails(with("ATOMS\n3\n", "ATOMS\n2\n"), "bad.dump:12: more atom lines than NUMBER OF ATOMS = 2");
  fails(kDump + kDump, "bad.dump:13: a second snapshot");
  fails(with("2 1 0.01", "1 1 0.01"), "bad.dump:11: id 1 again");
  fails(with("2 1 0.01", "-2 1 0.01"), "bad.dump:11: id -2 is not an integer from 0");
  fails(with("2 1 0.01", "2147483648 1 0.01"), "bad.dump:11: id 2147483648 is not an integer");
  fails(with("2 1 0.01", "2.5 1 0.01"), "bad.dump:11: id 2.5 is not an integer");
  fails(with("2 1 0.01", "2 0 0.01"), "bad.dump:11: type 0 is not an integer >= 1");
  fails(with("ATOMS\n3\n", "ATOMS\n1000000000000\n"), "1000000000000 atoms: more than");
  // A count far beyond the lines: the file's end, not a failed allocation.
  fails(with("ATOMS\n3\n", "ATOMS\n2000000000\n"), "ends after 3 of 2000000000 atoms");
}

TEST(LammpsDump, UnmappedTypeIsAnInputError) {
  std::string text = case_text(write_plain("c.dump", kDump));
  const std::string entry = "{ type = 2, material = \"glass\" },";
  text.replace(text.find(entry), entry.size(), "");
  try {
    config::parse_case(text, "case.toml");
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("atoms of type 2"), std::string::npos) << e.what();
  }
}
