#include "common/config.h"

#include <gtest/gtest.h>

namespace occ {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigReader, ReadsTypedValuesWithDefaults) {
  const auto c = ConfigReader::FromString("a: 1.5\nb: 3\nc: true\nd: text\ne: [1, 2]\n", "t.yaml");
  EXPECT_DOUBLE_EQ(c.GetDouble("a"), 1.5);
  EXPECT_EQ(c.GetInt("b", 0, 10), 3);
  EXPECT_TRUE(c.GetBool("c"));
  EXPECT_EQ(c.GetString("d"), "text");
  EXPECT_EQ(c.GetDoubles("e", 2), (std::vector<double>{1.0, 2.0}));
  EXPECT_DOUBLE_EQ(c.GetDouble("missing", 7.0), 7.0);
  EXPECT_NO_THROW(c.Finish());
}

TEST(ConfigReader, UnknownKeyNamesFileKeyAndValue) {
  const auto c = ConfigReader::FromString("a: 1\nwheel_radious_m: 0.03\n", "robot.yaml");
  c.GetDouble("a");
  EXPECT_EQ(ErrorOf([&] { c.Finish(); }),
            "robot.yaml: wheel_radious_m: unknown key (value '0.03')");
}

TEST(ConfigReader, IgnoredSectionPassesFinishButAnUnknownSiblingDoesNot) {
  const auto c = ConfigReader::FromString("fit: {x: 1}\nfitt: 2\n", "cal.yaml");
  c.Ignore("fit");
  EXPECT_EQ(ErrorOf([&] { c.Finish(); }), "cal.yaml: fitt: unknown key (value '2')");
}

TEST(ConfigReader, NestedKeysCarryTheirPath) {
  const auto c = ConfigReader::FromString("motor:\n  r: -2\n", "m.yaml");
  const auto m = c.Child("motor");
  EXPECT_EQ(ErrorOf([&] { m.GetDouble("r", Range::Positive()); }),
            "m.yaml: motor.r: value -2 is out of range (must be > 0)");
}

TEST(ConfigReader, MissingKeyWrongTypeAndNonFiniteAreRejected) {
  const auto c = ConfigReader::FromString("s: abc\nn: .nan\nl: [1, x]\n", "f.yaml");
  EXPECT_EQ(ErrorOf([&] { c.GetDouble("absent"); }), "f.yaml: absent: missing required key");
  EXPECT_EQ(ErrorOf([&] { c.GetDouble("s"); }), "f.yaml: s: value 'abc' is not a number");
  EXPECT_EQ(ErrorOf([&] { c.GetDouble("n"); }), "f.yaml: n: value '.nan' is not finite");
  EXPECT_EQ(ErrorOf([&] { c.GetDoubles("l", 2); }), "f.yaml: l[1]: value 'x' is not a number");
  EXPECT_EQ(ErrorOf([&] { c.GetDoubles("l", 3); }), "f.yaml: l: has 2 entries, expected 3");
}

TEST(ConfigReader, EnumListsTheAllowedValues) {
  const auto c = ConfigReader::FromString("mode: fast\n", "f.yaml");
  EXPECT_EQ(ErrorOf([&] {
              c.GetEnum("mode", {"exact", "thesis-time"}, "exact");
            }),
            "f.yaml: mode: value 'fast' is not one of: exact, thesis-time");
}

TEST(ConfigReader, SyntaxErrorsAndMissingFilesNameTheFile) {
  EXPECT_EQ(ErrorOf([] { ConfigReader::FromFile("/nonexistent/robot.yaml"); }),
            "/nonexistent/robot.yaml: cannot open file");
  EXPECT_NE(ErrorOf([] { ConfigReader::FromString("a: [1,\n", "bad.yaml"); }).find("bad.yaml"),
            std::string::npos);
}

}  // namespace
}  // namespace occ
