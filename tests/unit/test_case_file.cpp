// Case files: a valid case resolves; every kind of bad input is an InputError that names the
// key and its line before anything runs.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support.hpp"
#include "talus/config/case_file.hpp"
#include "talus/core/error.hpp"
#include "talus/io/stl_file.hpp"
#include "talus/io/toml_reader.hpp"
#include "talus/run/check_report.hpp"

using namespace talus;

namespace {

const std::string kValid = R"([simulation]
time_step = 1e-6
end_time = 0.002
gravity = [0.0, 0.0, -9.81]

[[materials]]
name = "glass"
density = 2500.0
youngs_modulus = 5e6
poisson_ratio = 0.45

[[contacts]]
between = ["glass", "glass"]
restitution = 0.9
friction = 0.3
rolling_friction = 0.0

[[particles]]
material = "glass"
diameter = 0.002
position = [0.0, 0.0, 0.0]
velocity = [0.5, 0.0, 0.0]
angular_velocity = [0.0, 0.0, 0.0]

[[particles]]
material = "glass"
diameter = 0.003
position = [0.01, 0.0, 0.0]

[[walls]]
type = "plane"
point = [0.0, 0.0, -0.01]
normal = [0.0, 0.0, 1.0]
material = "glass"

[output.trajectory]
particles = [0, 1]
every = 1
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

// Parses and expects an InputError whose message contains each of `parts`.
void expect_error(const std::string& text, std::initializer_list<std::string> parts, int line = -1,
                  const std::vector<std::string>& overrides = {}) {
  try {
    config::parse_case(text, "case.toml", overrides);
    ADD_FAILURE() << "no error; expected one mentioning " << *parts.begin();
  } catch (const core::InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << msg << "\n  lacks: " << p;
    if (line >= 0) {
      EXPECT_EQ(e.line(), line) << msg;
    }
  }
}

std::string temp_file(const std::string& name, const std::string& bytes) {
  return test::temp_file("talus_test_case_file", name, bytes);
}

}  // namespace

TEST(CaseFile, TheIssueExampleIsValid) {
  const config::Case c = config::parse_case(kValid, "case.toml");
  EXPECT_EQ(c.particles.size(), 2u);
  EXPECT_EQ(c.walls.size(), 1u);
  EXPECT_EQ(c.settings.time_step, 1e-6);
  EXPECT_EQ(c.particles[0].radius, 0.001);
  EXPECT_EQ(c.particles[0].velocity.x, 0.5);
  EXPECT_EQ(c.species.size(), 2u);
  EXPECT_EQ(c.particles[1].species, 1);
  // The trajectory it asks for, the segregation series a case of two species gets, and the
  // loads of its wall.
  ASSERT_EQ(c.outputs.size(), 3u);
  EXPECT_EQ(c.outputs[0].name, "trajectory");
  EXPECT_EQ(c.outputs[1].name, "segregation");
  EXPECT_EQ(c.outputs[2].name, "walls");
  EXPECT_NEAR(c.table.params<contact::HertzMindlin>(0, 0).youngs_eff, 3134796.2382445, 1e-6);
  // Defaults are written into the resolved case.
  EXPECT_TRUE(c.resolved["simulation"]["neighbor_skin"].is_number());
  EXPECT_TRUE(c.resolved["particles"][1]["velocity"].is_array());
}

TEST(CaseFile, UnknownKeyNamesLineAndSuggestion) {
  expect_error(replace(kValid, "end_time = 0.002", "end_tme = 0.002"),
               {"case.toml:3", "simulation.end_tme", "did you mean 'end_time'"}, 3);
  expect_error(replace(kValid, "[output.trajectory]", "[output.trajectroy]"),
               {"output.trajectroy", "did you mean 'trajectory'"});
  expect_error(kValid + "\n[solver]\nx = 1\n", {"unknown key 'solver'"});
}

