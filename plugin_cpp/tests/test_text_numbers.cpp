// The text readers' number parser (text_numbers.h): strtod's grammar, correctly rounded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "text_numbers.h"

static bool doubles(const std::string& s, std::vector<double>& v, std::size_t* bad = nullptr) {
  return mf::parse_doubles(s.data(), s.size(), v, bad);
}

TEST(TextNumbers, TheGrammarOfStrtod) {
  std::vector<double> v;
  ASSERT_TRUE(doubles(" 1\t2.5 +3 -4e-3\r\n.5 5. nan INF -Infinity ", v));
  ASSERT_EQ(v.size(), 9u);
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[2], 3);
  EXPECT_EQ(v[3], -4e-3);
  EXPECT_EQ(v[4], 0.5);
  EXPECT_EQ(v[5], 5);
  EXPECT_TRUE(std::isnan(v[6]));
  EXPECT_EQ(v[7], std::numeric_limits<double>::infinity());
  EXPECT_EQ(v[8], -std::numeric_limits<double>::infinity());
  ASSERT_TRUE(doubles("", v));
  EXPECT_TRUE(v.empty());
  ASSERT_TRUE(doubles(" \n ", v));
  EXPECT_TRUE(v.empty());
}

TEST(TextNumbers, CorrectlyRoundedAndOutOfRange) {
  std::vector<double> v;
  // 17 significant digits round-trip; the halfway case rounds to even.
  ASSERT_TRUE(doubles("0.10000000000000001 9007199254740993 1e400 -1e400 1e-400 -1e-400 4.9e-324", v));
  EXPECT_EQ(v[0], 0.1);
  EXPECT_EQ(v[1], 9007199254740992.0);
  EXPECT_EQ(v[2], std::numeric_limits<double>::infinity());
  EXPECT_EQ(v[3], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(v[4], 0);
  EXPECT_TRUE(v[5] == 0 && std::signbit(v[5]));
  EXPECT_EQ(v[6], std::numeric_limits<double>::denorm_min());
}

TEST(TextNumbers, NotANumberNamesTheToken) {
  std::vector<double> v;
  for (const char* s : {"0x10", "1,5", "1e", "+-1", "1.5.3", "abc", "--1", "+"}) {
    std::size_t bad = 99;
    EXPECT_FALSE(doubles(std::string("1 2 ") + s + " 3", v, &bad)) << s;
    EXPECT_EQ(bad, 4u) << s;
  }
}

TEST(TextNumbers, Integers) {
  std::vector<std::int64_t> v;
  const std::string s = "1 -2 +3 4294967298";
  ASSERT_TRUE(mf::parse_int64s(s.data(), s.size(), v));
  EXPECT_EQ(v, (std::vector<std::int64_t>{1, -2, 3, 4294967298LL}));
  for (const char* t : {"1.5", "99999999999999999999", "1e3", "x"})
    EXPECT_FALSE(mf::parse_int64s(t, std::strlen(t), v)) << t;
}
