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

// round(m 2^e 10^s) with ties to even, exactly, or false when an operand would not fit in
// 128 bits (the caller then falls back).
bool scaledRounded(std::uint64_t mantissa, int binaryExponent, int decimalScale, std::uint64_t& rounded) {
  if (decimalScale > 19 || decimalScale < -19) return false;
  Wide numerator = mantissa, denominator = 1;
  if (decimalScale >= 0) {
    numerator *= kPowersOfTen[decimalScale];  // < 2^53 * 2^64
  } else {
    denominator = kPowersOfTen[-decimalScale];
  }
  if (binaryExponent >= 0) {
    if (binaryExponent > 70) return false;  // m 2^e would not fit in 128 bits
    numerator <<= binaryExponent;
  } else {
    if (-binaryExponent > 100) return false;  // twice the remainder must fit in 128 bits
    denominator <<= -binaryExponent;
  }
  Wide quotient, remainder;
  if (decimalScale >= 0) {  // the denominator is a power of two: a shift
    const int shift = binaryExponent < 0 ? -binaryExponent : 0;
    quotient = numerator >> shift;
    remainder = numerator - (quotient << shift);
  } else {
    quotient = numerator / denominator;
    remainder = numerator - quotient * denominator;
  }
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
  if (biasedExponent == 0 || biasedExponent == 0x7ff) return fallback(out, value);  // 0, subnormal, inf, NaN
  const std::uint64_t mantissa = (bits & ((1ULL << 52) - 1)) | (1ULL << 52);
  const int binaryExponent = biasedExponent - 1075;  // |value| = mantissa 2^binaryExponent
  // |value| is in [2^b, 2^(b+1)) with b = binaryExponent + 52, so floor(log10 |value|) is
  // floor(b log10 2) or one more (b 315653 / 2^20 floors to floor(b log10 2) for |b| < 1650).
  int decimalExponent = ((binaryExponent + 52) * 315653) >> 20;
  if (decimalExponent < -5 || decimalExponent > 29) return fallback(out, value);
  std::uint64_t digits = 0;
  if (!scaledRounded(mantissa, binaryExponent, 14 - decimalExponent, digits)) return fallback(out, value);
  if (digits >= kBeyondFifteenDigits) {  // the estimate was one too low (or rounding carried)
    ++decimalExponent;
    if (!scaledRounded(mantissa, binaryExponent, 14 - decimalExponent, digits)) return fallback(out, value);
    if (digits >= kBeyondFifteenDigits) return fallback(out, value);  // cannot happen; kept safe
  }
  if (digits < kLowestFifteenDigits) return fallback(out, value);  // cannot happen; kept safe

  // The 15 digits, most significant first.
  char text[16];
  {
    const std::uint64_t high = digits / 100000000;  // 7 digits
    std::uint64_t low = digits % 100000000;          // 8 digits
    for (int i = 14; i >= 7; i -= 2) {
      std::memcpy(text + i - 1, kDigitPairs + 2 * (low % 100), 2);
      low /= 100;
    }
    std::uint64_t rest = high;
    for (int i = 5; i >= 0; i -= 2) {
      std::memcpy(text + i, kDigitPairs + 2 * (rest % 100), 2);
      rest /= 100;
    }
    text[0] = static_cast<char>('0' + rest);
  }
  int count = 15;
  while (count > 1 && text[count - 1] == '0') --count;

  char* p = out;
  if ((bits >> 63) != 0) *p++ = '-';
  if (decimalExponent >= -4 && decimalExponent < 15) {  // %g's fixed notation
    if (decimalExponent >= 0) {
      const int integerDigits = decimalExponent + 1;
      std::memcpy(p, text, static_cast<std::size_t>(integerDigits));
      p += integerDigits;
      if (count > integerDigits) {
        *p++ = '.';
        std::memcpy(p, text + integerDigits, static_cast<std::size_t>(count - integerDigits));
        p += count - integerDigits;
      }
    } else {
      *p++ = '0';
      *p++ = '.';
      for (int i = 0; i < -decimalExponent - 1; ++i) *p++ = '0';
      std::memcpy(p, text, static_cast<std::size_t>(count));
      p += count;
    }
    return p;
  }
  // %g's exponent notation: d.ddde+XX (at least two exponent digits).
  *p++ = text[0];
  if (count > 1) {
    *p++ = '.';
    std::memcpy(p, text + 1, static_cast<std::size_t>(count - 1));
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