TEST(CaseFile, WrongTypes) {
  expect_error(replace(kValid, "time_step = 1e-6", "time_step = \"small\""),
               {"case.toml:2", "simulation.time_step", "must be a number"}, 2);
  expect_error(replace(kValid, "position = [0.0, 0.0, 0.0]", "position = [0.0, 0.0]"),
               {"particles[0].position", "three numbers"});
  expect_error(replace(kValid, "particles = [0, 1]", "particles = [\"a\"]"),
               {"output.trajectory.particles", "integers"});
}

TEST(CaseFile, MissingRequiredKeys) {
  expect_error(replace(kValid, "density = 2500.0\n", ""),
               {"materials[0].density", "required key is missing"}, 6);
  expect_error(replace(kValid, "[simulation]", "[sim]"), {"sim"});
  expect_error("", {"[simulation]"});
}

TEST(CaseFile, PhysicallyInvalidValues) {
  expect_error(replace(kValid, "youngs_modulus = 5e6", "youngs_modulus = -5e6"),
               {"case.toml:9", "materials[0].youngs_modulus", "> 0"}, 9);
  expect_error(replace(kValid, "poisson_ratio = 0.45", "poisson_ratio = 0.5"),
               {"materials[0].poisson_ratio", "(-1, 0.5)"}, 10);
  expect_error(replace(kValid, "restitution = 0.9", "restitution = 1.2"),
               {"contacts[0].restitution", "(0, 1]"}, 14);
  expect_error(replace(kValid, "restitution = 0.9", "restitution = 0.0"), {"(0, 1]"});
  expect_error(replace(kValid, "friction = 0.3", "friction = -0.1"), {"contacts[0].friction"});
  expect_error(replace(kValid, "diameter = 0.002", "diameter = 0"), {"particles[0].diameter"});
  expect_error(replace(kValid, "normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]"),
               {"walls[0].normal", "non-zero"});
  expect_error(replace(kValid, "velocity = [0.5, 0.0, 0.0]", "velocity = [nan, 0.0, 0.0]"),
               {"particles[0].velocity", "finite"});
  expect_error(replace(kValid, "density = 2500.0", "density = inf"),
               {"materials[0].density", "finite"});
  expect_error(replace(kValid, "end_time = 0.002", "end_time = 0.002\nmax_overlap = 1.5"),
               {"simulation.max_overlap", "(0, 1)"});
  expect_error(replace(kValid, "type = \"plane\"", "type = \"sphere\""),
               {"walls[0].type", "half_cylinder"});
}

TEST(CaseFile, UnknownMaterialAndMissingPair) {
  expect_error(replace(kValid, "material = \"glass\"\ndiameter = 0.003",
                       "material = \"steel\"\ndiameter = 0.003"),
               {"particles[1].material", "no material named 'steel'"});
  const std::string two = replace(kValid, "[[contacts]]", R"([[materials]]
name = "steel"
density = 7800.0
youngs_modulus = 2e11
poisson_ratio = 0.3

[[contacts]])");
  expect_error(
      replace(two, "point = [0.0, 0.0, -0.01]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"glass\"",
              "point = [0.0, 0.0, -0.01]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"steel\""),
      {"no [[contacts]] entry between 'glass' and 'steel'"});
}

TEST(CaseFile, OverlappingParticlesNameBoth) {
  expect_error(replace(kValid, "position = [0.01, 0.0, 0.0]", "position = [0.002, 0.0, 0.0]"),
               {"particles[1].position", "overlaps particle 0", "particles[0]", "line 18"}, 28);
  expect_error(replace(kValid, "point = [0.0, 0.0, -0.01]", "point = [0.0, 0.0, -0.0005]"),
               {"particles[0].position", "overlaps wall"});
}

