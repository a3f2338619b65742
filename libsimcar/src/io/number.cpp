// Numbers as text: see simcar/io/number.hpp.
#include "simcar/io/number.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace simcar::io {

namespace {

// 10^k, k = 0..22: every one exact in a double
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// "00" to "99"
constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

char* slow(char* first, double v, int digits) {
  return std::to_chars(first, first + 32, v, std::chars_format::general, digits).ptr;
}

// |v| times 10^k, correctly rounded (the power exact): false where |k| > 22
bool scaled(double a, int k, double& y) {
  if (k > 22 || k < -22) return false;
  y = k >= 0 ? a * kPow10[k] : a / kPow10[-k];
  return true;
}

// 10^k, k = 0..8, as integers
constexpr std::uint64_t kPow10i[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};

// n < 10^8 as its 8 decimal digits in ASCII, the most significant in the lowest byte,
// computed in a register: 4 + 4 digits, then 2 + 2 of each half (x 10486 >> 20 is / 100 below
// 10^4), then 1 + 1 (x 103 >> 10 is / 10 below 100). Digits stored one by one and read back a
// character at a time cost more: the whole conversion took 22.8 ns a number before and 14.1
// after in a scratch loop over a report run's channels, 29.8 and 22.6 ns in
// BM_TimeseriesNumber (docs/performance.md).
std::uint64_t eight_digits(std::uint32_t n) {
  const std::uint64_t merged = (n / 10000) | (static_cast<std::uint64_t>(n % 10000) << 32);
  const std::uint64_t top = ((merged * 10486) >> 20) & ((0x7Full << 32) | 0x7Full);
  const std::uint64_t hundreds = ((merged - 100 * top) << 16) | top;
  std::uint64_t tens = ((hundreds * 103) >> 10) & ((0xFull << 48) | (0xFull << 32) | (0xFull << 16) | 0xFull);
  tens += (hundreds - 10 * tens) << 8;
  return tens | 0x3030303030303030ull;
}

constexpr std::uint64_t kZeros = 0x3030303030303030ull;  // "00000000"

// w's lowest byte first at p, on any machine (the compilers fold the byte-order test)
void put8(char* p, std::uint64_t w) {
  const std::uint32_t one = 1;
  unsigned char low;
  std::memcpy(&low, &one, 1);
  if (low != 1) {  // big-endian: reverse the bytes
    w = ((w & 0x00000000FFFFFFFFull) << 32) | (w >> 32);
    w = ((w & 0x0000FFFF0000FFFFull) << 16) | ((w >> 16) & 0x0000FFFF0000FFFFull);
    w = ((w & 0x00FF00FF00FF00FFull) << 8) | ((w >> 8) & 0x00FF00FF00FF00FFull);
  }
  std::memcpy(p, &w, 8);
}

// 1 + the index of w's highest nonzero byte (w != 0)
int bytes_used(std::uint64_t w) {
#if defined(__GNUC__) || defined(__clang__)
  return 8 - __builtin_clzll(w) / 8;
#else
  int n = 8;
  while (((w >> (8 * (n - 1))) & 0xff) == 0) --n;
  return n;
#endif
}

// The digit string d of 16 characters (d0: its first 8, d1: the next 8) from its k-th
// character on, at p: 16 characters written for k < 8, 8 for k >= 8 (what lies past the
// string is NUL)
void put_digits(char* p, std::uint64_t d0, std::uint64_t d1, int k) {
  if (k == 0) {
    put8(p, d0);
    put8(p + 8, d1);
  } else if (k < 8) {
    put8(p, (d0 >> (8 * k)) | (d1 << (64 - 8 * k)));
    put8(p + 8, d1 >> (8 * k));
  } else {
    put8(p, d1 >> (8 * (k - 8)));
  }
}

// The `digits` (1-15) digits of m at p in %g's fixed form (-4 <= x < digits) or as the
// mantissa of its exponential form, trailing zeros dropped; returns the end. The digits are
// left-aligned in a 16-character string of two words ('0' after them), and the text is
// written a word at a time from it: past the end too, at most 24 characters from p in all.
char* place_digits(char* p, std::uint64_t m, int x, int digits) {
  std::uint64_t d0, d1 = kZeros;
  if (digits <= 8) {
    d0 = eight_digits(static_cast<std::uint32_t>(m * kPow10i[8 - digits]));
  } else {
    const std::uint64_t all = m * kPow10i[16 - digits];  // < 10^16
    d0 = eight_digits(static_cast<std::uint32_t>(all / kPow10i[8]));
    d1 = eight_digits(static_cast<std::uint32_t>(all % kPow10i[8]));
  }
  // n: the digits before the trailing '0's (the first digit is not '0')
  const std::uint64_t z0 = d0 ^ kZeros, z1 = d1 ^ kZeros;
  const int n = z1 != 0 ? 8 + bytes_used(z1) : bytes_used(z0);
  if (x >= -4 && x < digits) {  // fixed
    if (x >= 0) {
      put_digits(p, d0, d1, 0);
      p += x + 1;  // x + 1 <= digits: the integer's digits (any past n are '0')
      if (n > x + 1) {
        *p = '.';
        put_digits(p + 1, d0, d1, x + 1);
        p += n - x;
      }
    } else {
      put8(p, 0x3030303030302e30ull);  // "0.000000"
      p += 1 - x;                      // "0." and -x - 1 zeros
      put_digits(p, d0, d1, 0);
      p += n;
    }
    return p;
  }
  *p = static_cast<char>(d0 & 0xff);  // exponential
  if (n == 1) return p + 1;
  p[1] = '.';
  put_digits(p + 2, d0, d1, 1);
  return p + n + 1;
}

}  // namespace

