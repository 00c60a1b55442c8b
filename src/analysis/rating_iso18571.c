/* rating_iso18571.c - the ISO/TS 18571 objective rating (corridor, phase, magnitude, slope);
 * definitions as restated in shared/METRICS.md, choices in docs/analysis.md "Ratings". */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/rating_common.h"
#include "util/errf.h"

/* A segment whose variance is below (FLAT_REL * max|curve|)^2 counts as constant: its Pearson
 * correlation is taken as 0. Rounding in the segment means leaves a variance of order
 * (1e-13 max|x|)^2 on constant curves, far below this threshold. */
#define FLAT_REL 1e-9

occ_iso18571_def occ_iso18571_def_default(void)
{
    occ_iso18571_def d = {
        .a0 = 0.05,
        .b0 = 0.5,
        .kz = 2,
        .eps_p = 0.2,
        .kp = 1,
        .eps_m = 0.5,
        .km = 1,
        .eps_s = 2.0,
        .ks = 1,
        .band = 0.1,
        .w_z = 0.4,
        .w_p = 0.2,
        .w_m = 0.2,
        .w_s = 0.2,
    };
    return d;
}

occ_iso18571_grade occ_iso18571_grade_of(double R)
{
    if (R > 0.94)
        return OCC_GRADE_EXCELLENT;
    if (R > 0.80)
        return OCC_GRADE_GOOD;
    if (R > 0.58)
        return OCC_GRADE_FAIR;
    return OCC_GRADE_POOR;
}

const char *occ_iso18571_grade_name(occ_iso18571_grade grade)
{
    static const char *const names[] = {"poor", "fair", "good", "excellent"};
    if ((int)grade < 0 || grade > OCC_GRADE_EXCELLENT)
        return "unknown";
    return names[grade];
}

static int check_def(const occ_iso18571_def *d, char *err, size_t errlen)
{
    const double all[] = {d->a0,    d->b0, d->kz,   d->eps_p, d->kp,  d->eps_m, d->km,
                          d->eps_s, d->ks, d->band, d->w_z,   d->w_p, d->w_m,   d->w_s};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (!isfinite(all[i]))
            return occ_errf(err, errlen, OCC_RATING_EINVAL,
                                   "iso18571: definition values must be finite");
    if (!(d->a0 > 0 && d->a0 < d->b0))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "iso18571: need 0 < a0 < b0 (a0 %g, b0 %g)",
                               d->a0, d->b0);
    if (!(d->kz > 0 && d->kp > 0 && d->km > 0 && d->ks > 0))
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "iso18571: the exponents kz, kp, km, ks must be > 0");
    if (!(d->eps_p >= 0 && d->eps_p < 1))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "iso18571: eps_p must be in [0, 1) (%g)",
                               d->eps_p);
    if (!(d->eps_m > 0 && d->eps_s > 0))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "iso18571: eps_m and eps_s must be > 0");
    if (!(d->band > 0 && d->band <= 1))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "iso18571: band must be in (0, 1] (%g)",
                               d->band);
    if (!(d->w_z >= 0 && d->w_p >= 0 && d->w_m >= 0 && d->w_s >= 0) || d->w_z + d->w_p + d->w_m + d->w_s <= 0)
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "iso18571: weights must be >= 0 with a positive sum");
    return 0;
}

/* ------------------------------------------------------------------ phase */

/* p[0..n]: p[k] = x[0] + ... + x[k-1], for segment means in O(1). */
static void prefix_sums(const double *x, int n, double *p)
{
    p[0] = 0;
    for (int i = 0; i < n; i++)
        p[i + 1] = p[i] + x[i];
}

/* Pearson correlation of a[0..len) and b[0..len) about the given means; 0 if either segment
 * is constant (variance at most flat_a, flat_b). */
static double pearson(const double *a, const double *b, int len, double mean_a, double mean_b, double flat_a,
                      double flat_b)
{
    double sab = 0, saa = 0, sbb = 0;
    for (int i = 0; i < len; i++) {
        double da = a[i] - mean_a, db = b[i] - mean_b;
        sab += da * db;
        saa += da * da;
        sbb += db * db;
    }
    if (saa <= flat_a * len || sbb <= flat_b * len)
        return 0;
    double r = sab / sqrt(saa * sbb);
    return r > 1 ? 1 : (r < -1 ? -1 : r);
}

/* The shift m (|m| <= max_shift) of best correlation. Candidates in the order 0, +1, -1, +2,
 * -2, ...; one replaces the best only if strictly greater, so ties go to the smaller shift and
 * then to C later than T (T[0:N-m] with C[m:N]). pt, pc: prefix sums of t and c. */