TEST(CaseFile, TimeStepTooLargeIsAnErrorAndLargeIsAWarning) {
  expect_error(replace(kValid, "time_step = 1e-6", "time_step = 1e-4"),
               {"simulation.time_step", "cannot resolve a contact"}, 2);
  const config::Case c =
      config::parse_case(replace(kValid, "time_step = 1e-6", "time_step = 3e-5"), "case.toml");
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings[0].find("Rayleigh"), std::string::npos) << c.warnings[0];
  EXPECT_TRUE(config::parse_case(kValid, "case.toml").warnings.empty());
}

TEST(CaseFile, PeriodicBox) {
  const std::string per =
      "end_time = 0.002\nperiodic = { axes = [\"x\", \"y\"], lo = [-0.05, -0.05, 0.0], hi = [0.05, "
      "0.05, 0.1] }";
  const config::Case c = config::parse_case(replace(kValid, "end_time = 0.002", per), "case.toml");
  EXPECT_TRUE(c.settings.box.periodic[0] && c.settings.box.periodic[1] &&
              !c.settings.box.periodic[2]);
  EXPECT_EQ(c.settings.box.length(0), 0.1);
  expect_error(replace(kValid, "end_time = 0.002",
                       "end_time = 0.002\nperiodic = { axes = [\"w\"], lo = [0.0, 0.0, 0.0], hi = "
                       "[1.0, 1.0, 1.0] }"),
               {"simulation.periodic.axes", "not an axis"});
  expect_error(replace(kValid, "end_time = 0.002",
                       "end_time = 0.002\nperiodic = { axes = [\"x\"], lo = [0.0, 0.0, 0.0], hi = "
                       "[0.005, 1.0, 1.0] }"),
               {"simulation.periodic", "less than 3 cut-offs"});
}

TEST(CaseFile, BadTrajectoryIdAndEvery) {
  expect_error(replace(kValid, "particles = [0, 1]", "particles = [0, 5]"),
               {"output.trajectory.particles", "no particle with id 5"});
  expect_error(replace(kValid, "every = 1\n", "every = 0\n"), {"output.trajectory.every"});
}

TEST(CaseFile, SyntaxErrorAndGarbage) {
  expect_error("[simulation\ntime_step = 1", {"case.toml:1", "not valid TOML"});
  expect_error(std::string("\x7f\x45\x4c\x46\x02\x01\x00\xff\xfe", 9), {"not valid TOML"});
}

TEST(CaseFile, OverridesApplyAndAreValidated) {
  const config::Case c = config::parse_case(
      kValid, "case.toml",
      {"simulation.end_time=0.01", "materials.0.density=2600", "walls.0.name=floor"});
  EXPECT_EQ(c.end_time, 0.01);
  EXPECT_EQ(c.table.materials()[0].density, 2600.0);
  EXPECT_EQ(c.walls[0].name, "floor");
  expect_error(kValid, {"--set", "poisson_ratio", "(-1, 0.5)"}, 0,
               {"materials.0.poisson_ratio=0.7"});
  expect_error(kValid, {"--set", "materials.3"}, 0, {"materials.3.density=1"});
  expect_error(kValid, {"unknown key", "simulation.tim_step"}, -1, {"simulation.tim_step=1e-6"});
  expect_error(kValid, {"expected key.path=value"}, 0, {"simulation.end_time"});
}

TEST(CaseFile, CheckReportShowsDerivedQuantities) {
  const std::string r = run::check_report(config::parse_case(kValid, "case.toml"));
  EXPECT_NE(r.find("T_Rayleigh"), std::string::npos) << r;
  EXPECT_NE(r.find("0.0001259"), std::string::npos) << r;  // T_R of the 2 mm bead
  EXPECT_NE(r.find("2 particles"), std::string::npos) << r;
  EXPECT_NE(r.find("estimated cost"), std::string::npos) << r;
  EXPECT_NE(r.find("timed over the first steps of this case"), std::string::npos) << r;
  EXPECT_NE(r.find("memory: about"), std::string::npos) << r;
  EXPECT_EQ(r.find("periodic"), std::string::npos) << r;
}

