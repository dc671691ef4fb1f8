// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/json_reader.h"

#include <gtest/gtest.h>

namespace phenoarm::core {
namespace {

using nlohmann::json;

TEST(JsonReader, KeepsTheFirstProblemOnly) {
  JsonReader in("f.json");
  const json j = {{"a", "text"}, {"b", true}};
  EXPECT_EQ(in.number(j, "top", "a"), 0.0);  // wrong type: default, problem recorded
  EXPECT_EQ(in.string(j, "top", "b"), "");   // second problem: not reported
  ASSERT_FALSE(in.ok());
  EXPECT_EQ(in.error().message, "f.json: top.a: expected a number, found string");
}

TEST(JsonReader, AbsentOptionalFieldsAreDefaultsNotProblems) {
  JsonReader in("f.json");
  const json j = {{"n", nullptr}};
  EXPECT_EQ(in.integer(j, "", "n"), std::nullopt);  // null reads as absent
  EXPECT_EQ(in.string(j, "", "missing"), "");
  EXPECT_EQ(in.pose(j, "", "missing").matrix(), Pose::Identity().matrix());
  EXPECT_TRUE(in.ok());
  in.string(j, "", "missing", true);
  ASSERT_FALSE(in.ok());
  EXPECT_EQ(in.error().message, "f.json: missing: missing");
}

TEST(JsonReader, IntegersMustBeWholeAndInRange) {
  const json j = {{"a", 3.0}, {"b", 3.5}, {"c", 1e12}, {"d", -7}};
  JsonReader in("f");
  EXPECT_EQ(in.integer(j, "", "a"), 3);  // 3.0 is a whole number
  EXPECT_EQ(in.integer(j, "", "d"), -7);
  EXPECT_TRUE(in.ok());
  JsonReader half("f");
  half.integer(j, "", "b");
  EXPECT_FALSE(half.ok());
  JsonReader big("f");
  big.integer(j, "", "c");  // 1e12 > INT_MAX
  EXPECT_FALSE(big.ok());
}

TEST(JsonReader, UnknownKeysSkipsKnownOnes) {
  const json j = {{"a", 1}, {"b", 2}, {"c", {{"d", 3}}}};
  EXPECT_EQ(JsonReader::unknownKeys(j, {"a", "b"}), json({{"c", {{"d", 3}}}}));
  EXPECT_EQ(JsonReader::at(JsonReader::join("views", "x"), 2), "views.x[2]");
}

}  // namespace
}  // namespace phenoarm::core