static void best_shift(const double *t, const double *c, int n, int max_shift, const double *pt,
                       const double *pc, double flat_t, double flat_c, int *shift, double *rho)
{
    double best = pearson(t, c, n, pt[n] / n, pc[n] / n, flat_t, flat_c);
    int best_m = 0;
    for (int m = 1; m <= max_shift; m++) {
        int len = n - m;
        double r = pearson(t, c + m, len, pt[len] / len, (pc[n] - pc[m]) / len, flat_t, flat_c);
        if (r > best) {
            best = r;
            best_m = m;
        }
        r = pearson(t + m, c, len, (pt[n] - pt[m]) / len, pc[len] / len, flat_t, flat_c);
        if (r > best) {
            best = r;
            best_m = -m;
        }
    }
    *shift = best_m;
    *rho = best;
}

/* ------------------------------------------------------------------ magnitude (DTW) */

/* Step to the predecessor of a cell: 0 (i-1, j), 1 (i, j-1), 2 (i-1, j-1); 2 bits a cell. */
static void dir_set(uint8_t *d, size_t cell, int v)
{
    d[cell >> 2] |= (uint8_t)(v << ((cell & 3) * 2));
}

static int dir_get(const uint8_t *d, size_t cell)
{
    return (d[cell >> 2] >> ((cell & 3) * 2)) & 3;
}

/* Fills row i of the band (slots k = j - (i - w + 1), 0 <= k < 2w - 1) from the previous row:
 * cur[k] = (c_i - t_j)^2 + the least of the predecessors, first minimum in the order
 * (i-1, j), (i, j-1), (i-1, j-1). Slots outside [0, n) hold +inf, as do prev[width] and
 * cur[-1] (sentinels), so no neighbour needs a bounds test. */
static void dtw_row(const double *c, const double *t, int n, int w, int i, const double *prev, double *cur,
                    uint8_t *dir)
{
    int width = 2 * w - 1, base = i - w + 1;
    int jlo = base > 0 ? base : 0, jhi = i + w - 1 < n - 1 ? i + w - 1 : n - 1;
    for (int k = 0; k < jlo - base; k++)
        cur[k] = INFINITY;
    for (int k = jhi - base + 1; k < width; k++)
        cur[k] = INFINITY;
    size_t cell = (size_t)i * (size_t)width;
    for (int j = jlo; j <= jhi; j++) {
        int k = j - base;
        double cost = (c[i] - t[j]) * (c[i] - t[j]);
        /* (i-1, j) sits one slot further in the previous row, (i-1, j-1) in the same slot */
        double best = prev[k + 1];
        int step = 0;
        if (cur[k - 1] < best) {
            best = cur[k - 1];
            step = 1;
        }
        if (prev[k] < best) {
            best = prev[k];
            step = 2;
        }
        cur[k] = cost + (i == 0 && j == 0 ? 0 : best);
        dir_set(dir, cell + (size_t)k, step);
    }
}

/* DTW between c and t (length n, band |i - j| < w): sums of |c_i - t_j| and |t_j| along the
 * optimal path from (0, 0) to (n-1, n-1). Memory: two band rows and 2 bits a band cell. */
static int dtw_sums(const double *c, const double *t, int n, int w, double *sum_diff, double *sum_ref,
                    char *err, size_t errlen)
{
    int width = 2 * w - 1;
    size_t cells = (size_t)n * (size_t)width;
    uint8_t *dir = calloc(cells / 4 + 1, 1);
    double *rows = malloc(2 * ((size_t)width + 2) * sizeof *rows);
    if (!dir || !rows) {
        free(dir);
        free(rows);
        return occ_errf(err, errlen, OCC_RATING_ENOMEM,
                               "iso18571: out of memory for the DTW path (%zu cells)", cells);
    }
    /* each row: a sentinel before slot 0 and one after the last slot */
    double *prev = rows + 1, *cur = rows + width + 3;
    for (int k = -1; k <= width; k++)
        prev[k] = cur[k] = INFINITY;
    for (int i = 0; i < n; i++) {
        dtw_row(c, t, n, w, i, prev, cur, dir);
        double *tmp = prev;
        prev = cur;
        cur = tmp;
    }
    /* walk the stored steps back from the end */
    double sd = 0, sr = 0;
    int i = n - 1, j = n - 1;
    for (;;) {
        sd += fabs(c[i] - t[j]);
        sr += fabs(t[j]);
        if (i == 0 && j == 0)
            break;
        int step = dir_get(dir, (size_t)i * (size_t)width + (size_t)(j - (i - w + 1)));
        if (step != 1)
            i--;
        if (step != 0)
            j--;
    }
    free(dir);
    free(rows);
    *sum_diff = sd;
    *sum_ref = sr;
    return 0;
}

/* ------------------------------------------------------------------ slope */

/* Derivative in samples (the grid step cancels in the slope error): central differences,
 * one-sided at the ends. */
static void differentiate(const double *x, int n, double *d)
{
    if (n == 1) {
        d[0] = 0;
        return;
    }
    d[0] = x[1] - x[0];
    d[n - 1] = x[n - 1] - x[n - 2];
    for (int i = 1; i < n - 1; i++)
        d[i] = 0.5 * (x[i + 1] - x[i - 1]);
}