char* format_general(char* first, double v, int digits) {
  if (digits < 1 || digits > 15 || !std::isfinite(v)) return slow(first, v, digits);
  char* p = first;
  if (v == 0.0) {
    if (std::signbit(v)) *p++ = '-';
    *p++ = '0';
    return p;
  }
  const double a = std::fabs(v);
  if (a < 1e-280 || a > 1e280) return slow(first, v, digits);
  // the decimal exponent X of a: the scaled value y = a 10^(digits - 1 - X) in [10^(digits-1), 10^digits).
  // From the binary exponent e (a in [2^e, 2^(e+1))): x = floor(e log10 2), which (e 78913) >> 18
  // is for every |e| < 1100 (here |e| < 931), has 10^x <= 2^e <= a < 10^(x+2), so X is x or
  // x + 1, and y >= 10^(digits-1) (the product rounds monotonically, the power exact). What
  // rounds up to 10^digits itself is left to std::to_chars by the range check.
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  const int e = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  int x = (e * 78913) >> 18;
  double y;
  if (!scaled(a, digits - 1 - x, y)) return slow(first, v, digits);
  if (y >= kPow10[digits]) {
    ++x;
    if (!scaled(a, digits - 1 - x, y)) return slow(first, v, digits);
  }
  if (!(y >= kPow10[digits - 1] && y < kPow10[digits])) return slow(first, v, digits);
  // y is the exact a 10^k rounded once (relative error <= 2^-53): its nearest integer is the
  // exact value's unless y lies within a few of its ulps of a half, where only the exact value
  // can decide (ties go to even)
  const auto fl = static_cast<double>(static_cast<std::uint64_t>(y));  // floor (y >= 1)
  const double frac = y - fl;
  if (std::fabs(frac - 0.5) <= 4.0 * y * 0x1p-53) return slow(first, v, digits);
  auto m = static_cast<std::uint64_t>(frac > 0.5 ? fl + 1.0 : fl);
  if (m >= static_cast<std::uint64_t>(kPow10[digits])) {  // rounded up to 10^digits
    m /= 10;
    ++x;
  }
  if (v < 0.0) *p++ = '-';
  p = place_digits(p, m, x, digits);
  if (x >= -4 && x < digits) return p;  // fixed: no exponent
  *p++ = 'e';
  *p++ = x < 0 ? '-' : '+';
  const int ax = x < 0 ? -x : x;
  if (ax >= 100) *p++ = static_cast<char>('0' + ax / 100);
  std::memcpy(p, kPairs + 2 * (ax % 100), 2);
  return p + 2;
}

}  // namespace simcar::io
