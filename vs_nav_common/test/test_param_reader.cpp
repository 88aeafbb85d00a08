// vs_nav_common::ParamReader against a real parameter server (param_reader.test): the same
// type rules for every node, defaults kept on absence and on error, every error collected
// with its parameter's name, ranges.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "vs_nav_common/ros/param_reader.h"

using vs_nav_common::ParamReader;
using vs_nav_common::Range;

TEST(ParamReader, ReadsEachTypeAndKeepsDefaultsWhenAbsent) {
  ParamReader r(ros::NodeHandle("~"));
  double d = 0;
  r.read("number", d);
  EXPECT_EQ(d, 1.5);
  r.read("number_as_int", d);  // an int is a number
  EXPECT_EQ(d, 3.0);
  int i = 0;
  r.read("integer", i);
  EXPECT_EQ(i, 7);
  r.read("integer_as_double", i);  // 4.0 is an integer
  EXPECT_EQ(i, 4);
  bool b = false;
  r.read("flag", b);
  EXPECT_TRUE(b);
  std::string s = "x";
  r.read("name", s);
  EXPECT_EQ(s, "camera");
  std::vector<double> v;
  r.read("list", v, 3);
  EXPECT_EQ(v, (std::vector<double>{1, 2.5, 3}));
  r.read("empty_list", v);  // [] = unset
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(r.num("group/inner", 0.0), 2.0);
  // absent: the default stays, no error
  d = 9;
  r.read("missing", d);
  EXPECT_EQ(d, 9);
  EXPECT_EQ(r.integer("missing_too", 5), 5);
  EXPECT_EQ(r.text("missing_name", "base_link"), "base_link");
  EXPECT_EQ(r.errors(), "");
}

TEST(ParamReader, CollectsEveryErrorByNameAndKeepsTheDefaults) {
  ParamReader r(ros::NodeHandle("~"));
  int i = 2;
  r.read("not_integer", i);
  EXPECT_EQ(i, 2);
  double d = 1;
  r.read("not_number", d);
  EXPECT_EQ(d, 1);
  bool b = false;
  r.read("flag_as_int", b);  // 1 is not a flag
  EXPECT_FALSE(b);
  std::vector<double> v{9};
  r.read("short_list", v, 3);
  EXPECT_EQ(v, std::vector<double>{9});
  r.read("bad_list", v);
  EXPECT_EQ(r.num("too_big", 1.0, Range::between(0, 10)), 1.0);
  EXPECT_EQ(r.integer("integer", 1, Range::atLeast(8)), 1);
  r.error("~mode must be a or b");
  const std::string e = r.errors();
  for (const char* expected : {"~not_integer must be an integer", "~not_number must be a finite number",
                               "~flag_as_int must be true or false", "~short_list must be a list of 3 numbers",
                               "~bad_list[1] must be a finite number", "~too_big must be in [0, 10] (got 12)",
                               "~integer must be >= 8 (got 7)", "~mode must be a or b"})
    EXPECT_NE(e.find(expected), std::string::npos) << expected << " not in: " << e;
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_param_reader");
  return RUN_ALL_TESTS();
}
