// writeGeneral15 against the C library's printf("%.15g"), the format the CSV files have
// always had: random bit patterns (every magnitude, the fallback included), values spread
// evenly in log10 over the exact range, exact ties at the 16th digit (round half to even),
// neighbours of powers of ten (where the decimal exponent estimate is one too low and
// where rounding carries into a new digit) and the special values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "acausim/engine/io/DecimalText.h"

namespace acausim {
namespace {

std::string printfText(double v) {
  char text[64];
  const int n = std::snprintf(text, sizeof text, "%.15g", v);
  return std::string(text, static_cast<std::size_t>(n));
}

std::string ourText(double v) {
  char text[kGeneral15Capacity];
  return std::string(text, writeGeneral15(text, v));
}

// Counts mismatches and reports the first few (a test of millions of values stays readable).
class Comparison {
 public:
  void check(double v) {
    ++count_;
    const std::string expected = printfText(v), actual = ourText(v);
    if (expected == actual) return;
    if (++mismatches_ <= 5) ADD_FAILURE() << std::hexfloat << v << ": printf '" << expected << "', writeGeneral15 '" << actual << "'";
  }
  long mismatches() const { return mismatches_; }
  long count() const { return count_; }

 private:
  long count_ = 0, mismatches_ = 0;
};

TEST(DecimalText, RandomBitPatternsMatchPrintf) {
  std::mt19937_64 random(20261218);
  Comparison comparison;
  for (int i = 0; i < 400000; ++i) {
    const std::uint64_t bits = random();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    comparison.check(v);
  }
  EXPECT_EQ(comparison.mismatches(), 0) << "of " << comparison.count();
}

TEST(DecimalText, ValuesOverTheExactRangeMatchPrintf) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> decade(-27.0, 32.0);
  Comparison comparison;
  for (int i = 0; i < 400000; ++i) {
    const double v = std::pow(10.0, decade(random));
    comparison.check(i % 2 == 0 ? v : -v);
  }
  EXPECT_EQ(comparison.mismatches(), 0) << "of " << comparison.count();
}

TEST(DecimalText, TiesAtTheSixteenthDigitRoundHalfToEven) {
  // 16-digit integers ending in 5 are exact doubles (< 2^53): exact ties for 15 digits;
  // scaled by powers of two they stay exact ties at other magnitudes.
  std::mt19937_64 random(11);
  Comparison comparison;
  for (int i = 0; i < 50000; ++i) {
    const std::uint64_t integer = (1000000000000000ULL + random() % 8000000000000000ULL) / 10 * 10 + 5;
    const double v = static_cast<double>(integer);
    for (double scaled : {v, v / 1024.0, v / 1048576.0, v * 64.0, std::nextafter(v, 0.0), std::nextafter(v, 1e300)})
      comparison.check(scaled);
  }
  EXPECT_EQ(printfText(1000000000000005.0), "1e+15");  // the tie rounds to even, not up
  EXPECT_EQ(ourText(1000000000000005.0), "1e+15");
  EXPECT_EQ(ourText(1000000000000015.0), "1.00000000000002e+15");
  EXPECT_EQ(comparison.mismatches(), 0) << "of " << comparison.count();
}

TEST(DecimalText, NeighboursOfPowersOfTenMatchPrintf) {
  Comparison comparison;
  for (int e = -12; e <= 35; ++e) {
    const double power = std::pow(10.0, e);
    double below = power, above = power;
    for (int k = 0; k < 4; ++k) {
      comparison.check(below);
      comparison.check(above);
      comparison.check(below * 0.9999999999999995);
      comparison.check(above * 9.999999999999996);
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, 1e300);
    }
  }
  EXPECT_EQ(ourText(999999999999999.5), "1e+15");  // rounding carries into a new digit
  EXPECT_EQ(ourText(0.000099999999999999995), "0.0001");
  EXPECT_EQ(comparison.mismatches(), 0) << "of " << comparison.count();
}

TEST(DecimalText, SpecialValuesAndFormsMatchPrintf) {
  const double values[] = {0.0, -0.0, 1.0, -1.0, 0.1, 0.5, 1.5, 2.5, 1e-5, 1.5e-5, 9.99999999999999e-6, 1e-4,
                           123456789012345.0, 1e15, 1e16, 1e22, 1e29, 1e30, 1e300, 1e-300,
                           std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()};
  for (double v : values) EXPECT_EQ(ourText(v), printfText(v)) << std::hexfloat << v;
  EXPECT_EQ(ourText(-0.663724396563611), "-0.663724396563611");
  EXPECT_EQ(ourText(1e-5), "1e-05");
  EXPECT_EQ(ourText(0.25), "0.25");
  EXPECT_EQ(ourText(100.0), "100");
}

}  // namespace
}  // namespace acausim
