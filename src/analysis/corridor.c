/* corridor.c - corridors from per-subject curves (pointwise mean +- SD; arc-length
 * characteristic average and ellipse envelopes after Hartlen and Cronin 2022, without
 * registration), the corridor score, and ratings against each subject. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/rating_common.h"
#include "util/errf.h"

/* Subject grids must be uniform within this fraction of their mean step to be rated. */
#define SUBJECT_GRID_TOL 0.01

/* ------------------------------------------------------------------ corridor objects */

static occ_corridor *corridor_alloc(int n)
{
    occ_corridor *c = calloc(1, sizeof *c);
    double *block = malloc(6 * (size_t)n * sizeof *block);
    if (!c || !block) {
        free(c);
        free(block);
        return NULL;
    }
    c->n = n;
    c->t = block;
    c->center = block + n;
    c->inner_lo = block + 2 * (size_t)n;
    c->inner_hi = block + 3 * (size_t)n;
    c->outer_lo = block + 4 * (size_t)n;
    c->outer_hi = block + 5 * (size_t)n;
    return c;
}

void occ_corridor_free(occ_corridor *c)
{
    if (!c)
        return;
    free(c->t);
    free(c);
}

static int check_k(double k_inner, double k_outer, char *err, size_t errlen)
{
    if (!(isfinite(k_inner) && isfinite(k_outer) && k_inner >= 0 && k_inner <= k_outer))
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "corridor: need 0 <= k_inner <= k_outer (%g, %g)", k_inner, k_outer);
    return 0;
}

/* Every subject is a valid curve whose time range covers [t0, t1]. */
static int check_subjects(const occ_time_curve *s, int k, double t0, double t1, char *err, size_t errlen)
{
    if (k < 2)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "corridor: %d subjects (at least 2 needed)",
                               k);
    char who[48];
    for (int j = 0; j < k; j++) {
        snprintf(who, sizeof who, "subject %d", j);
        int st = occ_rating_check_grid(s[j].t, s[j].n, 0, who, err, errlen);
        if (!st)
            st = occ_rating_check_finite(s[j].y, s[j].n, who, err, errlen);
        if (st)
            return st;
        double slack = 1e-9 * (t1 - t0 > 0 ? t1 - t0 : 1);
        if (s[j].t[0] > t0 + slack || s[j].t[s[j].n - 1] < t1 - slack)
            return occ_errf(
                err, errlen, OCC_RATING_EINVAL,
                "corridor: subject %d covers %.9g to %.9g s, not the grid's %.9g to %.9g s", j, s[j].t[0],
                s[j].t[s[j].n - 1], t0, t1);
    }
    return 0;
}

/* ------------------------------------------------------------------ pointwise mean +- SD */

/* Mean and sample SD (divisor k - 1) of v[0..k). */
static void mean_sd(const double *v, int k, double *mean, double *sd)
{
    double m = 0, q = 0;
    for (int j = 0; j < k; j++)
        m += v[j];
    m /= k;
    for (int j = 0; j < k; j++)
        q += (v[j] - m) * (v[j] - m);
    *mean = m;
    *sd = k > 1 ? sqrt(q / (k - 1)) : 0;
}

occ_corridor *occ_corridor_mean_sd_create(const occ_time_curve *subjects, int k, const double *t, int n,
                                          double k_inner, double k_outer, char *err, size_t errlen)
{
    if (occ_rating_check_grid(t, n, 0, "corridor grid", err, errlen) ||
        check_k(k_inner, k_outer, err, errlen) || check_subjects(subjects, k, t[0], t[n - 1], err, errlen))
        return NULL;
    occ_corridor *c = corridor_alloc(n);
    double *v = malloc((size_t)k * sizeof *v);
    int *seg = calloc((size_t)k, sizeof *seg);
    if (!c || !v || !seg) {
        occ_corridor_free(c);
        free(v);
        free(seg);
        occ_errf(err, errlen, OCC_RATING_ENOMEM, "corridor: out of memory");
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < k; j++)
            v[j] = occ_rating_interp(subjects[j].t, subjects[j].y, subjects[j].n, t[i], &seg[j]);
        double m, sd;
        mean_sd(v, k, &m, &sd);
        c->t[i] = t[i];
        c->center[i] = m;
        c->inner_lo[i] = m - k_inner * sd;
        c->inner_hi[i] = m + k_inner * sd;
        c->outer_lo[i] = m - k_outer * sd;
        c->outer_hi[i] = m + k_outer * sd;
    }
    free(v);
    free(seg);
    return c;
}

