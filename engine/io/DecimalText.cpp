#include "acausim/engine/io/DecimalText.h"

#include <charconv>
#include <cstdint>
#include <cstring>

namespace acausim {

namespace {

using Wide = unsigned __int128;

constexpr std::uint64_t kPowersOfTen[20] = {
    1ULL, 10ULL, 100ULL, 1000ULL, 10000ULL, 100000ULL, 1000000ULL, 10000000ULL,
    100000000ULL, 1000000000ULL, 10000000000ULL, 100000000000ULL, 1000000000000ULL,
    10000000000000ULL, 100000000000000ULL, 1000000000000000ULL, 10000000000000000ULL,
    100000000000000000ULL, 1000000000000000000ULL, 10000000000000000000ULL};
constexpr std::uint64_t kLowestFifteenDigits = 100000000000000ULL;  // 10^14
constexpr std::uint64_t kBeyondFifteenDigits = 1000000000000000ULL; // 10^15

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

char* fallback(char* out, double value) {
  return std::to_chars(out, out + kGeneral15Capacity, value, std::chars_format::general, 15).ptr;
}

// 10^0 ... 10^38, the powers of ten below 2^128.
struct PowersOfTenWide {
  Wide value[39];
  constexpr PowersOfTenWide() : value() {
    value[0] = 1;
    for (int i = 1; i < 39; ++i) value[i] = value[i - 1] * 10;
  }
};
constexpr PowersOfTenWide kPowersOfTenWide;

// round(m 10^s / 2^k) with ties to even, exactly: m 10^s has up to 53 + 127 bits, so it is
// formed in three 64-bit limbs, and the shift reads the half bit and whether anything
// below it is set (the "sticky" bits).
std::uint64_t shiftedRounded(std::uint64_t mantissa, int decimalScale, int shift) {
  const Wide power = kPowersOfTenWide.value[decimalScale];
  const Wide low = static_cast<Wide>(mantissa) * static_cast<std::uint64_t>(power);
  const Wide high = static_cast<Wide>(mantissa) * static_cast<std::uint64_t>(power >> 64);
  const Wide middle = (low >> 64) + static_cast<std::uint64_t>(high);
  const std::uint64_t limb0 = static_cast<std::uint64_t>(low);
  const Wide upper = ((high >> 64) << 64) + middle;  // the product's bits 64 and up
  Wide quotient;
  bool half, sticky;
  if (shift >= 64) {
    const int j = shift - 64;
    quotient = j == 0 ? upper : upper >> j;
    if (j == 0) {
      half = (limb0 >> 63) != 0;
      sticky = (limb0 << 1) != 0;
    } else {
      half = ((upper >> (j - 1)) & 1) != 0;
      sticky = (upper & ((static_cast<Wide>(1) << (j - 1)) - 1)) != 0 || limb0 != 0;
    }
  } else {  // 1 <= shift < 64: the product is below 2^(64 + shift) < 2^128 (the quotient has 16 digits at most)
    const Wide product = (upper << 64) | limb0;
    quotient = product >> shift;
    half = ((limb0 >> (shift - 1)) & 1) != 0;
    sticky = (limb0 & ((1ULL << (shift - 1)) - 1)) != 0;
  }
  if (half && (sticky || (quotient & 1) != 0)) ++quotient;
  return static_cast<std::uint64_t>(quotient);
}

// round(m 2^e 10^s) with ties to even, exactly, or false when the operands are out of the
// range handled here (the caller then falls back).
bool scaledRounded(std::uint64_t mantissa, int binaryExponent, int decimalScale, std::uint64_t& rounded) {
  if (decimalScale >= 0) {
    // |v| < 10^15 < 2^52 here, so e < 0: a shift of m 10^s by -e.
    if (decimalScale > 38 || binaryExponent >= 0 || -binaryExponent >= 180) return false;
    rounded = shiftedRounded(mantissa, decimalScale, -binaryExponent);
    return rounded <= kBeyondFifteenDigits * 10;
  }
  // |v| >= 10^15: m 2^e (or m / 2^-e) over 10^-s, a 128-bit division.
  if (decimalScale < -19) return false;
  Wide numerator = mantissa, denominator = kPowersOfTen[-decimalScale];
  if (binaryExponent >= 0) {
    if (binaryExponent > 70) return false;  // m 2^e would not fit in 128 bits
    numerator <<= binaryExponent;
  } else {
    denominator <<= -binaryExponent;  // -e <= 3 for |v| >= 10^15
  }
  Wide quotient = numerator / denominator;
  const Wide remainder = numerator - quotient * denominator;
  const Wide twice = remainder << 1;
  if (twice > denominator || (twice == denominator && (quotient & 1) != 0)) ++quotient;
  if (quotient > kBeyondFifteenDigits * 10) return false;
  rounded = static_cast<std::uint64_t>(quotient);
  return true;
}

}  // namespace

char* writeGeneral15(char* out, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  const int biasedExponent = static_cast<int>((bits >> 52) & 0x7ff);
  if ((bits << 1) == 0) {  // zero ("0", "-0"): a fifth of a chain's CSV numbers
    char* p = out;
    if ((bits >> 63) != 0) *p++ = '-';
    *p++ = '0';
    return p;
  }
  if (biasedExponent == 0 || biasedExponent == 0x7ff) return fallback(out, value);  // subnormal, inf, NaN
  const std::uint64_t mantissa = (bits & ((1ULL << 52) - 1)) | (1ULL << 52);
  const int binaryExponent = biasedExponent - 1075;  // |value| = mantissa 2^binaryExponent
  // |value| is in [2^b, 2^(b+1)) with b = binaryExponent + 52, so floor(log10 |value|) is
  // floor(b log10 2) or one more (b 315653 / 2^20 floors to floor(b log10 2) for |b| < 1650).
  int decimalExponent = ((binaryExponent + 52) * 315653) >> 20;
  if (decimalExponent < -24 || decimalExponent > 29) return fallback(out, value);
  std::uint64_t digits = 0;
  if (!scaledRounded(mantissa, binaryExponent, 14 - decimalExponent, digits)) return fallback(out, value);
  if (digits >= kBeyondFifteenDigits) {  // the estimate was one too low (or rounding carried)
    ++decimalExponent;
    if (!scaledRounded(mantissa, binaryExponent, 14 - decimalExponent, digits)) return fallback(out, value);
    if (digits >= kBeyondFifteenDigits) return fallback(out, value);  // cannot happen; kept safe
  }
  if (digits < kLowestFifteenDigits) return fallback(out, value);  // cannot happen; kept safe

  // The 15 digits, most significant first (then zeros: the copies below move 16 bytes at a
  // time, a fixed size the compiler does in two moves, rather than call memcpy for a
  // length known only at run time; `out` has room for them, kGeneral15Capacity).
  char text[32] = {};
  {
    // Two halves below 2^32, whose divisions by constants are cheaper 32-bit ones.
    std::uint32_t high = static_cast<std::uint32_t>(digits / 100000000);  // 7 digits
    std::uint32_t low = static_cast<std::uint32_t>(digits % 100000000);   // 8 digits
    for (int i = 14; i >= 7; i -= 2) {
      std::memcpy(text + i - 1, kDigitPairs + 2 * (low % 100), 2);
      low /= 100;
    }
    for (int i = 5; i >= 0; i -= 2) {
      std::memcpy(text + i, kDigitPairs + 2 * (high % 100), 2);
      high /= 100;
    }
    text[0] = static_cast<char>('0' + high);
  }
  int count = 15;
  while (count > 1 && text[count - 1] == '0') --count;

  char* p = out;
  if ((bits >> 63) != 0) *p++ = '-';
  if (decimalExponent >= -4 && decimalExponent < 15) {  // %g's fixed notation
    if (decimalExponent >= 0) {
      const int integerDigits = decimalExponent + 1;
      std::memcpy(p, text, 16);
      p += integerDigits;
      if (count > integerDigits) {
        *p++ = '.';
        std::memcpy(p, text + integerDigits, 16);
        p += count - integerDigits;
      }
    } else {
      *p++ = '0';
      *p++ = '.';
      for (int i = 0; i < -decimalExponent - 1; ++i) *p++ = '0';
      std::memcpy(p, text, 16);
      p += count;
    }
    return p;
  }
  // %g's exponent notation: d.ddde+XX (at least two exponent digits).
  *p++ = text[0];
  if (count > 1) {
    *p++ = '.';
    std::memcpy(p, text + 1, 16);
    p += count - 1;
  }
  *p++ = 'e';
  int exponent = decimalExponent;
  if (exponent < 0) {
    *p++ = '-';
    exponent = -exponent;
  } else {
    *p++ = '+';
  }
  if (exponent >= 100) {
    *p++ = static_cast<char>('0' + exponent / 100);
    exponent %= 100;
  }
  std::memcpy(p, kDigitPairs + 2 * exponent, 2);
  return p + 2;
}

}  // namespace acausim