TEST(CaseFile, CheckReportShowsPeriodicAxesAndFixedBeads) {
  // Fixed beads come from a dump's types (fixed = true); here set on the parsed case.
  config::Case c = config::parse_case(kValid, "case.toml");
  c.particles[1].fixed = true;
  c.settings.box.periodic = {true, true, false};
  c.settings.box.lo = {-0.1, -0.1, 0.0};
  c.settings.box.hi = {0.1, 0.1, 0.0};
  const std::string r = run::check_report(c);
  EXPECT_NE(r.find("2 particles (1 fixed)"), std::string::npos) << r;
  EXPECT_NE(r.find("periodic along x, y: x in [-0.1, 0.1] m; y in [-0.1, 0.1] m"),
            std::string::npos)
      << r;
}

TEST(EditDistance, Basics) {
  EXPECT_EQ(io::edit_distance("end_time", "end_tme"), 1u);
  EXPECT_EQ(io::edit_distance("", "abc"), 3u);
  EXPECT_EQ(io::edit_distance("kitten", "sitting"), 3u);
}

TEST(CaseFile, DomainAndCheckpointKeys) {
  // The default domain: the particles' box with at least a metre of margin.
  const config::Case c = config::parse_case(kValid, "case.toml");
  EXPECT_DOUBLE_EQ(c.settings.domain_lo.x, -1.0);
  EXPECT_DOUBLE_EQ(c.settings.domain_hi.x, 1.01);
  const std::string domain =
      "gravity = [0.0, 0.0, -9.81]\ndomain = { lo = [-0.1, -0.1, -0.1], hi = ";
  const config::Case d = config::parse_case(
      replace(kValid, "gravity = [0.0, 0.0, -9.81]", domain + "[0.1, 0.1, 0.1] }"), "case.toml");
  EXPECT_DOUBLE_EQ(d.settings.domain_hi.z, 0.1);
  expect_error(replace(kValid, "gravity = [0.0, 0.0, -9.81]", domain + "[0.005, 0.1, 0.1] }"),
               {"particles[1].position", "outside simulation.domain", "particle 1"}, 29);
  expect_error(replace(kValid, "gravity = [0.0, 0.0, -9.81]", domain + "[0.1, -0.2, 0.1] }"),
               {"simulation.domain.hi", "must exceed lo along y"});
  EXPECT_EQ(c.checkpoint.keep, 2);
  EXPECT_DOUBLE_EQ(c.checkpoint.every_wall, 600.0);
  expect_error(kValid + "\n[checkpoint]\nkeep = 1\n", {"checkpoint.keep", "2 to 100"}, 41);
  expect_error(kValid + "\n[checkpoint]\nevery = -1\n", {"checkpoint.every", ">= 0"});
  expect_error(kValid + "\n[checkpoint]\nevry = 1\n", {"unknown key", "every"});
}

TEST(CaseFile, HookeContactsReadTheirOwnKeys) {
  const std::string hooke = replace(kValid, "restitution = 0.9\n",
                                    "model = \"hooke\"\nstiffness = 1000.0\nrestitution = 0.9\n");
  const config::Case c = config::parse_case(hooke, "case.toml");
  ASSERT_EQ(c.table.model(), 1u);
  const auto& h = c.table.params<contact::Hooke>(0, 0);
  EXPECT_EQ(h.stiffness, 1000.0);
  EXPECT_NEAR(h.tangential_stiffness, 2.0 / 7.0 * 1000.0, 1e-12);  // the default
  EXPECT_NEAR(h.damping_ratio, contact::linear_damping_ratio(0.9), 1e-15);
  EXPECT_EQ(h.friction, 0.3);
  // talus check's contact time is the oscillator's, whatever the speed.
  const config::TimingReport t = config::analyse_timing(c);
  const double m = core::sphere_mass(0.001, 2500.0);
  EXPECT_NEAR(t.species[0].contact_time, contact::Hooke::contact_time(h, 0.5 * m, 0.0, 0.0), 1e-15);
  EXPECT_NE(run::check_report(c).find("hooke contact time, the same at any impact speed"),
            std::string::npos)
      << run::check_report(c);
  // The default model is written into the resolved case.
  EXPECT_EQ(config::parse_case(kValid, "case.toml")
                .resolved["contacts"][0]["model"]
                .value_or(std::string()),
            "hertz-mindlin");
}

