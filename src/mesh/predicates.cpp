// Exact fallback of orient3d_sign.
//
// Two exact evaluations:
//  - Expansion arithmetic (a number is an unevaluated sum of non-overlapping
//    doubles, smallest first), after an exact power-of-two rescaling of all
//    inputs. It is exact when no product overflows or underflows, which holds
//    when the input spans at most kExpansionSpan binary orders (from the
//    largest magnitude down to the smallest unit in the last place).
//  - Big integers for inputs spanning more than that (e.g. 1e300 next to
//    1e-300): every double is an integer multiple of 2^-1074, so the
//    determinant is an integer polynomial of the scaled inputs.
//
// Exactness needs IEEE round-to-nearest doubles (SSE2) and no value-changing
// optimisation (-ffast-math); contraction into FMA is harmless here (all
// products inside two_product are exact).
#include "mesh/predicates.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <vector>

namespace lamina {
namespace {

// ---------------------------------------------------------------- expansions
// Error-free transformations: a + b = s + err, a * b = p + err exactly.
inline void two_sum(double a, double b, double& s, double& err) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  err = (a - av) + (b - bv);
}

inline void fast_two_sum(double a, double b, double& s, double& err) { // needs |a| >= |b|
  s = a + b;
  err = b - (s - a);
}

// Splits a into hi + lo, each with at most 26 significant bits.
inline void split(double a, double& hi, double& lo) {
  constexpr double kSplitter = 134217729.0; // 2^27 + 1
  const double c = kSplitter * a;
  const double big = c - a;
  hi = c - big;
  lo = a - hi;
}

inline void two_product(double a, double b, double& p, double& err) {
  p = a * b;
#ifdef FP_FAST_FMA
  err = std::fma(a, b, -p);
#else
  double ahi, alo, bhi, blo;
  split(a, ahi, alo);
  split(b, bhi, blo);
  err = ((ahi * bhi - p) + ahi * blo + alo * bhi) + alo * blo;
#endif
}

// A short expansion on the stack. Components are non-overlapping, sorted by
// increasing magnitude, with zeros removed (so len == 0 means exactly 0).
template <int N>
struct Expansion {
  double c[N];
  int len = 0;
  void push(double x) {
    if (x != 0.0) c[len++] = x;
  }
};

// h = e + f (linear merge by magnitude, then a two-sum chain; Shewchuk's
// zero-eliminating fast expansion sum). Returns the length of h; h must have
// room for elen + flen components and must not alias e or f.
int sum_raw(const double* e, int elen, const double* f, int flen, double* h) {
  if (elen == 0 || flen == 0) {
    const double* src = elen ? e : f;
    const int n = elen ? elen : flen;
    std::copy(src, src + n, h);
    return n;
  }
  int i = 0, j = 0, hlen = 0;
  // The next component in order of increasing magnitude.
  auto next = [&]() {
    if (j >= flen || (i < elen && std::fabs(e[i]) < std::fabs(f[j]))) return e[i++];
    return f[j++];
  };
  auto push = [&](double x) {
    if (x != 0.0) h[hlen++] = x;
  };
  double q = next();
  double s, err;
  fast_two_sum(next(), q, s, err); // |second| >= |first| by the merge order
  push(err);
  q = s;
  for (int k = 2; k < elen + flen; ++k) {
    two_sum(q, next(), s, err);
    push(err);
    q = s;
  }
  push(q);
  return hlen;
}

template <int N, int A, int B>
void expansion_sum(const Expansion<A>& e, const Expansion<B>& f, Expansion<N>& h) {
  static_assert(N >= A + B, "expansion too short");
  h.len = sum_raw(e.c, e.len, f.c, f.len, h.c);
}

// h = e * b.
template <int N, int A>
void scale_expansion(const Expansion<A>& e, double b, Expansion<N>& h) {
  static_assert(N >= 2 * A, "expansion too short");
  h.len = 0;
  if (e.len == 0 || b == 0.0) return;
  double q, err;
  two_product(e.c[0], b, q, err);
  h.push(err);
  for (int i = 1; i < e.len; ++i) {
    double p1, p0, s, t;
    two_product(e.c[i], b, p1, p0);
    two_sum(q, p0, s, t);
    h.push(t);
    fast_two_sum(p1, s, q, t);
    h.push(t);
  }
  h.push(q);
}

// h = e * f (sum of e scaled by each component of f).
template <int N, int A, int B>
void expansion_product(const Expansion<A>& e, const Expansion<B>& f, Expansion<N>& h) {
  static_assert(N >= 2 * A * B, "expansion too short");
  // After j steps the partial sum has at most 2*A*j components.
  h.len = 0;
  Expansion<2 * A> part;
  double acc[N];
  for (int j = 0; j < f.len; ++j) {
    scale_expansion(e, f.c[j], part);
    const int n = sum_raw(h.c, h.len, part.c, part.len, acc);
    std::copy(acc, acc + n, h.c);
    h.len = n;
  }
}

template <int N>
int expansion_sign(const Expansion<N>& e) {
  if (e.len == 0) return 0;
  return e.c[e.len - 1] > 0 ? 1 : -1;
}

template <int N>
Expansion<N> negated(const Expansion<N>& e) {
  Expansion<N> r = e;
  for (int i = 0; i < r.len; ++i) r.c[i] = -r.c[i];
  return r;
}

using E2 = Expansion<2>;

E2 exact_diff(double a, double b) {
  double s, err;
  two_sum(a, -b, s, err);
  E2 r;
  r.push(err);
  r.push(s);
  return r;
}

// Exact x1*y2 - x2*y1.
Expansion<16> exact_minor(const E2& x1, const E2& y2, const E2& x2, const E2& y1) {
  Expansion<8> p, q;
  expansion_product(x1, y2, p);
  expansion_product(x2, y1, q);
  Expansion<16> r;
  expansion_sum(p, negated(q), r);
  return r;
}

int orient3d_sign_expansion(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  E2 bv[3], cv[3], dv[3];
  for (int k = 0; k < 3; ++k) {
    bv[k] = exact_diff(b[k], a[k]);
    cv[k] = exact_diff(c[k], a[k]);
    dv[k] = exact_diff(d[k], a[k]);
  }
  // det = bz (cx dy - dx cy) + cz (dx by - bx dy) + dz (bx cy - cx by)
  const Expansion<16> m1 = exact_minor(cv[0], dv[1], dv[0], cv[1]);
  const Expansion<16> m2 = exact_minor(dv[0], bv[1], bv[0], dv[1]);
  const Expansion<16> m3 = exact_minor(bv[0], cv[1], cv[0], bv[1]);
  Expansion<64> t1, t2, t3;
  expansion_product(m1, bv[2], t1);
  expansion_product(m2, cv[2], t2);
  expansion_product(m3, dv[2], t3);
  Expansion<128> t12;
  expansion_sum(t1, t2, t12);
  Expansion<192> det;
  expansion_sum(t12, t3, det);
  return expansion_sign(det);
}

// --------------------------------------------------------------- big integers
// Sign-magnitude integer, 32-bit limbs, least significant first.
struct BigInt {
  bool neg = false;
  std::vector<std::uint32_t> mag;

