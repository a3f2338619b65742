#pragma once
/// \file number.hpp
/// Numbers as text for timeseries.csv: a fast path to exactly what
/// `std::to_chars(first, last, v, std::chars_format::general, digits)` (printf's `%.*g`) writes.

namespace simcar::io {

/// Writes v with `digits` significant digits (1-17) in printf's %g form: fixed notation where
/// the decimal exponent X of the rounded value has -4 <= X < digits, exponential ("1.5e-05")
/// otherwise, trailing zeros dropped; rounded to nearest, ties to even, from v's exact binary
/// value. Byte for byte the text of std::to_chars(general, digits), about twice as fast for
/// the numbers a run's channels take (bench_components' BM_TimeseriesNumber: 22 against
/// 43.6 ns a number at 6 digits): the digits come from one product with an exact power of
/// ten (then turned to text 8 at a time in a register), and any value whose rounding
/// that product could get wrong (within a few units in its last place of a half), or that
/// lies outside 1e-280..1e280, or with more than 15 digits, is left to std::to_chars.
/// `first` needs 32 characters (more than the text's length may be overwritten). Returns the end.
char* format_general(char* first, double v, int digits);

}  // namespace simcar::io
