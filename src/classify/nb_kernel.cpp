#include "classify/nb_kernel.hpp"

#include <algorithm>
#include <cmath>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace fapbayes::nb_kernel {

namespace {
inline double MulAdd(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);  // one instruction where the CPU has FMA
#else
  return a * b + c;  // std::fma would be a slow library call
#endif
}
}  // namespace

const double* Lanes(const SampleMatrix& X, Eigen::Index n0, Eigen::Index lanes, std::vector<double>& pad, Eigen::Index& ld) {
  const double* x = X.data() + n0 * X.innerStride();
  ld = X.outerStride();
  if (lanes == kLanes && X.innerStride() == 1) return x;
  pad.assign(static_cast<std::size_t>(X.cols() * kLanes), 0.0);
  if (X.innerStride() == 1) {
    for (Eigen::Index f = 0; f < X.cols(); ++f) std::copy(x + f * ld, x + f * ld + lanes, pad.begin() + f * kLanes);
  } else {  // rows not contiguous (a row-major matrix): gather the tile
    const Eigen::Index step = X.innerStride();
    for (Eigen::Index n = 0; n < lanes; ++n) {
      const double* row = x + n * step;
      for (Eigen::Index f = 0; f < X.cols(); ++f) pad[static_cast<std::size_t>(f * kLanes + n)] = row[f * ld];
    }
  }
  ld = kLanes;
  return pad.data();
}

void ScoreLanes(const double* x, Eigen::Index ld, Eigen::Index F, const double* coef, double (&acc)[kMaxClasses][kLanes], double (&bad)[kLanes]) {
  for (Eigen::Index f = 0; f < F; ++f, x += ld, coef += 2 * kMaxClasses) {
    __builtin_prefetch(x + 8 * kLanes);  // the same column 8 lane groups on: memory-bound batches ran 1.5x faster with it
    double xv[kLanes];
    for (Eigen::Index n = 0; n < kLanes; ++n) xv[n] = x[n];
    for (Eigen::Index n = 0; n < kLanes; ++n) bad[n] += xv[n] * 0.0;
    for (Eigen::Index c = 0; c < kMaxClasses; ++c) {
      const double q = coef[c], l = coef[kMaxClasses + c];
      for (Eigen::Index n = 0; n < kLanes; ++n) acc[c][n] = MulAdd(xv[n], MulAdd(xv[n], q, l), acc[c][n]);
    }
  }
}

#if defined(__AVX2__) && defined(__FMA__)
namespace {
// Classes [C0, C0 + NC) of ScoreLinearLanes, each in two registers of 4
// lanes (GCC vectorises the plain loop across the classes instead, with
// shuffles and spills: 5x slower). With the row values, the broadcast
// weight and (WithBad) the two NaN detectors, at most 4 classes fit in
// AVX2's 16 registers, so seven classes take two passes over the lanes
// (the second reads them from L1).
template <int C0, int NC, bool WithBad>
void LinearPass(const double* x, Eigen::Index ld, Eigen::Index F, const double* w, double (&acc)[kMaxClasses][kLanes], double (&bad)[kLanes]) {
  static_assert(kLanes == 8 && C0 + NC <= kMaxClasses && NC <= 4, "two registers per class, 16 in all");
  __m256d a[NC][2];
  for (int c = 0; c < NC; ++c) {
    a[c][0] = _mm256_loadu_pd(acc[C0 + c]);
    a[c][1] = _mm256_loadu_pd(acc[C0 + c] + 4);
  }
  __m256d b0 = _mm256_loadu_pd(bad), b1 = _mm256_loadu_pd(bad + 4);
  const __m256d zero = _mm256_setzero_pd();
  w += C0;
  for (Eigen::Index f = 0; f < F; ++f, x += ld, w += kMaxClasses) {
    __builtin_prefetch(x + 8 * kLanes);
    const __m256d x0 = _mm256_loadu_pd(x), x1 = _mm256_loadu_pd(x + 4);
    if (WithBad) {
      b0 = _mm256_fmadd_pd(x0, zero, b0);
      b1 = _mm256_fmadd_pd(x1, zero, b1);
    }
    for (int c = 0; c < NC; ++c) {
      const __m256d l = _mm256_broadcast_sd(w + c);
      a[c][0] = _mm256_fmadd_pd(x0, l, a[c][0]);
      a[c][1] = _mm256_fmadd_pd(x1, l, a[c][1]);
    }
  }
  for (int c = 0; c < NC; ++c) {
    _mm256_storeu_pd(acc[C0 + c], a[c][0]);
    _mm256_storeu_pd(acc[C0 + c] + 4, a[c][1]);
  }
  if (WithBad) {
    _mm256_storeu_pd(bad, b0);
    _mm256_storeu_pd(bad + 4, b1);
  }
}
}  // namespace
#endif

