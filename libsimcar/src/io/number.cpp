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

// the digits of m (`digits` of them) at p in %g's fixed form (-4 <= x < digits) or as
// the mantissa of its exponential form, trailing zeros dropped; returns the end
char* place_digits(char* p, std::uint64_t m, int x, int digits) {
  char d[16];  // the digits, most significant first
  int left = digits;
  for (; left >= 2; left -= 2) {  // two digits a division
    const auto r = static_cast<unsigned>(m % 100);
    m /= 100;
    d[left - 1] = kPairs[2 * r + 1];
    d[left - 2] = kPairs[2 * r];
  }
  if (left == 1) d[0] = static_cast<char>('0' + m);
  int n = digits;  // significant digits left after dropping trailing zeros
  while (n > 1 && d[n - 1] == '0') --n;
  if (x >= -4 && x < digits) {  // fixed
    if (x >= 0) {
      for (int i = 0; i <= x; ++i) *p++ = i < n ? d[i] : '0';
      if (n > x + 1) {
        *p++ = '.';
        for (int i = x + 1; i < n; ++i) *p++ = d[i];
      }
    } else {
      *p++ = '0';
      *p++ = '.';
      for (int i = 0; i < -x - 1; ++i) *p++ = '0';
      for (int i = 0; i < n; ++i) *p++ = d[i];
    }
    return p;
  }
  *p++ = d[0];  // exponential
  if (n > 1) {
    *p++ = '.';
    for (int i = 1; i < n; ++i) *p++ = d[i];
  }
  return p;
}

#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
constexpr bool kLittleEndian = true;
#else
constexpr bool kLittleEndian = false;  // place_digits8's words are in little-endian byte order
#endif

constexpr std::uint32_t kPow10i[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};

// n < 10^8 as its 8 decimal digits in ASCII, the most significant in the lowest byte (the
// first in memory on a little-endian machine), computed in a register: 4 + 4 digits, then
// 2 + 2 of each half (x 10486 >> 20 is / 100 below 10^4), then 1 + 1 (x 103 >> 10 is / 10
// below 100). Digits stored one by one and read back a character at a time cost more: the
// whole conversion took 22.8 ns a number before and 14.1 after in a scratch loop over a report
// run's channels, 29.8 and 22.6 ns in BM_TimeseriesNumber (docs/performance.md).
std::uint64_t eight_digits(std::uint32_t n) {
  const std::uint64_t merged = (n / 10000) | (static_cast<std::uint64_t>(n % 10000) << 32);
  const std::uint64_t top = ((merged * 10486) >> 20) & ((0x7Full << 32) | 0x7Full);
  const std::uint64_t hundreds = ((merged - 100 * top) << 16) | top;
  std::uint64_t tens = ((hundreds * 103) >> 10) & ((0xFull << 48) | (0xFull << 32) | (0xFull << 16) | 0xFull);
  tens += (hundreds - 10 * tens) << 8;
  return tens | 0x3030303030303030ull;
}

void put8(char* p, std::uint64_t w) { std::memcpy(p, &w, 8); }

// place_digits for `digits` <= 8 from their word w (eight_digits of m 10^(8 - digits): the
// digits left-aligned, '0' after them). Whole words are written past the end (at most 16
// characters from p in all), the end returned is that of the text.
char* place_digits8(char* p, std::uint64_t w, int x, int digits) {
  // n: the digits before w's trailing '0's, from the highest byte of w that is not '0' (its
  // first digit is not)
  const std::uint64_t z = w ^ 0x3030303030303030ull;
#if defined(__GNUC__) || defined(__clang__)
  const int n = 8 - __builtin_clzll(z) / 8;
#else
  int n = 8;
  while (((z >> (8 * (n - 1))) & 0xff) == 0) --n;
#endif
  if (x >= -4 && x < digits) {  // fixed
    if (x >= 0) {
      put8(p, w);
      p += x + 1;  // x + 1 <= digits: the integer's digits (any past n are '0')
      if (n > x + 1) {
        *p = '.';
        put8(p + 1, w >> (8 * (x + 1)));  // x + 1 <= 7
        p += n - x;
      }
    } else {
      put8(p, 0x3030303030302e30ull);  // "0.000000"
      p += 1 - x;                      // "0." and -x - 1 zeros
      put8(p, w);
      p += n;
    }
    return p;
  }
  *p = static_cast<char>(w & 0xff);  // exponential
  if (n == 1) return p + 1;
  p[1] = '.';
  put8(p + 2, w >> 8);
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
  p = kLittleEndian && digits <= 8
          ? place_digits8(p, eight_digits(static_cast<std::uint32_t>(m) * kPow10i[8 - digits]), x, digits)
          : place_digits(p, m, x, digits);
  if (x >= -4 && x < digits) return p;  // fixed: no exponent
  *p++ = 'e';
  *p++ = x < 0 ? '-' : '+';
  const int ax = x < 0 ? -x : x;
  if (ax >= 100) *p++ = static_cast<char>('0' + ax / 100);
  std::memcpy(p, kPairs + 2 * (ax % 100), 2);
  return p + 2;
}

}  // namespace simcar::io
