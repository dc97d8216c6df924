#pragma once
// Decimal text of doubles for the result files.
//
// writeGeneral15 writes exactly the characters printf's "%.15g" writes (the CSV format the
// files have always had: 15 significant digits, trailing zeros dropped, exponent from 1e-5
// down and from 1e15 up), about twice as fast as std::to_chars with a precision (25 against
// 55 ns a number), which was a quarter of a short run's instructions (the 2-link chain's 11,000).
//
// How: for 1e-24 <= |v| < 1e30 (nearly every value a simulation writes) the 15 digits are
// computed exactly in integer arithmetic. v = m 2^e, and with E = floor(log10 |v|) the
// integer q = round(v 10^(14-E)) is m 10^(14-E) / 2^-e (a product of up to 180 bits in
// three 64-bit limbs, shifted) or m 2^e / 10^(E-14) (a 128-bit division), rounded to
// nearest with ties to even as printf does in the default rounding mode; zero is written
// directly, and every other value (subnormal, tiny, huge, infinite, NaN) is left to
// std::to_chars, which gives printf's text too.

namespace acausim {

/// Room writeGeneral15 may use at `out`.
inline constexpr int kGeneral15Capacity = 32;

/// Writes `value` as printf("%.15g") does at `out` (room for kGeneral15Capacity characters,
/// no terminating NUL) and returns the end of what it wrote.
char* writeGeneral15(char* out, double value);

}  // namespace acausim