/* ------------------------------------------------------------------ corridor score */

/* 1 inside [ilo, ihi], 0 outside [olo, ohi], the power ramp between on the sample's side. */
static double sample_score(double y, double ilo, double ihi, double olo, double ohi, double k)
{
    if (y >= ilo && y <= ihi)
        return 1;
    if (y > ihi)
        return y >= ohi ? 0 : pow((ohi - y) / (ohi - ihi), k);
    return y <= olo ? 0 : pow((y - olo) / (ilo - olo), k);
}

double occ_rating_corridor_range(const occ_corridor *c, const double *sim, int i0, int i1, double k)
{
    double sum = 0;
    for (int i = i0; i <= i1; i++)
        sum += sample_score(sim[i], c->inner_lo[i], c->inner_hi[i], c->outer_lo[i], c->outer_hi[i], k);
    return sum / (i1 - i0 + 1);
}

int occ_rating_check_corridor(const occ_corridor *c, char *err, size_t errlen)
{
    if (!c || c->n < 1 || !c->t || !c->center || !c->inner_lo || !c->inner_hi || !c->outer_lo || !c->outer_hi)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "corridor: empty corridor");
    for (int i = 0; i < c->n; i++) {
        double b[4] = {c->outer_lo[i], c->inner_lo[i], c->inner_hi[i], c->outer_hi[i]};
        if (!(isfinite(b[0]) && isfinite(b[3]) && isfinite(c->center[i]) && b[0] <= b[1] && b[1] <= b[2] &&
              b[2] <= b[3]))
            return occ_errf(err, errlen, OCC_RATING_EINVAL,
                                   "corridor: sample %d: bounds must be finite with outer_lo <= inner_lo <= "
                                   "inner_hi <= outer_hi",
                                   i);
    }
    return 0;
}

int occ_corridor_score(const occ_corridor *c, const double *sim, double exponent, double *score, char *err,
                       size_t errlen)
{
    *score = 0;
    int st = occ_rating_check_corridor(c, err, errlen);
    if (!st)
        st = occ_rating_check_finite(sim, c->n, "corridor score: simulation", err, errlen);
    if (st)
        return st;
    if (!(exponent > 0 && isfinite(exponent)))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "corridor score: exponent must be > 0 (%g)",
                               exponent);
    *score = occ_rating_corridor_range(c, sim, 0, c->n - 1, exponent);
    return 0;
}

/* ------------------------------------------------------------------ arc-length average */

occ_arcgen_def occ_arcgen_def_default(void)
{
    occ_arcgen_def d = {.n_points = 250};
    return d;
}

void occ_arcgen_free(occ_arcgen *a)
{
    if (!a)
        return;
    free(a->x);
    free(a);
}

static occ_arcgen *arcgen_alloc(int n)
{
    occ_arcgen *a = calloc(1, sizeof *a);
    double *block = malloc(4 * (size_t)n * sizeof *block);
    if (!a || !block) {
        free(a);
        free(block);
        return NULL;
    }
    a->n = n;
    a->x = block;
    a->y = block + n;
    a->sd_x = block + 2 * (size_t)n;
    a->sd_y = block + 3 * (size_t)n;
    return a;
}

/* Mean bounding box extents (x and y) of the subjects: mean of maxima minus mean of minima. */
static void mean_extent(const occ_time_curve *s, int k, double *ex, double *ey)
{
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    for (int j = 0; j < k; j++) {
        double a = s[j].t[0], b = a, c = s[j].y[0], d = c;
        for (int i = 1; i < s[j].n; i++) {
            a = fmin(a, s[j].t[i]);
            b = fmax(b, s[j].t[i]);
            c = fmin(c, s[j].y[i]);
            d = fmax(d, s[j].y[i]);
        }
        x0 += a;
        x1 += b;
        y0 += c;
        y1 += d;
    }
    *ex = (x1 - x0) / k;
    *ey = (y1 - y0) / k;
}

/* Resamples curve s at P positions equally spaced in normalised arc length (x scaled by 1/ex,
 * y by 1/ey for the length); xs, ys receive the points in the curve's own units; work holds
 * s->n doubles. Fails (returns 1) if the curve has no length. */