TEST(CaseFile, ContactModelErrorsNameTheKey) {
  expect_error(replace(kValid, "restitution = 0.9\n", "model = \"hook\"\nrestitution = 0.9\n"),
               {"contacts[0].model", "unknown contact model 'hook'", "'hertz-mindlin', 'hooke'"});
  expect_error(replace(kValid, "restitution = 0.9\n", "model = \"hooke\"\nrestitution = 0.9\n"),
               {"contacts[0].stiffness"});
  expect_error(replace(kValid, "restitution = 0.9\n",
                       "model = \"hooke\"\nstiffness = -5.0\nrestitution = 0.9\n"),
               {"contacts[0].stiffness", "k_n > 0"});
  // Hertz-Mindlin takes its stiffness from the materials: a stiffness key is unknown there.
  expect_error(replace(kValid, "restitution = 0.9\n", "stiffness = 1000.0\nrestitution = 0.9\n"),
               {"unknown key 'contacts[0].stiffness'"});
  // One model for every pair of a case.
  const std::string two = replace(kValid, "[[particles]]", R"([[materials]]
name = "steel"
density = 7800.0
youngs_modulus = 2e11
poisson_ratio = 0.3

[[contacts]]
between = ["glass", "steel"]
model = "hooke"
stiffness = 1000.0
restitution = 0.9
friction = 0.3

[[particles]])");
  expect_error(two, {"contacts[1].model", "one model"});
}

TEST(CaseFile, EndTimeOfNoStepIsRefusedAndOfTooManyStepsAWarning) {
  expect_error(replace(kValid, "end_time = 0.002", "end_time = 1e-9"),
               {"simulation.end_time", "less than one time step", "no step"}, 3);
  const config::Case c =
      config::parse_case(replace(kValid, "end_time = 0.002", "end_time = 1e300"), "case.toml");
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings[0].find("more than 10^12"), std::string::npos) << c.warnings[0];
  // talus check gives the step count in a few digits, not three hundred.
  EXPECT_NE(run::check_report(c).find(": 1e+306 steps"), std::string::npos) << run::check_report(c);
  EXPECT_TRUE(config::parse_case(kValid, "case.toml").warnings.empty());
}

TEST(CaseFile, WallMotionIsReadAndChecked) {
  const std::string plane = "normal = [0.0, 0.0, 1.0]\nmaterial = \"glass\"\n";
  auto with = [&](const std::string& motion) {
    return replace(kValid, plane, plane + "motion = " + motion + "\n");
  };
  const config::Case c = config::parse_case(
      with("{ type = \"rotate\", axis_point = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 2.0], "
           "angular_velocity = 3.0, start = 0.1, stop = 0.5 }"),
      "case.toml");
  const geometry::Motion& m = c.walls[0].motion;
  EXPECT_EQ(m.kind, geometry::Motion::Kind::kRotate);
  EXPECT_EQ(m.axis.z, 1.0);
  EXPECT_EQ(m.angular_velocity, 3.0);
  EXPECT_EQ(m.start, 0.1);
  EXPECT_EQ(m.stop, 0.5);
  // The wall's fastest point counts as an impact speed for the time step: none for a plane.
  EXPECT_EQ(config::analyse_timing(c).typical_speed, 1.0);
  const config::Case belt =
      config::parse_case(with("{ type = \"translate\", velocity = [3.0, 0.0, 0.0] }"), "case.toml");
  EXPECT_EQ(config::analyse_timing(belt).typical_speed, 3.0);
  expect_error(with("{ type = \"spin\" }"),
               {"walls[0].motion.type", "unknown motion 'spin'", "translate, rotate, oscillate"});
  expect_error(with("{ type = \"rotate\", axis_point = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 0.0], "
                    "angular_velocity = 1.0 }"),
               {"walls[0].motion.axis", "non-zero"});
  expect_error(with("{ type = \"oscillate\", direction = [0.0, 0.0, 1.0], amplitude = -1.0, "
                    "frequency = 10.0 }"),
               {"walls[0].motion.amplitude", "must be > 0 m"});
  expect_error(
      with("{ type = \"translate\", velocity = [1.0, 0.0, 0.0], start = 1.0, stop = 0.5 }"),
      {"walls[0].motion.stop", "must be after start"});
  // A velocity on the wall itself is not a key: it names motion.
  expect_error(replace(kValid, plane, plane + "velocity = [1.0, 0.0, 0.0]\n"), {"velocity"});
}

