/* rating_cora.c - CORA: corridor method and cross-correlation method (phase, shape, size) with
 * the PDB CORAplus defaults of shared/METRICS.md. The interval rule and the size-rating
 * expression are this project's (the exact CORA 4 ones are not public): docs/analysis.md. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/rating_common.h"
#include "util/errf.h"

occ_cora_def occ_cora_def_default(void)
{
    occ_cora_def d = {
        .a_thres = 0.03,
        .b_thres = 0.075,
        .a_eval = 0.01,
        .b_delta_end = 0.2,
        .i_start = -1,
        .i_end = -1,
        .a0 = 0.05,
        .b0 = 0.5,
        .k = 2,
        .d_min = 0.01,
        .d_max = 0.12,
        .int_min = 0.8,
        .k_v = 10,
        .k_g = 1,
        .k_p = 1,
        .g_v = 0.5,
        .g_g = 0.25,
        .g_p = 0.25,
        .g_1 = 0.5,
        .g_2 = 0.5,
    };
    return d;
}

static int check_def(const occ_cora_def *d, int n, char *err, size_t errlen)
{
    const double all[] = {d->a_thres, d->b_thres, d->a_eval, d->b_delta_end, d->a0,  d->b0,
                          d->k,       d->d_min,   d->d_max,  d->int_min,     d->k_v, d->k_g,
                          d->k_p,     d->g_v,     d->g_g,    d->g_p,         d->g_1, d->g_2};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (!isfinite(all[i]))
            return occ_errf(err, errlen, OCC_RATING_EINVAL, "cora: definition values must be finite");
    if (!(d->a_thres > 0 && d->a_thres <= 1 && d->b_thres > 0 && d->b_thres <= 1))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "cora: a_thres and b_thres must be in (0, 1]");
    if (!(d->a_eval >= 0 && d->b_delta_end >= 0))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "cora: a_eval and b_delta_end must be >= 0");
    int explicit_interval = d->i_start != -1 || d->i_end != -1;
    if (explicit_interval && !(d->i_start >= 0 && d->i_end < n && d->i_end - d->i_start >= 2))
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "cora: interval [%d, %d] must lie in [0, %d] and hold at least 3 samples",
                               d->i_start, d->i_end, n - 1);
    if (!(d->a0 > 0 && d->a0 < d->b0 && d->k > 0))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "cora: need 0 < a0 < b0 and k > 0");
    if (!(d->d_min >= 0 && d->d_min < d->d_max && d->d_max <= 1 && d->int_min > 0 && d->int_min <= 1))
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "cora: need 0 <= d_min < d_max <= 1 and 0 < int_min <= 1");
    if (!(d->k_v > 0 && d->k_g > 0 && d->k_p > 0))
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "cora: the exponents k_v, k_g, k_p must be > 0");
    if (!(d->g_v >= 0 && d->g_g >= 0 && d->g_p >= 0 && d->g_v + d->g_g + d->g_p > 0 && d->g_1 >= 0 &&
          d->g_2 >= 0 && d->g_1 + d->g_2 > 0))
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "cora: weights must be >= 0 with positive sums");
    return 0;
}

/* The interval of evaluation: from the first sample with |T| >= a_thres max|T| to the last
 * with |T| >= b_thres max|T|, then a_eval times its length earlier and b_delta_end times its
 * length later (rounded to whole samples), clipped to the curve. An explicit interval wins. */
static void interval(const double *t, int n, const occ_cora_def *d, int *start, int *end)
{
    if (d->i_start != -1 || d->i_end != -1) {
        *start = d->i_start;
        *end = d->i_end;
        return;
    }
    double ymax = occ_rating_max_abs(t, n);
    int ia = 0, ib = n - 1;
    /* both stop at the largest sample at the latest, which passes either threshold */
    while (fabs(t[ia]) < d->a_thres * ymax)
        ia++;
    while (fabs(t[ib]) < d->b_thres * ymax)
        ib--;
    double len = ib - ia;
    int s = ia - (int)floor(d->a_eval * len + 0.5);
    int e = ib + (int)floor(d->b_delta_end * len + 0.5);
    *start = s < 0 ? 0 : s;
    *end = e > n - 1 ? n - 1 : e;
}

/* sum a b / sqrt(sum a^2 sum b^2) over len samples (0 if either is zero); energies out. */
static double normalised_xcorr(const double *a, const double *b, int len, double *ea, double *eb)
{
    double ab = 0, aa = 0, bb = 0;
    for (int i = 0; i < len; i++) {
        ab += a[i] * b[i];
        aa += a[i] * a[i];
        bb += b[i] * b[i];
    }
    *ea = aa;
    *eb = bb;
    if (aa == 0 || bb == 0)
        return 0;
    double r = ab / sqrt(aa * bb);
    return r > 1 ? 1 : (r < -1 ? -1 : r);
}

/* Cross-correlation at shift m (> 0: c later than t) over the overlap of t[0..N), c[0..N). */
static double xcorr_at(const double *t, const double *c, int N, int m, double *et, double *ec)
{
    int a = m < 0 ? -m : m;
    if (m >= 0)
        return normalised_xcorr(t, c + a, N - a, et, ec);
    return normalised_xcorr(t + a, c, N - a, et, ec);
}