static int arc_resample(const occ_time_curve *s, double ex, double ey, int P, double *xs, double *ys, double *work)
{
    double *cum = work;
    cum[0] = 0;
    for (int i = 1; i < s->n; i++)
        cum[i] = cum[i - 1] + hypot((s->t[i] - s->t[i - 1]) / ex, (s->y[i] - s->y[i - 1]) / ey);
    double total = cum[s->n - 1];
    if (!(total > 0))
        return 1;
    int i = 0;
    for (int p = 0; p < P; p++) {
        double u = total * p / (P - 1);
        /* segment [cum[i], cum[i+1]] with a positive length holding u */
        while (i < s->n - 2 && (cum[i + 1] < u || cum[i + 1] == cum[i]))
            i++;
        double h = cum[i + 1] - cum[i];
        double w = h > 0 ? (u - cum[i]) / h : 0;
        w = w < 0 ? 0 : (w > 1 ? 1 : w);
        xs[p] = s->t[i] + w * (s->t[i + 1] - s->t[i]);
        ys[p] = s->y[i] + w * (s->y[i + 1] - s->y[i]);
    }
    return 0;
}

/* Mean and sample SD over subjects at every position; pts holds k rows of P x then k rows of P y. */
static void arc_statistics(const double *pts, int k, int P, double *v, occ_arcgen *a)
{
    for (int p = 0; p < P; p++) {
        for (int j = 0; j < k; j++)
            v[j] = pts[(size_t)j * P + p];
        mean_sd(v, k, &a->x[p], &a->sd_x[p]);
        for (int j = 0; j < k; j++)
            v[j] = pts[((size_t)k + j) * P + p];
        mean_sd(v, k, &a->y[p], &a->sd_y[p]);
    }
}

static int check_arc_input(const occ_time_curve *s, int k, int P, char *err, size_t errlen)
{
    if (P < 2)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "arcgen: n_points must be >= 2 (%d)", P);
    if (k < 2)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "arcgen: %d subjects (at least 2 needed)", k);
    char who[48];
    for (int j = 0; j < k; j++) {
        snprintf(who, sizeof who, "arcgen: subject %d", j);
        if (s[j].n < 2)
            return occ_errf(err, errlen, OCC_RATING_EINVAL, "%s: %d samples (at least 2 needed)", who,
                                   s[j].n);
        int st = occ_rating_check_finite(s[j].t, s[j].n, who, err, errlen);
        if (!st)
            st = occ_rating_check_finite(s[j].y, s[j].n, who, err, errlen);
        if (st)
            return st;
    }
    return 0;
}

occ_arcgen *occ_arcgen_create(const occ_time_curve *subjects, int k, const occ_arcgen_def *def, char *err,
                              size_t errlen)
{
    occ_arcgen_def d = def ? *def : occ_arcgen_def_default();
    int P = d.n_points;
    if (check_arc_input(subjects, k, P, err, errlen))
        return NULL;
    double ex, ey;
    mean_extent(subjects, k, &ex, &ey);
    if (!(ex > 0 && ey > 0)) {
        occ_errf(err, errlen, OCC_RATING_EINVAL, "arcgen: the subjects have no extent in %s",
                        ex > 0 ? "y" : "time");
        return NULL;
    }
    int max_n = 0;
    for (int j = 0; j < k; j++)
        max_n = subjects[j].n > max_n ? subjects[j].n : max_n;
    occ_arcgen *a = arcgen_alloc(P);
    double *pts = malloc(2 * (size_t)k * P * sizeof *pts);
    double *work = malloc(((size_t)max_n + k) * sizeof *work);
    int st = (!a || !pts || !work) ? OCC_RATING_ENOMEM : 0;
    if (st)
        occ_errf(err, errlen, st, "arcgen: out of memory");
    for (int j = 0; j < k && !st; j++)
        if (arc_resample(&subjects[j], ex, ey, P, pts + (size_t)j * P, pts + ((size_t)k + j) * P, work))
            st = occ_errf(err, errlen, OCC_RATING_EINVAL, "arcgen: subject %d has no arc length", j);
    if (!st)
        arc_statistics(pts, k, P, work, a);
    free(pts);
    free(work);
    if (st) {
        occ_arcgen_free(a);
        return NULL;
    }
    return a;
}

/* ------------------------------------------------------------------ ellipse envelope */

static void widen(double *lo, double *hi, int i, double bottom, double top)
{
    if (bottom < lo[i])
        lo[i] = bottom;
    if (top > hi[i])
        hi[i] = top;
}

