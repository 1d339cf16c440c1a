// core/text.hpp: numbers at a precision, case, trimming and comma-separated lists.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

using namespace gyronoise;

namespace {

/// printf's own text, the reference every output file was written with before.
std::string printf_reference(const char* format, double v) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

TEST(Text, NumbersAtAPrecisionAreExactlyPrintfs) {
  // The outputs keep their bytes only if each call prints what its printf format did.
  const std::vector<double> values{0.0,     -0.0,   1.0,    -2.5,   0.1,     1.0 / 3.0, 123456789.0, 1e-300,
                                   6.02e23, 1e300,  -1e-5,  99999.5, 0.000123456,
                                   std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()};
  for (const double v : values) {
    SCOPED_TRACE(v);
    for (const int p : {1, 2, 3, 4, 5, 6, 8, 10, 17}) {
      char g[16], plus[16];
      std::snprintf(g, sizeof g, "%%.%dg", p);
      std::snprintf(plus, sizeof plus, "%%+.%dg", p);
      EXPECT_EQ(text::number(v, p), printf_reference(g, v));
      EXPECT_EQ(text::number(v, p, text::Sign::always), printf_reference(plus, v));
    }
    for (const int d : {0, 1, 3}) {
      char f[16], plus_f[16], e[16];
      std::snprintf(f, sizeof f, "%%.%df", d);
      std::snprintf(plus_f, sizeof plus_f, "%%+.%df", d);
      std::snprintf(e, sizeof e, "%%.%de", d + 3);
      EXPECT_EQ(text::fixed(v, d), printf_reference(f, v));
      EXPECT_EQ(text::fixed(v, d, text::Sign::always), printf_reference(plus_f, v));
      EXPECT_EQ(text::scientific(v, d + 3), printf_reference(e, v));
    }
  }
  // The widest fixed text (1e300 with decimals) is not cut.
  EXPECT_EQ(text::fixed(1e300, 3).size(), printf_reference("%.3f", 1e300).size());
  EXPECT_GT(text::fixed(1e300, 3).size(), 300u);
}

TEST(Text, ShortestNumberReadsBack) {
  for (const double v : {0.5, 1e-12, 1e300, 0.1 + 0.2, -7.0}) EXPECT_EQ(std::stod(text::number(v)), v);
  EXPECT_EQ(text::number(0.5), "0.5");
  EXPECT_EQ(text::number(1e-12), "1e-12");
}

TEST(Text, CaseAndTrimTouchAsciiOnly) {
  EXPECT_EQ(text::lower("OADev Deg/H"), "oadev deg/h");
  EXPECT_EQ(text::upper("oadev"), "OADEV");
  EXPECT_EQ(text::lower("\xC2\xB5S"), "\xC2\xB5s");  // the UTF-8 bytes of µ unchanged
  EXPECT_EQ(text::trim(" \t a b \t"), "a b");
  EXPECT_EQ(text::trim(" \t "), "");
  EXPECT_EQ(text::trim("x"), "x");
}

TEST(Text, CommaListTrimsItsItems) {
  struct Case {
    std::string list;
    std::vector<std::string> items;
  };
  const std::vector<Case> cases{{"N", {"N"}},
                                {"N,B,K", {"N", "B", "K"}},
                                {" N , B\t,K ", {"N", "B", "K"}},
                                {"adev,oadev", {"adev", "oadev"}}};
  for (const auto& c : cases) EXPECT_EQ(text::comma_list(c.list, {.key = "terms"}), c.items) << c.list;
}

TEST(Text, CommaListRefusesEmptyItems) {
  // The one rule: no empty item anywhere, named with the option and the whole list.
  for (const std::string list : {"", " ", "N,,B", "N,", ",N", "N, ,B", " , "}) {
    SCOPED_TRACE("list '" + list + "'");
    try {
      text::comma_list(list, {.key = "--terms"}, "Q, N, B, K, R");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.context().key, "--terms");
      EXPECT_EQ(e.context().value, list);
      EXPECT_NE(e.rule().find("empty"), std::string::npos) << e.rule();
      EXPECT_NE(e.rule().find("Q, N, B, K, R"), std::string::npos) << e.rule();
    }
  }
}
