// Four-lane (AVX2) helpers for the pair kernel (step_kernels.inc). Every helper is one IEEE
// operation per lane (add, sub, mul, div, sqrt, compare, select), never a fused multiply-add
// or a reordered sum, so a lane computes bitwise what the scalar code computes for one pair.
// DEMCAL_PAIR_SIMD is 1 when the DEM core is compiled for AVX2 (DEMCAL_NATIVE on a machine
// that has it), else 0 and the kernel is the scalar one.
#pragma once

#if defined(__AVX2__)
#define DEMCAL_PAIR_SIMD 1
#include <immintrin.h>

#include <cstdint>

#include "solver/vec2.h"

namespace demcal::simd {

using V = __m256d;
constexpr int kLanes = 4;

inline V splat(double v) { return _mm256_set1_pd(v); }
inline V zero() { return _mm256_setzero_pd(); }
inline V load(const double* p) { return _mm256_loadu_pd(p); }
inline void store(double* p, V v) { _mm256_storeu_pd(p, v); }
// + - * / on V are GCC's and Clang's vector operators (vaddpd, vsubpd, vmulpd, vdivpd), one
// IEEE operation per lane; -ffp-contract=off (top-level CMakeLists.txt) keeps them unfused.
inline V sqrt(V a) { return _mm256_sqrt_pd(a); }
/// -a: the sign bit flipped, as the scalar unary minus.
inline V neg(V a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }
// Ordered, non-signalling comparisons: false when either side is NaN, as in C++.
inline V gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
inline V lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
inline V ge(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
inline V le(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
inline V eq(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
inline V mask_or(V a, V b) { return _mm256_or_pd(a, b); }
/// mask ? b : a, lane by lane.
inline V select(V mask, V b, V a) { return _mm256_blendv_pd(a, b, mask); }
/// Bit k set when lane k of the mask is set.
inline int bits(V mask) { return _mm256_movemask_pd(mask); }
/// The mask whose lane k is set when bit k of `b` is.
inline V mask_of(int b) {
  return _mm256_castsi256_pd(_mm256_set_epi64x(-static_cast<int64_t>((b >> 3) & 1),
                                               -static_cast<int64_t>((b >> 2) & 1),
                                               -static_cast<int64_t>((b >> 1) & 1),
                                               -static_cast<int64_t>(b & 1)));
}
inline V mask_and(V a, V b) { return _mm256_and_pd(a, b); }
/// a and not m.
inline V mask_andnot(V a, V m) { return _mm256_andnot_pd(m, a); }
/// |a|: the sign bit cleared, as std::abs.
inline V abs(V a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }

/// a[idx[k]] for the 4 lanes.
inline V gather(const double* a, const int32_t* idx) {
  // Four scalar loads (the vgatherdpd intrinsic draws a false -Wmaybe-uninitialized from GCC 12).
  return _mm256_set_pd(a[idx[3]], a[idx[2]], a[idx[1]], a[idx[0]]);
}

/// The member m of the four objects o[k], one per lane.
template <class T>
inline V member(const T* const* o, double T::*m) {
  return _mm256_set_pd(o[3]->*m, o[2]->*m, o[1]->*m, o[0]->*m);
}

/// The x and y of v[idx[k]] for the 4 lanes (two 16-byte loads per pair of lanes).
inline void gather_xy(const Vec2* v, const int32_t* idx, V& x, V& y) {
  const __m128d a0 = _mm_loadu_pd(&v[idx[0]].x);
  const __m128d a1 = _mm_loadu_pd(&v[idx[1]].x);
  const __m128d a2 = _mm_loadu_pd(&v[idx[2]].x);
  const __m128d a3 = _mm_loadu_pd(&v[idx[3]].x);
  const V lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(a0), a2, 1);  // x0 y0 x2 y2
  const V hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(a1), a3, 1);  // x1 y1 x3 y3
  x = _mm256_unpacklo_pd(lo, hi);
  y = _mm256_unpackhi_pd(lo, hi);
}

/// The 4 x 4 transpose: r[k] = {a[k], b[k], c[k], d[k]}.
inline void transpose(V a, V b, V c, V d, V& r0, V& r1, V& r2, V& r3) {
  const V ab_lo = _mm256_unpacklo_pd(a, b);  // a0 b0 a2 b2
  const V ab_hi = _mm256_unpackhi_pd(a, b);  // a1 b1 a3 b3
  const V cd_lo = _mm256_unpacklo_pd(c, d);
  const V cd_hi = _mm256_unpackhi_pd(c, d);
  r0 = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x20);
  r1 = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x20);
  r2 = _mm256_permute2f128_pd(ab_lo, cd_lo, 0x31);
  r3 = _mm256_permute2f128_pd(ab_hi, cd_hi, 0x31);
}

/// Writes {x[k], y[k], z[k]} as three consecutive doubles per lane (an array of 4 structs of
/// 3 doubles at `out`, 12 doubles, nothing written beyond).
inline void store_xyz(double* out, V x, V y, V z) {
  V r0, r1, r2, r3;
  transpose(x, y, z, z, r0, r1, r2, r3);
  // Overlapping stores in order: each one's fourth double is overwritten by the next.
  _mm256_storeu_pd(out, r0);
  _mm256_storeu_pd(out + 3, r1);
  _mm256_storeu_pd(out + 6, r2);
  _mm256_maskstore_pd(out + 9, _mm256_set_epi64x(0, -1, -1, -1), r3);
}

/// Writes {a[k], b[k], c[k], d[k]} for the 4 lanes (16 doubles at `out`, 32-byte aligned).
inline void store_aos4(double* out, V a, V b, V c, V d) {
  V r0, r1, r2, r3;
  transpose(a, b, c, d, r0, r1, r2, r3);
  _mm256_store_pd(out, r0);
  _mm256_store_pd(out + 4, r1);
  _mm256_store_pd(out + 8, r2);
  _mm256_store_pd(out + 12, r3);
}

}  // namespace demcal::simd

#else
#define DEMCAL_PAIR_SIMD 0
#endif