/* Ellipse p (centre x, y; semi-axes ax, by) at every grid time it spans. */
static void add_ellipse(const occ_arcgen *a, int p, double k_sd, const double *t, int n, double *lo,
                        double *hi)
{
    double ax = k_sd * a->sd_x[p], by = k_sd * a->sd_y[p];
    if (!(ax > 0))
        return; /* a vertical segment: covered by the swept region below */
    for (int i = 0; i < n; i++) {
        double u = (t[i] - a->x[p]) / ax;
        if (u < -1 || u > 1)
            continue;
        double h = by * sqrt(1 - u * u);
        widen(lo, hi, i, a->y[p] - h, a->y[p] + h);
    }
}

/* Between positions p and p + 1: the tops (y + by) and bottoms (y - by) joined by straight
 * lines, which is where the ellipses' highest and lowest points move when the ellipse is
 * interpolated linearly from one position to the next. */
static void add_sweep(const occ_arcgen *a, int p, double k_sd, const double *t, int n, double *lo, double *hi)
{
    double x0 = a->x[p], x1 = a->x[p + 1];
    double b0 = k_sd * a->sd_y[p], b1 = k_sd * a->sd_y[p + 1];
    double xa = fmin(x0, x1), xb = fmax(x0, x1);
    for (int i = 0; i < n; i++) {
        if (t[i] < xa || t[i] > xb)
            continue;
        double w = x1 != x0 ? (t[i] - x0) / (x1 - x0) : 0;
        double yc = a->y[p] + w * (a->y[p + 1] - a->y[p]);
        double b = b0 + w * (b1 - b0);
        widen(lo, hi, i, yc - b, yc + b);
        if (x1 == x0) /* a vertical step: both ends at this time */
            widen(lo, hi, i, a->y[p + 1] - b1, a->y[p + 1] + b1);
    }
}

int occ_arcgen_envelope(const occ_arcgen *a, double k_sd, const double *t, int n, double *lo, double *hi,
                        char *err, size_t errlen)
{
    if (!(isfinite(k_sd) && k_sd >= 0))
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "arcgen envelope: k_sd must be >= 0 (%g)",
                               k_sd);
    if (n < 1)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "arcgen envelope: empty grid");
    int st = occ_rating_check_finite(t, n, "arcgen envelope: grid", err, errlen);
    if (st)
        return st;
    for (int i = 0; i < n; i++) {
        lo[i] = INFINITY;
        hi[i] = -INFINITY;
    }
    for (int p = 0; p < a->n; p++)
        add_ellipse(a, p, k_sd, t, n, lo, hi);
    for (int p = 0; p + 1 < a->n; p++)
        add_sweep(a, p, k_sd, t, n, lo, hi);
    for (int i = 0; i < n; i++)
        if (lo[i] > hi[i])
            return occ_errf(err, errlen, OCC_RATING_EINVAL,
                                   "arcgen envelope: time %.9g is outside the corridor's extent", t[i]);
    return 0;
}

/* The characteristic average at times t (which lie within its time range), skipping repeated
 * times; fails if the average goes back in time. */
static int average_at(const occ_arcgen *a, const double *t, int n, double *out, char *err, size_t errlen)
{
    for (int p = 0; p + 1 < a->n; p++)
        if (a->x[p + 1] < a->x[p])
            return occ_errf(
                err, errlen, OCC_RATING_EINVAL,
                "arcgen corridor: the characteristic average goes back in time at position %d "
                "(not a time history)",
                p + 1);
    int p = 0;
    for (int i = 0; i < n; i++) {
        if (t[i] < a->x[0] || t[i] > a->x[a->n - 1])
            return occ_errf(err, errlen, OCC_RATING_EINVAL,
                                   "arcgen corridor: time %.9g is outside the average's %.9g to %.9g s", t[i],
                                   a->x[0], a->x[a->n - 1]);
        if (i > 0 && t[i] < t[i - 1])
            p = 0;
        /* the first segment [x_p, x_p+1] of positive length reaching t */
        while (p < a->n - 2 && (a->x[p + 1] < t[i] || a->x[p + 1] == a->x[p]))
            p++;
        double h = a->x[p + 1] - a->x[p];
        double w = h > 0 ? (t[i] - a->x[p]) / h : 0;
        w = w < 0 ? 0 : (w > 1 ? 1 : w);
        out[i] = a->y[p] + w * (a->y[p + 1] - a->y[p]);
    }
    return 0;
}