/* Size rating from the signal energies over the shifted overlap: (smaller / larger)^k_v. */
static double size_rating(double et, double ec, double k_v)
{
    if (et == 0 && ec == 0)
        return 1;
    double lo = et < ec ? et : ec, hi = et < ec ? ec : et;
    return pow(lo / hi, k_v);
}

/* Cross-correlation method on the interval t[0..N), c[0..N): shift search up to the first
 * shift at or beyond d_max of the interval (and no further than the overlap int_min allows),
 * candidates 0, +1, -1, +2, ... replaced only when strictly better. */
static void cross_method(const double *t, const double *c, int N, const occ_cora_def *d, occ_cora_result *out)
{
    double L = N - 1; /* interval length in steps */
    int lim_phase = (int)ceil(d->d_max * L - 1e-9);
    int lim_overlap = (int)floor((1 - d->int_min) * N + 1e-9);
    int max_shift = lim_phase < lim_overlap ? lim_phase : lim_overlap;
    double et, ec;
    double best = xcorr_at(t, c, N, 0, &et, &ec);
    int best_m = 0;
    for (int a = 1; a <= max_shift; a++)
        for (int sign = 1; sign >= -1; sign -= 2) {
            double r = xcorr_at(t, c, N, sign * a, &et, &ec);
            if (r > best) {
                best = r;
                best_m = sign * a;
            }
        }
    xcorr_at(t, c, N, best_m, &et, &ec);
    out->shift = best_m;
    out->k_max = best;
    out->energy_ratio = occ_rating_ratio(ec, et);
    /* phase: 1 up to d_min L, 0 from d_max L, ((d_max L - |m|) / ((d_max - d_min) L))^k_p between */
    double dm = abs(best_m), lo = d->d_min * L, hi = d->d_max * L;
    out->phase = dm <= lo ? 1 : (dm >= hi ? 0 : pow((hi - dm) / (hi - lo), d->k_p));
    out->shape = pow((best + 1) / 2, d->k_g);
    out->size = size_rating(et, ec, d->k_v);
    out->cross =
        (d->g_v * out->size + d->g_g * out->shape + d->g_p * out->phase) / (d->g_v + d->g_g + d->g_p);
}

/* Checks, the interval and the cross-correlation method, common to occ_cora and
 * occ_cora_corridor; the caller fills out->corridor and then calls finish(). */
static int prepare(const double *ref, const double *sim, int n, const occ_cora_def *d, occ_cora_result *out,
                   char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (n < 3)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "cora: %d samples (at least 3 needed)", n);
    int st = check_def(d, n, err, errlen);
    if (!st)
        st = occ_rating_check_finite(ref, n, "cora: reference", err, errlen);
    if (!st)
        st = occ_rating_check_finite(sim, n, "cora: simulation", err, errlen);
    if (st)
        return st;
    if (occ_rating_max_abs(ref, n) == 0)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "cora: the reference is zero everywhere");
    interval(ref, n, d, &out->i_start, &out->i_end);
    int N = out->i_end - out->i_start + 1;
    if (N < 3)
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "cora: the interval of evaluation holds %d samples (at least 3 needed)", N);
    if (occ_rating_max_abs(ref + out->i_start, N) == 0)
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "cora: the reference is zero over the interval");
    cross_method(ref + out->i_start, sim + out->i_start, N, d, out);
    return 0;
}

static void finish(const occ_cora_def *d, occ_cora_result *out)
{
    out->cora = (d->g_1 * out->corridor + d->g_2 * out->cross) / (d->g_1 + d->g_2);
}

int occ_cora(const double *ref, const double *sim, int n, const occ_cora_def *def, occ_cora_result *out,
             char *err, size_t errlen)
{
    occ_cora_def d = def ? *def : occ_cora_def_default();
    int st = prepare(ref, sim, n, &d, out, err, errlen);
    if (st)
        return st;
    /* corridor method: half-widths a0, b0 times the reference extremum in the interval */
    int N = out->i_end - out->i_start + 1;
    double ynorm = occ_rating_max_abs(ref + out->i_start, N);
    out->corridor = occ_rating_corridor_symmetric(ref + out->i_start, sim + out->i_start, N, d.a0 * ynorm,
                                                  d.b0 * ynorm, d.k);
    finish(&d, out);
    return 0;
}

int occ_cora_corridor(const occ_corridor *c, const double *sim, const occ_cora_def *def, occ_cora_result *out,
                      char *err, size_t errlen)
{
    occ_cora_def d = def ? *def : occ_cora_def_default();
    memset(out, 0, sizeof *out);
    int st = occ_rating_check_corridor(c, err, errlen);
    if (!st)
        st = prepare(c->center, sim, c->n, &d, out, err, errlen);
    if (st)
        return st;
    out->corridor = occ_rating_corridor_range(c, sim, out->i_start, out->i_end, d.k);
    finish(&d, out);
    return 0;
}
