#include "common/yaml_keys.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/errors.h"

namespace plcbc {
namespace {

std::string duplicate_error(const std::string& yaml) {
  try {
    reject_duplicate_keys(YAML::Load(yaml), "f.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlKeys, ARepeatedKeyIsNamedWithItsLines) {
  EXPECT_EQ(duplicate_error("a: 1\nb: 2\na: 3\n"), "f.yaml: duplicate key 'a' (lines 1 and 3)");
  EXPECT_EQ(duplicate_error("s:\n  x: 1\n  x: 2\n"), "f.yaml: duplicate key 's.x' (lines 2 and 3)");
  EXPECT_EQ(duplicate_error("s: {k: 1, k: 1}\n"), "f.yaml: duplicate key 's.k' (lines 1 and 1)");
  EXPECT_EQ(duplicate_error("l: [{a: 1}, {a: 2, a: 3}]\n"),
            "f.yaml: duplicate key 'l[1].a' (lines 1 and 1)");
}

TEST(YamlKeys, DistinctKeysPass) { EXPECT_EQ(duplicate_error("a: 1\nb: {a: 2}\nc: [1, 1]\n"), ""); }

TEST(YamlKeys, FirstDifferenceNamesTheField) {
  const auto d = first_difference("t: {x: 1, y: 2}\nz: [1, 2]\n", "t: {x: 1, y: 3}\nz: [1, 2]\n");
  EXPECT_EQ(d.field, "t.y");
  EXPECT_EQ(d.first, "2");
  EXPECT_EQ(d.second, "3");
  EXPECT_FALSE(first_difference("a: 1\nb: [1, 2]\n", "b: [1, 2]\na: 1\n").any());
  const auto missing = first_difference("a: 1\n", "a: 1\nb: 2\n");
  EXPECT_EQ(missing.field, "b");
  EXPECT_EQ(missing.first, "(absent)");
  EXPECT_EQ(first_difference("z: [1, 2]\n", "z: [1, 3]\n").field, "z");
}

}  // namespace
}  // namespace plcbc