/* 9-point centred moving average; at the ends the window shrinks symmetrically to 7, 5, 3
 * and 1 points (the first output is the first sample). */
static void smooth9(const double *d, int n, double *s)
{
    for (int i = 0; i < n; i++) {
        int h = i < n - 1 - i ? i : n - 1 - i;
        if (h > 4)
            h = 4;
        double sum = 0;
        for (int j = i - h; j <= i + h; j++)
            sum += d[j];
        s[i] = sum / (2 * h + 1);
    }
}

/* e_S = sum |C' - T'| / sum |T'| of the smoothed derivatives; work holds 4 n doubles. */
static double slope_error(const double *t, const double *c, int n, double *work)
{
    double *dt = work, *dc = work + n, *st = work + 2 * (size_t)n, *sc = work + 3 * (size_t)n;
    differentiate(t, n, dt);
    differentiate(c, n, dc);
    smooth9(dt, n, st);
    smooth9(dc, n, sc);
    double sum_diff = 0, sum_ref = 0;
    for (int i = 0; i < n; i++) {
        sum_diff += fabs(sc[i] - st[i]);
        sum_ref += fabs(st[i]);
    }
    return occ_rating_ratio(sum_diff, sum_ref);
}

/* ------------------------------------------------------------------ the rating */

/* Phase: fills out->shift, rho, EP; work holds 2 (n + 1) doubles. */
static void rate_phase(const double *ref, const double *sim, int n, const occ_iso18571_def *d, double *work,
                       occ_iso18571_result *out)
{
    double *pt = work, *pc = work + n + 1;
    prefix_sums(ref, n, pt);
    prefix_sums(sim, n, pc);
    double ft = FLAT_REL * occ_rating_max_abs(ref, n), fc = FLAT_REL * occ_rating_max_abs(sim, n);
    /* the small addend keeps floor(eps_p N) exact when eps_p N is an integer in rounding */
    int max_shift = (int)floor(d->eps_p * n + 1e-9);
    best_shift(ref, sim, n, max_shift, pt, pc, ft * ft, fc * fc, &out->shift, &out->rho);
    out->EP = occ_rating_ramp(abs(out->shift), d->eps_p * n, d->kp);
}

/* Magnitude and slope on the shifted, truncated overlap. */
static int rate_overlap(const double *ref, const double *sim, int n, const occ_iso18571_def *d, double *work,
                        occ_iso18571_result *out, char *err, size_t errlen)
{
    int m = abs(out->shift), len = n - m;
    const double *t = ref + (out->shift < 0 ? m : 0);
    const double *c = sim + (out->shift > 0 ? m : 0);
    int w = (int)ceil(d->band * len);
    w = w < 1 ? 1 : (w > len ? len : w);
    double sum_diff = 0, sum_ref = 0;
    int st = dtw_sums(c, t, len, w, &sum_diff, &sum_ref, err, errlen);
    if (st)
        return st;
    out->n_overlap = len;
    out->e_m = occ_rating_ratio(sum_diff, sum_ref);
    out->EM = out->e_m == 0 ? 1 : occ_rating_ramp(out->e_m, d->eps_m, d->km);
    out->e_s = slope_error(t, c, len, work);
    out->ES = occ_rating_ramp(out->e_s, d->eps_s, d->ks);
    return 0;
}

int occ_iso18571(const double *ref, const double *sim, int n, const occ_iso18571_def *def,
                 occ_iso18571_result *out, char *err, size_t errlen)
{
    occ_iso18571_def d = def ? *def : occ_iso18571_def_default();
    memset(out, 0, sizeof *out);
    if (n < 2)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "iso18571: %d samples (at least 2 needed)", n);
    int st = check_def(&d, err, errlen);
    if (!st)
        st = occ_rating_check_finite(ref, n, "iso18571: reference", err, errlen);
    if (!st)
        st = occ_rating_check_finite(sim, n, "iso18571: simulation", err, errlen);
    if (st)
        return st;
    double t_norm = occ_rating_max_abs(ref, n);
    if (t_norm == 0)
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "iso18571: the reference is zero everywhere (the corridors scale with its "
                               "largest magnitude)");
    double *work = malloc(4 * ((size_t)n + 1) * sizeof *work);
    if (!work)
        return occ_errf(err, errlen, OCC_RATING_ENOMEM, "iso18571: out of memory");
    out->Z = occ_rating_corridor_symmetric(ref, sim, n, d.a0 * t_norm, d.b0 * t_norm, d.kz);
    rate_phase(ref, sim, n, &d, work, out);
    st = rate_overlap(ref, sim, n, &d, work, out, err, errlen);
    free(work);
    if (st)
        return st;
    /* overall rating, clamped to [0, 1] */
    double R = d.w_z * out->Z + d.w_p * out->EP + d.w_m * out->EM + d.w_s * out->ES;
    out->R = R < 0 ? 0 : (R > 1 ? 1 : R);
    out->grade = occ_iso18571_grade_of(out->R);
    return 0;
}
