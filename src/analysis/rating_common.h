/* rating_common.h - helpers shared by the rating files (internal to src/analysis/rating_*.c
 * and corridor.c). */
#ifndef OCC_RATING_COMMON_H
#define OCC_RATING_COMMON_H

#include <stddef.h>

#include "util/errf.h"

#include "occusim/rating.h"

#define OCC_RATING_PI 3.14159265358979323846

/* Largest magnitude accepted in a curve: squares and their sums over up to 1e8 samples stay
 * finite in double precision. */
#define OCC_RATING_MAX_ABS 1e150

/* EINVAL with "WHAT: sample I is not finite" (or "... exceeds 1e150 in magnitude") for the first
 * such x[i], else 0. */
int occ_rating_check_finite(const double *x, int n, const char *what, char *err, size_t errlen);

/* Largest |x[i]| over [0, n). */
double occ_rating_max_abs(const double *x, int n);

/* Linear interpolation of (t, y) (n >= 2, t increasing) at x within [t[0], t[n-1]]; x outside
 * is clamped to the end values. *seg is a segment hint (start 0; queries in increasing x are
 * then O(1) on average); it is updated. */
double occ_rating_interp(const double *t, const double *y, int n, double x, int *seg);

/* Score of an error e against its limit: 1 at e <= 0, 0 at e >= limit (or e infinite), else
 * ((limit - e) / limit)^k. */
double occ_rating_ramp(double e, double limit, double k);

/* Symmetric corridor score (ISO/TS 18571 Z, CORA corridor method): the mean over samples of
 * 1 where |c - t| < d_in, 0 where |c - t| >= d_out, ((d_out - |c - t|) / (d_out - d_in))^k
 * between. */
double occ_rating_corridor_symmetric(const double *t, const double *c, int n, double d_in, double d_out,
                                     double k);

/* EINVAL unless the corridor is non-empty with finite bounds ordered outer_lo <= inner_lo <=
 * inner_hi <= outer_hi at every sample (corridor.c). */
int occ_rating_check_corridor(const occ_corridor *c, char *err, size_t errlen);

/* occ_corridor_score over the samples [i0, i1] of a checked corridor only. */
double occ_rating_corridor_range(const occ_corridor *c, const double *sim, int i0, int i1, double k);

/* num / den when den > 0; 0 when both are 0; +inf when only den is 0. */
double occ_rating_ratio(double num, double den);

#endif
