// Sweep files: grid, zip, one-at-a-time and screen expansion, ranges, fixed values, replicates
// and their seeds, and bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <cmath>

#include "talus/core/error.hpp"
#include "talus/run/summary.hpp"
#include "talus/sweep/sweep_spec.hpp"
#include "talus/sweep/sweep_table.hpp"

using namespace talus;

namespace {

std::filesystem::path write_sweep(const std::string& name, const std::string& body) {
  const auto dir = std::filesystem::temp_directory_path() / "talus_sweep_tests";
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file) << "base = \"" << TALUS_SOURCE_DIR << "/tests/data/tiny-chute.toml\"\n"
                      << body;
  return file;
}

// A sweep file with this body is refused, with `part` in the message.
void fails(const std::string& body, const std::string& part) {
  try {
    sweep::load_sweep(write_sweep("bad.toml", body));
    ADD_FAILURE() << "no error for " << part;
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Sweep, GridIsTheFullProductWithReplicatesInnermost) {
  const auto spec = sweep::load_sweep(write_sweep("grid.toml", R"(replicates = 2
seed = 10
[[axes]]
key = "fill.fraction"
values = [0.2, 0.3]
[[axes]]
key = "chute.inclination_deg"
values = [25.0, 30.0, 35.0]
)"));
  EXPECT_EQ(spec.seed_key, "fill.seed");
  const auto runs = sweep::expand(spec);
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(sweep::point_count(spec), 6u);
  EXPECT_EQ(runs[0].name, "p000_r0");
  EXPECT_EQ(runs[1].name, "p000_r1");
  EXPECT_EQ(runs[0].seed, 10);
  EXPECT_EQ(runs[1].seed, 11);
  EXPECT_EQ(runs[0].overrides,
            (std::vector<std::string>{"fill.fraction=0.2", "chute.inclination_deg=25.0",
                                      "fill.seed=10"}));
  // The last axis varies fastest.
  EXPECT_EQ(runs[2].overrides[1], "chute.inclination_deg=30.0");
  EXPECT_EQ(runs[6].overrides[0], "fill.fraction=0.3");
  EXPECT_EQ(runs[11].overrides,
            (std::vector<std::string>{"fill.fraction=0.3", "chute.inclination_deg=35.0",
                                      "fill.seed=11"}));
}

TEST(Sweep, ZipPairsTheAxesAndRangesStep) {
  const auto spec = sweep::load_sweep(write_sweep("zip.toml", R"(mode = "zip"
[[axes]]
key = "fill.fraction"
from = 0.2
to = 0.6
step = 0.1
[[axes]]
key = "chute.cross_section"
values = [{ shape = "semicircle", radius = 0.04 }, { shape = "v", half_angle_deg = 45.0, height = 0.04 },
          { shape = "rectangle", width = 0.06, height = 0.04 }, { shape = "semicircle", radius = 0.05 },
          { shape = "semicircle", radius = 0.06 }]
labels = ["half pipe", "V", "rectangle", "pipe 50", "pipe 60"]
)"));
  const auto runs = sweep::expand(spec);
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(spec.axes[0].values, (std::vector<std::string>{"0.2", "0.3", "0.4", "0.5", "0.6"}));
  EXPECT_EQ(spec.axes[0].numeric.size(), 5u);
  EXPECT_EQ(runs[1].overrides[0], "fill.fraction=0.3");
  EXPECT_EQ(runs[1].overrides[1],
            "chute.cross_section={ half_angle_deg = 45.0, height = 0.04, shape = 'v' }");
  EXPECT_EQ(spec.axes[1].labels[2], "rectangle");
  EXPECT_TRUE(spec.axes[1].numeric.empty());
}

TEST(Sweep, BadSweepFilesNameTheKey) {
  fails(
      "mode = \"zip\"\n[[axes]]\nkey = \"a\"\nvalues = [1, 2]\n[[axes]]\nkey = \"b\"\nvalues = "
      "[1]\n",
      "equal length");
  fails("[[axes]]\nkey = \"a\"\nvalues = [1]\nfrom = 0.0\n", "either values");
  fails("[[axes]]\nkey = \"a\"\nfrom = 1.0\nto = 0.0\nstep = 0.1\n", "step > 0 and to >= from");
  fails("replicates = 0\n[[axes]]\nkey = \"a\"\nvalues = [1]\n", "replicates");
  fails("", "at least one [[axes]]");
  fails("[[axes]]\nkey = \"a\"\nvalues = [1]\nlabels = [\"x\", \"y\"]\n", "one label per value");
  fails("[[axes]]\nkey = \"a\"\nvalue = [1]\n", "did you mean 'values'");
}

TEST(Sweep, OneAtATimeVariesEachAxisAloneAgainstTheBase) {
  const auto spec = sweep::load_sweep(write_sweep("oat.toml", R"(mode = "one_at_a_time"
set = ["fill.fraction=0.25"]
[[axes]]
key = "chute.inclination_deg"
values = [25.0, 35.0]
[[axes]]
key = "contacts.0.friction"
values = [0.5]
)"));
  // The base's values come first, read from the case file.
  EXPECT_EQ(spec.axes[0].labels, (std::vector<std::string>{"30 (base)", "25", "35"}));
  EXPECT_EQ(spec.axes[1].values.front(), "0.3");
  const auto runs = sweep::expand(spec);
  ASSERT_EQ(sweep::point_count(spec), 4u);  // the base, two inclinations, one friction
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].value_index, (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(runs[1].value_index, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(runs[2].value_index, (std::vector<std::size_t>{2, 0}));
  EXPECT_EQ(runs[3].value_index, (std::vector<std::size_t>{0, 1}));
  // The fixed values first, then every axis's (the base's where it is not varied).
  EXPECT_EQ(runs[3].overrides,
            (std::vector<std::string>{"fill.fraction=0.25", "chute.inclination_deg=30.0",
                                      "contacts.0.friction=0.5", "fill.seed=1"}));
}

TEST(Sweep, ScreenRunsTheResolutionFourFraction) {
  std::string body = "mode = \"screen\"\nreplicates = 2\n";
  for (const char* key : {"fill.fraction", "chute.inclination_deg", "contacts.0.friction",
                          "contacts.0.rolling_friction", "contacts.0.restitution"})
    body += std::string("[[axes]]\nkey = \"") + key + "\"\nlow = 0.1\nhigh = 0.2\n";
  const auto spec = sweep::load_sweep(write_sweep("screen.toml", body));
  // Five factors: the 2^(5-1) half fraction, 16 points.
  ASSERT_EQ(sweep::point_count(spec), 16u);
  const auto runs = sweep::expand(spec);
  ASSERT_EQ(runs.size(), 32u);
  for (const auto& r : runs)
    for (std::size_t a = 0; a < 5; ++a) {
      EXPECT_EQ(r.value_index[a], spec.design[r.point][a] > 0 ? 1u : 0u);
      EXPECT_EQ(r.overrides[a], spec.axes[a].key + "=" + (r.value_index[a] ? "0.2" : "0.1"));
    }
}

TEST(Sweep, ScreensAndOneAtATimeRefuseWhatTheyCannotRun) {
  fails("mode = \"screen\"\n[[axes]]\nkey = \"a\"\nvalues = [1, 2]\n", "low and high");
  fails("mode = \"screen\"\n[[axes]]\nkey = \"a\"\nlow = 1\nhigh = 1\n", "must differ");
  fails("[[axes]]\nkey = \"a\"\nlow = 1\nhigh = 2\n", "for mode = \"screen\"");
  fails("mode = \"one_at_a_time\"\n[[axes]]\nkey = \"chute.roughness\"\nvalues = [1]\n",
        "does not give chute.roughness");
  fails("mode = \"orthogonal\"\n[[axes]]\nkey = \"a\"\nvalues = [1]\n", "one_at_a_time");
  fails("set = [\"fill.fraction\"]\n[[axes]]\nkey = \"a\"\nvalues = [1]\n", "key=value");
}

TEST(Sweep, CsvFieldsAreQuotedWhenNeeded) {
  EXPECT_EQ(sweep::csv_field("plain"), "plain");
  EXPECT_EQ(sweep::csv_field("a, b"), "\"a, b\"");
  EXPECT_EQ(sweep::csv_field("say \"x\""), "\"say \"\"x\"\"\"");
}

TEST(Sweep, JsonWritesNoNumberAsNullAndKeepsStrings) {
  // summary.json and sweep.json: a NaN or an infinity is null (not the string "NaN", which a
  // reader would take for text); strings that spell them, or hold quotes, stay as they are.
  const toml::table t{{"phi", std::nan("")},
                      {"up", HUGE_VAL},
                      {"down", -HUGE_VAL},
                      {"label", "NaN"},
                      {"note", "say \"Infinity\" -Infinity"},
                      {"list", toml::array{1.5, std::nan(""), 2.0}}};
  const std::string json = run::to_json(t);
  EXPECT_NE(json.find("\"phi\" : null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"up\" : null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"down\" : null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"label\" : \"NaN\""), std::string::npos) << json;
  EXPECT_NE(json.find(R"("note" : "say \"Infinity\" -Infinity")"), std::string::npos) << json;
  // In the list too, between its numbers: four nulls in all.
  const std::size_t list = json.find("1.5,");
  ASSERT_NE(list, std::string::npos) << json;
  EXPECT_LT(json.find("null", list), json.find("2.0", list)) << json;
  std::size_t nulls = 0;
  for (std::size_t at = json.find("null"); at != std::string::npos; at = json.find("null", at + 1))
    ++nulls;
  EXPECT_EQ(nulls, 4u) << json;
}
