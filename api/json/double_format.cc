// SPDX-License-Identifier: Apache-2.0
#include "api/json/double_format.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>
#include <system_error>

namespace evasion::api::json_internal {
namespace {

// Appends `digits` (d1 d2 ... dk, no trailing zeros) times 10^(exp10 - k + 1), that is
// d1.d2...dk x 10^exp10, as printf's %.Pg prints it when the value rounded to P >= k
// significant digits is those digits: fixed notation when -4 <= exp10 < P, else
// scientific with a sign and at least two exponent digits; trailing zeros never printed.
void AppendAsG(std::string* out, bool negative, std::string_view digits, int exp10, int p) {
  // Composed on the stack, appended once: at most 17 digits, "-", "0.0000" or "e-308".
  char buf[48];
  char* o = buf;
  if (negative) *o++ = '-';
  const int k = static_cast<int>(digits.size());
  const auto put = [&o](std::string_view t) {
    std::memcpy(o, t.data(), t.size());
    o += t.size();
  };
  if (exp10 < -4 || exp10 >= p) {
    *o++ = digits[0];
    if (k > 1) {
      *o++ = '.';
      put(digits.substr(1));
    }
    *o++ = 'e';
    *o++ = exp10 < 0 ? '-' : '+';
    const int e = exp10 < 0 ? -exp10 : exp10;
    if (e < 10) *o++ = '0';
    o = std::to_chars(o, buf + sizeof(buf), e).ptr;
  } else if (exp10 < 0) {
    put("0.");
    for (int i = 0; i < -exp10 - 1; ++i) *o++ = '0';
    put(digits);
  } else if (k <= exp10 + 1) {
    put(digits);
    for (int i = 0; i < exp10 + 1 - k; ++i) *o++ = '0';
  } else {
    put(digits.substr(0, static_cast<std::size_t>(exp10 + 1)));
    *o++ = '.';
    put(digits.substr(static_cast<std::size_t>(exp10 + 1)));
  }
  out->append(buf, o);
}

// SimpleDtoa by exact integer arithmetic, for normal doubles with 10^-11 <= |v| < 2^127
// (every double a response usually holds). With |v| = m 2^e (2^52 <= m < 2^53) and its
// decimal exponent E (10^E <= |v| < 10^(E+1)):
// - R15 = |v| 10^(14-E) rounded half to even is what %.15g prints (glibc rounds the exact
//   value so), and R17 likewise with 10^(16-E) for %.17g;
// - %.15g reads back as v (strtod rounds to nearest, ties to even) exactly when
//   R15 10^(E-14) lies inside v's rounding interval: between the midpoints to the
//   neighbouring doubles, (4m - 2) 2^(e-2) and (4m + 2) 2^(e-2) (the lower one
//   (4m - 1) 2^(e-2) when m = 2^52 above the smallest exponent), the midpoints included
//   when m is even.
// All of it fits 128-bit integers in that range: |v| 10^p is m 5^p 2^(e+p) with
// 5^p < 2^63 for p <= 27, or m 2^e / 10^-p with m 2^e < 2^127.
using U128 = unsigned __int128;

constexpr std::array<uint64_t, 28> kPow5 = [] {
  std::array<uint64_t, 28> t{};
  t[0] = 1;
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = t[i - 1] * 5;  // 5^27 < 2^63
  return t;
}();

constexpr std::array<U128, 31> kPow5Wide = [] {
  std::array<U128, 31> t{};
  t[0] = 1;
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = t[i - 1] * 5;  // 5^30 < 2^70
  return t;
}();

constexpr std::array<U128, 39> kPow10 = [] {
  std::array<U128, 39> t{};
  t[0] = 1;
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = t[i - 1] * 10;  // 10^38 < 2^127
  return t;
}();

// What was cut off by a floor, compared with one half.
enum class Rest { kZero, kBelowHalf, kHalf, kAboveHalf };

// floor(m 2^e 10^p) and its Rest. False when that does not fit 128 bits.
bool ScaleBy10(uint64_t m, int e, int p, U128* floor, Rest* rest) {
  if (p >= 0) {
    if (p > 30) return false;
    const U128 n = U128{m} * kPow5Wide[static_cast<std::size_t>(p)];  // < 2^123
    const int t = e + p;
    if (t >= 0) {
      if (t > 20) return false;  // n 2^t < 2^128
      *floor = n << t;
      *rest = Rest::kZero;
      return true;
    }
    const int shift = -t;
    if (shift > 120) return false;
    *floor = n >> shift;
    const U128 r = n - (*floor << shift);
    const U128 one_half = U128{1} << (shift - 1);
    *rest = r == 0          ? Rest::kZero
            : r < one_half  ? Rest::kBelowHalf
            : r == one_half ? Rest::kHalf
                            : Rest::kAboveHalf;
    return true;
  }
  if (-p > 38 || e > 74 || e < -3) return false;  // |v| >= 10^15 here, so e >= -3
  const U128 num = U128{m} << (e > 0 ? e : 0);    // < 2^127
  const U128 den = kPow10[static_cast<std::size_t>(-p)] << (e < 0 ? -e : 0);
  *floor = num / den;
  const U128 r = num - *floor * den;
  *rest = r == 0         ? Rest::kZero
          : 2 * r < den  ? Rest::kBelowHalf
          : 2 * r == den ? Rest::kHalf
                         : Rest::kAboveHalf;
  return true;
}

// floor(f / div) (div = 10 or 100) and its Rest, from f's own.
template <class Int>
void DropDigits(Int f, Rest rest, unsigned div, Int* out, Rest* out_rest) {
  *out = f / div;
  const unsigned d = static_cast<unsigned>(f - *out * div);
  const unsigned half = div / 2;
  if (d > half) {
    *out_rest = Rest::kAboveHalf;
  } else if (d < half) {
    *out_rest = d == 0 && rest == Rest::kZero ? Rest::kZero : Rest::kBelowHalf;
  } else {
    *out_rest = rest == Rest::kZero ? Rest::kHalf : Rest::kAboveHalf;
  }
}

// floor plus one when its Rest rounds up (half to even).
uint64_t RoundHalfEven(uint64_t f, Rest rest) {
  return f + ((rest == Rest::kAboveHalf || (rest == Rest::kHalf && (f & 1) != 0)) ? 1 : 0);
}

// The sign of r 10^-p - mid 2^(e-2), or false when that does not fit 128 bits.
bool CompareWithMidpoint(uint64_t r, int p, uint64_t mid, int e, int* sign) {
  U128 left = r, right = mid;  // to be scaled to a common unit
  if (p >= 0) {
    // r vs mid 5^p 2^(e-2+p)
    if (p > 27) return false;
    right *= kPow5[static_cast<std::size_t>(p)];  // < 2^118
    const int z = e - 2 + p;
    if (z > 9 || z < -70) return false;
    if (z >= 0) {
      right <<= z;
    } else {
      left <<= -z;  // r < 2^57
    }
  } else {
    // r 10^-p vs mid 2^(e-2)
    if (-p > 38 || e > 74) return false;
    left *= kPow10[static_cast<std::size_t>(-p)];  // ~ |v| < 2^127
    if (e >= 2) {
      right <<= (e - 2);
    } else {
      if (2 - e > 5) return false;
      left <<= (2 - e);
    }
  }
  *sign = left < right ? -1 : left == right ? 0 : 1;
  return true;
}

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Appends the %.Pg text of digits `r` (an integer of P digits, or 10^P after a carry)
// at decimal exponent `exp10`.
void AppendRounded(std::string* out, bool negative, uint64_t r, int exp10, int p) {
  // The digits, four at a time from the right.
  char buf[24];
  char* first = buf + sizeof(buf);
  while (r >= 10000) {
    const uint64_t q = r / 10000;
    const auto four = static_cast<unsigned>(r - q * 10000);
    first -= 4;
    std::memcpy(first, &kDigitPairs[2 * (four / 100)], 2);
    std::memcpy(first + 2, &kDigitPairs[2 * (four % 100)], 2);
    r = q;
  }
  do {
    *--first = static_cast<char>('0' + r % 10);
    r /= 10;
  } while (r != 0);
  int k = static_cast<int>(buf + sizeof(buf) - first);
  if (k > p) ++exp10;  // 10^P: "1" one decade up
  while (k > 1 && first[k - 1] == '0') --k;
  AppendAsG(out, negative, std::string_view(first, static_cast<std::size_t>(k)), exp10, p);
}

}  // namespace

// SimpleDtoa's text of `v` by the integer method above; false (nothing appended) outside
// its range.
bool AppendDoubleExactly(std::string* out, double v) {
  uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof(bits));
  const int biased = static_cast<int>((bits >> 52) & 0x7FF);
  if (biased == 0 || biased == 0x7FF) return false;
  const uint64_t m = (bits & ((uint64_t{1} << 52) - 1)) | (uint64_t{1} << 52);
  const int e = biased - 1075;
  if (e > 74) return false;
  // E: floor(log2 |v|) log10(2) less one is E - 3 .. E, so floor(|v| 10^(16-E)) is found
  // by dropping at most three digits of floor(|v| 10^(16-that)) (below 10^20).
  int exp10 = static_cast<int>((static_cast<int64_t>(biased - 1023) * 1262611) >> 22) - 1;
  U128 wide = 0;
  Rest rest17 = Rest::kZero;
  if (!ScaleBy10(m, e, 16 - exp10, &wide, &rest17) || wide < kPow10[16]) return false;
  while (wide >= (U128{1} << 64)) {
    DropDigits<U128>(wide, rest17, 10, &wide, &rest17);
    ++exp10;
  }
  auto f17 = static_cast<uint64_t>(wide);
  while (f17 >= 100'000'000'000'000'000u) {
    DropDigits<uint64_t>(f17, rest17, 10, &f17, &rest17);
    ++exp10;
  }
  if (exp10 < -11) return false;  // the range stated above
  uint64_t f15 = 0;
  Rest rest15 = Rest::kZero;
  DropDigits<uint64_t>(f17, rest17, 100, &f15, &rest15);
  const uint64_t r15 = RoundHalfEven(f15, rest15);
  // Does R15 10^(E-14) read back as v? In units of 10^(E-16) it is r15 * 100, v is f17 plus
  // a fraction, and the midpoints lie less than 10^17 / 2^53 < 11.2 units from v.
  const uint64_t scaled = r15 * 100;
  const uint64_t distance = scaled > f17 ? scaled - f17 : f17 - scaled;
  bool round_trips = false;
  if (distance == 0 && rest17 == Rest::kZero) {
    round_trips = true;  // v is that decimal
  } else if (distance < 14) {
    const bool asymmetric = m == (uint64_t{1} << 52) && biased > 1;
    int below = 0, above = 0;
    if (!CompareWithMidpoint(r15, 14 - exp10, asymmetric ? 4 * m - 1 : 4 * m - 2, e, &below) ||
        !CompareWithMidpoint(r15, 14 - exp10, 4 * m + 2, e, &above)) {
      return false;
    }
    const bool even = (m & 1) == 0;
    round_trips = (below > 0 || (below == 0 && even)) && (above < 0 || (above == 0 && even));
  }
  const bool negative = (bits >> 63) != 0;
  if (round_trips) {
    AppendRounded(out, negative, r15, exp10, 15);
  } else {
    AppendRounded(out, negative, RoundHalfEven(f17, rest17), exp10, 17);
  }
  return true;
}

