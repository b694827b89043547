// Settings listed once through visit(): TOML loading with named errors, JSON echo, HDF5 attributes.
#include "core/settings.hpp"

#include <gtest/gtest.h>

#include "core/trial_file.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::core {
namespace {

enum class Law { seed, friction };
std::string_view to_string(Law law) { return law == Law::seed ? "seed" : "friction"; }
bool parse(std::string_view text, Law& law) {
  if (text == "seed") law = Law::seed;
  else if (text == "friction") law = Law::friction;
  else return false;
  return true;
}

struct ExampleOptions {
  int elements = 64;
  double tolerance = 1e-10;
  bool recoil = false;
  std::string name = "default";
  std::vector<double> positions = {0.3, 0.5};
  Law law = Law::seed;

  template <class V>
  void visit(V& v) {
    v("elements", elements, "Gauss-Legendre nodes");
    v("tolerance", tolerance, "relative tolerance");
    v("recoil", recoil, "solve lateral and yaw recoil");
    v("name", name, "a label");
    v("positions", positions, "SVL fractions");
    v("law", law, "force law");
  }
};

TEST(Settings, LoadsDeclaredFieldsAndKeepsDefaults) {
  const auto table = parse_toml("elements = 32\nrecoil = true\nlaw = \"friction\"\n"
                                "positions = [0.1, 0.9, 1.1]\n", "a.toml");
  ExampleOptions options;
  load_settings(table, "a.toml", "", options);
  EXPECT_EQ(options.elements, 32);
  EXPECT_TRUE(options.recoil);
  EXPECT_EQ(options.law, Law::friction);
  EXPECT_EQ(options.positions.size(), 3u);
  EXPECT_DOUBLE_EQ(options.tolerance, 1e-10);  // default kept
}

TEST(Settings, NamesAnUnknownKeyWithItsLine) {
  const auto table = parse_toml("elements = 32\n\nelemnts = 3\n", "b.toml");
  ExampleOptions options;
  try {
    load_settings(table, "b.toml", "propulsion", options);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "b.toml");
    EXPECT_NE(error.field().find("propulsion.elemnts"), std::string::npos);
    EXPECT_NE(error.field().find("line 3"), std::string::npos);
  }
}

TEST(Settings, NamesAWrongTypeAndAnUnknownChoice) {
  ExampleOptions options;
  EXPECT_THROW(load_settings(parse_toml("elements = \"many\"", "c.toml"), "c.toml", "", options),
               InputError);
  try {
    load_settings(parse_toml("law = \"magic\"", "d.toml"), "d.toml", "", options);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.value(), "magic");
  }
}

TEST(Settings, SyntaxErrorNamesFileAndLine) {
  try {
    parse_toml("a = 1\nb = [1, 2\n", "broken.toml");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "broken.toml");
    EXPECT_NE(error.field().find("line"), std::string::npos);
  }
}

TEST(Settings, JsonAndHdf5EchoListEveryField) {
  ExampleOptions options;
  const auto json = settings_to_json(options);
  EXPECT_EQ(json.size(), 6u);
  EXPECT_EQ(json["law"], "seed");
  EXPECT_EQ(json["elements"], 64);

  testing::TempDir dir;
  {
    TrialOutput output(dir / "s.h5", false);
    write_settings(output.file(), "/model/rft/settings", options);
    output.commit();
  }
  const Hdf5File file = open_trial(dir / "s.h5");
  EXPECT_DOUBLE_EQ(*file.read_double_attribute("/model/rft/settings", "elements"), 64.0);
  EXPECT_EQ(*file.read_string_attribute("/model/rft/settings", "law"), "seed");
  EXPECT_EQ(*file.read_string_attribute("/model/rft/settings", "positions"), "[0.3,0.5]");
}

}  // namespace
}  // namespace scincus::core