occ_corridor *occ_corridor_arcgen_create(const occ_arcgen *a, const double *t, int n, double k_inner,
                                         double k_outer, char *err, size_t errlen)
{
    if (check_k(k_inner, k_outer, err, errlen) ||
        occ_rating_check_grid(t, n, 0, "corridor grid", err, errlen))
        return NULL;
    occ_corridor *c = corridor_alloc(n);
    if (!c) {
        occ_errf(err, errlen, OCC_RATING_ENOMEM, "arcgen corridor: out of memory");
        return NULL;
    }
    memcpy(c->t, t, (size_t)n * sizeof *t);
    if (average_at(a, t, n, c->center, err, errlen) ||
        occ_arcgen_envelope(a, k_inner, t, n, c->inner_lo, c->inner_hi, err, errlen) ||
        occ_arcgen_envelope(a, k_outer, t, n, c->outer_lo, c->outer_hi, err, errlen)) {
        occ_corridor_free(c);
        return NULL;
    }
    /* guard the ordering against rounding (the regions are nested by construction) */
    for (int i = 0; i < n; i++) {
        c->inner_lo[i] = fmin(c->inner_lo[i], c->center[i]);
        c->inner_hi[i] = fmax(c->inner_hi[i], c->center[i]);
        c->outer_lo[i] = fmin(c->outer_lo[i], c->inner_lo[i]);
        c->outer_hi[i] = fmax(c->outer_hi[i], c->inner_hi[i]);
    }
    return c;
}

/* ------------------------------------------------------------------ ratings against subjects */

static void summarise(const occ_rating *r, int k, occ_rating_summary *s)
{
    s->n = k;
    s->min = s->max = r[0].value;
    double sum = 0;
    for (int j = 0; j < k; j++) {
        sum += r[j].value;
        s->min = fmin(s->min, r[j].value);
        s->max = fmax(s->max, r[j].value);
    }
    s->mean = sum / k;
    double q = 0;
    for (int j = 0; j < k; j++)
        q += (r[j].value - s->mean) * (r[j].value - s->mean);
    s->sd = k > 1 ? sqrt(q / (k - 1)) : 0;
}

/* sim on subject s's grid (uniform within SUBJECT_GRID_TOL), rated; buf holds s->n doubles. */
static int rate_one(occ_rating_metric metric, const occ_rating_defs *defs, const occ_time_curve *sim,
                    const occ_time_curve *s, int j, double *buf, occ_rating *r, char *err, size_t errlen)
{
    char who[48];
    snprintf(who, sizeof who, "subject %d", j);
    int first, count;
    int st = occ_rating_check_grid(s->t, s->n, SUBJECT_GRID_TOL, who, err, errlen);
    if (!st)
        st = occ_rating_check_finite(s->y, s->n, who, err, errlen);
    if (!st)
        st = occ_rating_resample(s, sim, &first, &count, buf, err, errlen);
    if (!st)
        st = occ_rate(metric, defs, s->y + first, buf, count, r, err, errlen);
    if (st && err && errlen) {
        /* prefix the subject to the message */
        char tmp[512];
        snprintf(tmp, sizeof tmp, "%s", err);
        if (strncmp(tmp, who, strlen(who)) != 0)
            snprintf(err, errlen, "%s: %s", who, tmp);
    }
    return st;
}

int occ_rate_subjects(occ_rating_metric metric, const occ_rating_defs *defs, const occ_time_curve *sim,
                      const occ_time_curve *subjects, int k, occ_rating *per_subject, occ_rating_summary *summary,
                      char *err, size_t errlen)
{
    if (k < 1)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "rate subjects: no subjects");
    int max_n = 0;
    for (int j = 0; j < k; j++)
        max_n = subjects[j].n > max_n ? subjects[j].n : max_n;
    double *buf = malloc((max_n > 0 ? (size_t)max_n : 1) * sizeof *buf);
    occ_rating *r = malloc((size_t)k * sizeof *r);
    if (!buf || !r) {
        free(buf);
        free(r);
        return occ_errf(err, errlen, OCC_RATING_ENOMEM, "rate subjects: out of memory");
    }
    int st = 0;
    for (int j = 0; j < k && !st; j++)
        st = rate_one(metric, defs, sim, &subjects[j], j, buf, &r[j], err, errlen);
    if (!st && per_subject)
        memcpy(per_subject, r, (size_t)k * sizeof *r);
    if (!st && summary)
        summarise(r, k, summary);
    free(buf);
    free(r);
    return st;
}