// protobuf's SimpleDtoa (%.15g when that reads back as `v`, else %.17g), the same text.
// In AppendDoubleExactly's range, by it; elsewhere from the shortest round-trip digits
// (std::to_chars, Ryu):
// - k <= 15 shortest digits: the value rounded to 15 digits is those digits (a 15-digit
//   step is wider than a double's ulp, so the nearest 15-digit number is the one within
//   half an ulp), and %.15g reads back;
// - k = 17: %.15g cannot read back (else k <= 15), and the nearest 17-digit number lies
//   within the rounding interval (a 17-digit half step is below a quarter ulp), so the
//   shortest 17 digits, the correctly rounded ones Ryu picks, are %.17g's;
// - k = 16: %.17g is not derivable from them; std::to_chars with precision 17 prints it
//   (Ryu printf: exact, several times slower);
// - subnormals (an ulp wider than a 15-digit step): SimpleDtoa's own two steps.
// double_format_test checks this against printf on 700 000 doubles of every kind (and their
// negatives), and printer_test against protobuf's own printer on random messages.
bool AppendDouble(std::string* out, double v) {
  if (!std::isfinite(v)) return false;
  if (v == 0.0) {
    out->append(std::signbit(v) ? "-0" : "0");
    return true;
  }
  if (AppendDoubleExactly(out, v)) return true;
  char buf[40];
  if (std::fabs(v) < std::numeric_limits<double>::min()) {
    // Subnormal: fewer than 15 significant digits of precision, so the argument above
    // fails (5e-324 is shortest, %.15g prints 4.94065645841247e-324): SimpleDtoa itself.
    auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 15);
    double back = 0.0;
    std::from_chars(buf, end, back);
    if (ec != std::errc() || back != v) {
      end = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 17).ptr;
    }
    out->append(buf, end);
    return true;
  }
  const char* end = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::scientific).ptr;
  // buf: [-]d[.ddd]e(+|-)XX
  const char* p = buf;
  const bool negative = *p == '-';
  if (negative) ++p;
  char digits[20];
  int k = 0;
  for (; p < end && *p != 'e'; ++p) {
    if (*p != '.') digits[k++] = *p;
  }
  ++p;  // 'e'
  const bool exp_negative = *p == '-';
  int exp10 = 0;
  for (++p; p < end; ++p) exp10 = exp10 * 10 + (*p - '0');
  if (exp_negative) exp10 = -exp10;
  if (k == 16) {
    out->append(buf, std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 17).ptr);
    return true;
  }
  AppendAsG(out, negative, std::string_view(digits, static_cast<std::size_t>(k)), exp10,
            k <= 15 ? 15 : 17);
  return true;
}

}  // namespace evasion::api::json_internal
