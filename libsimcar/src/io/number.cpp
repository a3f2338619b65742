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
  // the digits, most significant first
  char d[16];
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
  if (v < 0.0) *p++ = '-';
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
  *p++ = 'e';
  *p++ = x < 0 ? '-' : '+';
  const int ax = x < 0 ? -x : x;
  if (ax >= 100) *p++ = static_cast<char>('0' + ax / 100);
  *p++ = static_cast<char>('0' + ax / 10 % 10);
  *p++ = static_cast<char>('0' + ax % 10);
  return p;
}

}  // namespace simcar::io