TEST(CaseFile, AMeshWallIsPlacedAndItsBadFacetNamed) {
  // The unit square in z = 0, scaled to 1 cm, turned 90 degrees about x (onto y = 0: the
  // point (x, y, 0) goes to (x, 0, y)) and moved 2 cm along y and 5 cm down.
  const std::vector<geometry::Facet> square = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}},
                                               {{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  temp_file("square.stl", io::ascii_stl(square, "square"));
  const std::string base = replace(kValid,
                                   "type = \"plane\"\npoint = [0.0, 0.0, -0.01]\n"
                                   "normal = [0.0, 0.0, 1.0]\nmaterial = \"glass\"\n",
                                   "type = \"mesh\"\nfile = \"square.stl\"\nscale = 0.01\n"
                                   "rotate = { axis = [1.0, 0.0, 0.0], angle_deg = 90.0 }\n"
                                   "translate = [0.0, 0.02, -0.05]\nmaterial = \"glass\"\n"
                                   "name = \"plate\"\n");
  const std::string path = temp_file("mesh-case.toml", base);
  const config::Case c = config::load_case(path);
  ASSERT_EQ(c.walls.size(), 1u);
  EXPECT_EQ(c.walls[0].name, "plate");
  const auto& mesh = std::get<geometry::TriangleMesh>(c.walls[0].shape);
  ASSERT_EQ(mesh.primitive_count(), 2u);
  const geometry::Facet& f = mesh.facets()[0];
  for (const auto& [got, want] :
       {std::pair{f.a, core::Vec3{0, 0.02, -0.05}}, std::pair{f.b, core::Vec3{0.01, 0.02, -0.05}},
        std::pair{f.c, core::Vec3{0.01, 0.02, -0.04}}}) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1e-17);
  }
  EXPECT_TRUE(c.warnings.empty());

  // A facet of no area, named with its line; corners a hair off merged, with a warning.
  std::vector<geometry::Facet> bad = square;
  bad.push_back({{2, 0, 0}, {3, 0, 0}, {4, 0, 0}});
  temp_file("bad.stl", io::ascii_stl(bad, "bad"));
  try {
    config::load_case(temp_file("bad-case.toml", replace(base, "square.stl", "bad.stl")));
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.key(), "walls[0].file");
    EXPECT_NE(std::string(e.what()).find("bad.stl: facet 3, line 16: has no area: its corners are "
                                         "on one line"),
              std::string::npos)
        << e.what();
  }
  std::vector<geometry::Facet> off = square;
  off[1].b.x += 1e-9;
  temp_file("off.stl", io::ascii_stl(off, "off"));
  const config::Case w =
      config::load_case(temp_file("off-case.toml", replace(base, "square.stl", "off.stl")));
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("1 facet corners lay within 1.41e-09 m of a vertex"),
            std::string::npos)
      << w.warnings[0];
}
