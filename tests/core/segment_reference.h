// Exact reference for "how does the straight segment between the centres of
// cells a and b meet cell c": the slab intersection of the segment with the
// closed square/cube c +- 0.5, with the crossing parameters compared as
// fractions (no rounding). Brute force on purpose: the tests compare the
// core's segment walk (waypoints.h) and the CLI's waypoints with it.
#pragma once

#include <cstdint>

#include <auvplan/core/geometry.h>

namespace auvplan_test {

// t = num / den with den > 0
struct Frac {
  std::int64_t num;
  std::int64_t den;
};
inline bool less(const Frac& a, const Frac& b) { return a.num * b.den < b.num * a.den; }
inline bool less_eq(const Frac& a, const Frac& b) { return a.num * b.den <= b.num * a.den; }

enum class Contact { kNone, kTouch, kCross };

// How the segment from the centre of a to the centre of b meets cell c
// (the closed box c +- 0.5): brute-force slab test, exact.
inline Contact contact(const auvplan::Cell& a, const auvplan::Cell& b, const auvplan::Cell& c) {
  Frac lo{0, 1};
  Frac hi{1, 1};
  const std::int64_t av[3] = {a.x, a.y, a.z};
  const std::int64_t bv[3] = {b.x, b.y, b.z};
  const std::int64_t cv[3] = {c.x, c.y, c.z};
  for (int i = 0; i < 3; ++i) {
    const std::int64_t d = bv[i] - av[i];
    if (d == 0) {
      if (av[i] != cv[i]) return Contact::kNone;  // |a - c| <= 0.5 for integers
      continue;
    }
    // a + t d = c -+ 0.5  ->  t = (2 (c - a) -+ 1) / (2 d)
    Frac t1{2 * (cv[i] - av[i]) - 1, 2 * d};
    Frac t2{2 * (cv[i] - av[i]) + 1, 2 * d};
    if (t1.den < 0) {
      t1 = {-t1.num, -t1.den};
      t2 = {-t2.num, -t2.den};
    }
    const Frac enter = less(t1, t2) ? t1 : t2;
    const Frac exit = less(t1, t2) ? t2 : t1;
    if (less(lo, enter)) lo = enter;
    if (less(exit, hi)) hi = exit;
  }
  if (less(lo, hi)) return Contact::kCross;
  if (less_eq(lo, hi)) return Contact::kTouch;
  return Contact::kNone;
}

}  // namespace auvplan_test