  void trim() {
    while (!mag.empty() && mag.back() == 0) mag.pop_back();
    if (mag.empty()) neg = false;
  }
  int sign() const { return mag.empty() ? 0 : (neg ? -1 : 1); }
};

int compare_mag(const BigInt& x, const BigInt& y) {
  if (x.mag.size() != y.mag.size()) return x.mag.size() < y.mag.size() ? -1 : 1;
  for (std::size_t i = x.mag.size(); i-- > 0;) {
    if (x.mag[i] != y.mag[i]) return x.mag[i] < y.mag[i] ? -1 : 1;
  }
  return 0;
}

// x + (negate_y ? -y : y).
BigInt big_add(const BigInt& x, const BigInt& y, bool negate_y) {
  const bool yneg = negate_y ? !y.neg : y.neg;
  BigInt r;
  if (x.neg == yneg || y.mag.empty() || x.mag.empty()) {
    const BigInt& big = x.mag.size() >= y.mag.size() ? x : y;
    const BigInt& small = x.mag.size() >= y.mag.size() ? y : x;
    r.neg = x.mag.empty() ? yneg : x.neg;
    r.mag.resize(big.mag.size() + 1);
    std::uint64_t carry = 0;
    for (std::size_t i = 0; i < big.mag.size(); ++i) {
      carry += big.mag[i];
      if (i < small.mag.size()) carry += small.mag[i];
      r.mag[i] = static_cast<std::uint32_t>(carry);
      carry >>= 32;
    }
    r.mag.back() = static_cast<std::uint32_t>(carry);
    r.trim();
    return r;
  }
  const int cmp = compare_mag(x, y);
  if (cmp == 0) return r;
  const BigInt& big = cmp > 0 ? x : y;
  const BigInt& small = cmp > 0 ? y : x;
  r.neg = cmp > 0 ? x.neg : yneg;
  r.mag.resize(big.mag.size());
  std::int64_t borrow = 0;
  for (std::size_t i = 0; i < big.mag.size(); ++i) {
    std::int64_t v = static_cast<std::int64_t>(big.mag[i]) - borrow;
    if (i < small.mag.size()) v -= small.mag[i];
    borrow = v < 0 ? 1 : 0;
    r.mag[i] = static_cast<std::uint32_t>(v + (borrow << 32));
  }
  r.trim();
  return r;
}

BigInt big_mul(const BigInt& x, const BigInt& y) {
  BigInt r;
  if (x.mag.empty() || y.mag.empty()) return r;
  r.mag.assign(x.mag.size() + y.mag.size(), 0);
  for (std::size_t i = 0; i < x.mag.size(); ++i) {
    std::uint64_t carry = 0;
    for (std::size_t j = 0; j < y.mag.size(); ++j) {
      carry += static_cast<std::uint64_t>(x.mag[i]) * y.mag[j] + r.mag[i + j];
      r.mag[i + j] = static_cast<std::uint32_t>(carry);
      carry >>= 32;
    }
    r.mag[i + y.mag.size()] = static_cast<std::uint32_t>(carry);
  }
  r.neg = x.neg != y.neg;
  r.trim();
  return r;
}

// x / 2^base as an integer; base must be <= the exponent of x's last bit.
BigInt big_from_double(double x, int base) {
  BigInt r;
  if (x == 0.0) return r;
  int e = 0;
  const double f = std::frexp(std::fabs(x), &e); // |x| = f 2^e, f in [0.5, 1)
  auto m = static_cast<std::uint64_t>(std::ldexp(f, 53)); // |x| = m 2^(e-53)
  int shift = e - 53 - base;
  const int zeros = __builtin_ctzll(m); // subnormals carry trailing zeros
  m >>= zeros;
  shift += zeros; // >= 0: the last set bit of x is at or above 2^base
  const int limb = shift / 32, bit = shift % 32;
  r.mag.assign(static_cast<std::size_t>(limb) + 3, 0);
  const unsigned __int128 wide = static_cast<unsigned __int128>(m) << bit;
  for (int k = 0; k < 3; ++k) r.mag[limb + k] = static_cast<std::uint32_t>(wide >> (32 * k));
  r.neg = x < 0;
  r.trim();
  return r;
}

int orient3d_sign_bigint(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int base) {
  BigInt bv[3], cv[3], dv[3];
  for (int k = 0; k < 3; ++k) {
    const BigInt ak = big_from_double(a[k], base);
    bv[k] = big_add(big_from_double(b[k], base), ak, true);
    cv[k] = big_add(big_from_double(c[k], base), ak, true);
    dv[k] = big_add(big_from_double(d[k], base), ak, true);
  }
  const BigInt m1 = big_add(big_mul(cv[0], dv[1]), big_mul(dv[0], cv[1]), true);
  const BigInt m2 = big_add(big_mul(dv[0], bv[1]), big_mul(bv[0], dv[1]), true);
  const BigInt m3 = big_add(big_mul(bv[0], cv[1]), big_mul(cv[0], bv[1]), true);
  const BigInt det = big_add(big_add(big_mul(bv[2], m1), big_mul(cv[2], m2), false),
                             big_mul(dv[2], m3), false);
  return det.sign();
}

// ------------------------------------------------------------------- driver
// Largest span (binary orders, from the top bit of the largest input down to
// the last bit of the smallest) the rescaled expansion path handles exactly:
// after scaling the top is 2^300, the last bit >= 2^-358, so triple products
// stay within [2^-1074, 2^910].
constexpr int kExpansionSpan = 650;
constexpr int kScaledTop = 300;

}  // namespace

namespace detail {

int orient3d_sign_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3* pts[4] = {&a, &b, &c, &d};
  int hi = INT_MIN, lo = INT_MAX;
  for (const Vec3* p : pts) {
    for (double x : *p) {
      if (!std::isfinite(x)) return 0;
      if (x == 0.0) continue;
      const int e = std::ilogb(x);
      hi = std::max(hi, e);
      lo = std::min(lo, std::max(e - 52, -1074));
    }
  }
  if (hi == INT_MIN) return 0; // all zero
  if (hi - lo > kExpansionSpan) return orient3d_sign_bigint(a, b, c, d, lo);
  const int s = kScaledTop - hi;
  Vec3 q[4];
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) q[i][k] = std::ldexp((*pts[i])[k], s);
  }
  return orient3d_sign_expansion(q[0], q[1], q[2], q[3]);
}

}  // namespace detail
}  // namespace lamina