void ScoreLinearLanes(const double* x, Eigen::Index ld, Eigen::Index F, Eigen::Index classes, const double* w, double (&acc)[kMaxClasses][kLanes],
                      double (&bad)[kLanes]) {
#if defined(__AVX2__) && defined(__FMA__)
  static_assert(kMaxClasses == 7, "the passes below cover classes 0-3 and 4-6 (4-5 for six)");
  LinearPass<0, 4, true>(x, ld, F, w, acc, bad);
  if (classes > 6) {
    LinearPass<4, 3, false>(x, ld, F, w, acc, bad);
  } else if (classes > 4) {
    LinearPass<4, 2, false>(x, ld, F, w, acc, bad);
  }
#else
  for (Eigen::Index f = 0; f < F; ++f, x += ld, w += kMaxClasses) {
    for (Eigen::Index n = 0; n < kLanes; ++n) bad[n] += x[n] * 0.0;
    for (Eigen::Index c = 0; c < std::min(classes, kMaxClasses); ++c) {
      for (Eigen::Index n = 0; n < kLanes; ++n) acc[c][n] = MulAdd(x[n], w[c], acc[c][n]);
    }
  }
#endif
}

#if defined(__AVX2__) && defined(__FMA__)
namespace {
// Four rows at a time, four FAPs at a time: the 4 x 4 block of values
// transposed in registers (a FAP of 4 rows per register), then one
// accumulator per class slot (NC of them) for the 4 rows, weights
// broadcast: the column kernel's shape without copying the rows anywhere.
// Returns the rows done (a multiple of 4).
template <int NC>
Eigen::Index LinearRowBlocks(const double* x, Eigen::Index row_step, Eigen::Index F, Eigen::Index rows, const double* w8, double (&acc)[kMaxClasses][kLanes]) {
  static_assert(NC <= kMaxClasses && NC <= kRowSlots, "a register per class slot");
  const Eigen::Index F4 = F / 4 * 4;
  Eigen::Index n = 0;
  for (; n + 4 <= rows; n += 4) {
    __m256d a[NC];
    for (int c = 0; c < NC; ++c) a[c] = _mm256_loadu_pd(acc[c] + n);
    const double* r0 = x + n * row_step;
    const double* r1 = r0 + row_step;
    const double* r2 = r1 + row_step;
    const double* r3 = r2 + row_step;
    const char* ahead = reinterpret_cast<const char*>(x + (n + 16) * row_step);  // 16 rows on: the stream ran 1.2x faster prefetched
    for (Eigen::Index f = 0; f < F4; f += 4) {
      __builtin_prefetch(ahead + 32 * f);  // the 4 rows' 33 x 8 bytes: two cache lines per step of 4 FAPs
      __builtin_prefetch(ahead + 32 * f + 64);
      const __m256d v0 = _mm256_loadu_pd(r0 + f), v1 = _mm256_loadu_pd(r1 + f), v2 = _mm256_loadu_pd(r2 + f), v3 = _mm256_loadu_pd(r3 + f);
      const __m256d lo01 = _mm256_unpacklo_pd(v0, v1), hi01 = _mm256_unpackhi_pd(v0, v1);
      const __m256d lo23 = _mm256_unpacklo_pd(v2, v3), hi23 = _mm256_unpackhi_pd(v2, v3);
      const __m256d t[4] = {_mm256_permute2f128_pd(lo01, lo23, 0x20), _mm256_permute2f128_pd(hi01, hi23, 0x20),
                            _mm256_permute2f128_pd(lo01, lo23, 0x31), _mm256_permute2f128_pd(hi01, hi23, 0x31)};
      for (int j = 0; j < 4; ++j) {
        const double* w = w8 + (f + j) * kRowSlots;
        for (int c = 0; c < NC; ++c) a[c] = _mm256_fmadd_pd(t[j], _mm256_broadcast_sd(w + c), a[c]);
      }
    }
    for (Eigen::Index f = F4; f < F; ++f) {  // the last FAPs: one FAP of the 4 rows per register
      const __m256d v = _mm256_setr_pd(r0[f], r1[f], r2[f], r3[f]);
      const double* w = w8 + f * kRowSlots;
      for (int c = 0; c < NC; ++c) a[c] = _mm256_fmadd_pd(v, _mm256_broadcast_sd(w + c), a[c]);
    }
    for (int c = 0; c < NC; ++c) _mm256_storeu_pd(acc[c] + n, a[c]);
  }
  return n;
}
}  // namespace
#endif

void ScoreLinearRows(const double* x, Eigen::Index row_step, Eigen::Index F, Eigen::Index rows, Eigen::Index classes, const double* w8,
                     double (&acc)[kMaxClasses][kLanes], double (&bad)[kLanes]) {
  static_assert(kRowSlots == 8 && kMaxClasses <= kRowSlots, "one row's classes in two registers");
  classes = std::min(classes, kMaxClasses);
  Eigen::Index n = 0;
#if defined(__AVX2__) && defined(__FMA__)
  static_assert(kMaxClasses == 7, "six classes (no neutral) or seven");
  n = classes <= 6 ? LinearRowBlocks<6>(x, row_step, F, rows, w8, acc) : LinearRowBlocks<7>(x, row_step, F, rows, w8, acc);
#endif
  for (; n < rows; ++n) {
    const double* xr = x + n * row_step;
    for (Eigen::Index f = 0; f < F; ++f) {
      for (Eigen::Index c = 0; c < classes; ++c) acc[c][n] = MulAdd(xr[f], w8[f * kRowSlots + c], acc[c][n]);
    }
  }
  for (n = 0; n < rows; ++n) {
    for (Eigen::Index c = 0; c < classes; ++c) {
      if (!std::isfinite(acc[c][n])) bad[n] = std::nan("");
    }
  }
}

}  // namespace fapbayes::nb_kernel
