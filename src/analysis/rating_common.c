/* rating_common.c - grid checks, resampling onto a reference grid, the metric dispatch, and the
 * helpers shared by the rating files. */
#include "analysis/rating_common.h"
#include "util/errf.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int occ_rating_check_finite(const double *x, int n, const char *what, char *err, size_t errlen)
{
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i]))
            return occ_errf(err, errlen, OCC_RATING_EINVAL, "%s: sample %d is not finite", what, i);
        if (fabs(x[i]) > OCC_RATING_MAX_ABS)
            return occ_errf(err, errlen, OCC_RATING_EINVAL,
                                   "%s: sample %d (%g) exceeds %g in magnitude (squares would overflow)", what,
                                   i, x[i], OCC_RATING_MAX_ABS);
    }
    return 0;
}

double occ_rating_max_abs(const double *x, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        if (fabs(x[i]) > m)
            m = fabs(x[i]);
    return m;
}

double occ_rating_interp(const double *t, const double *y, int n, double x, int *seg)
{
    if (x <= t[0])
        return y[0];
    if (x >= t[n - 1])
        return y[n - 1];
    int i = (*seg >= 0 && *seg < n - 1) ? *seg : 0;
    /* walk from the hint to the segment [t[i], t[i+1]] holding x */
    if (t[i] > x)
        i = 0;
    while (i < n - 2 && t[i + 1] < x)
        i++;
    *seg = i;
    double h = t[i + 1] - t[i];
    double u = (x - t[i]) / h;
    return y[i] + u * (y[i + 1] - y[i]);
}

double occ_rating_ramp(double e, double limit, double k)
{
    if (e <= 0)
        return 1;
    if (!(e < limit))
        return 0;
    return pow((limit - e) / limit, k);
}

double occ_rating_corridor_symmetric(const double *t, const double *c, int n, double d_in, double d_out,
                                     double k)
{
    double sum = 0;
    for (int i = 0; i < n; i++) {
        double d = fabs(c[i] - t[i]);
        if (d < d_in)
            sum += 1;
        else if (d < d_out)
            sum += pow((d_out - d) / (d_out - d_in), k);
    }
    return sum / n;
}

double occ_rating_ratio(double num, double den)
{
    if (den > 0)
        return num / den;
    return num == 0 ? 0 : INFINITY;
}

/* ------------------------------------------------------------------ grids */

int occ_rating_check_grid(const double *t, int n, double rel_tol, const char *name, char *err, size_t errlen)
{
    const char *who = name ? name : "time";
    if (n < 2)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "%s: %d samples (at least 2 needed)", who, n);
    int st = occ_rating_check_finite(t, n, who, err, errlen);
    if (st)
        return st;
    for (int i = 1; i < n; i++)
        if (!(t[i] > t[i - 1]))
            return occ_errf(err, errlen, OCC_RATING_EINVAL,
                                   "%s: sample %d: time %.9g is not after %.9g", who, i, t[i], t[i - 1]);
    if (rel_tol <= 0)
        return 0;
    /* uniform: every step within rel_tol of the mean step */
    double mean = (t[n - 1] - t[0]) / (n - 1);
    for (int i = 1; i < n; i++) {
        double h = t[i] - t[i - 1];
        if (fabs(h - mean) > rel_tol * mean)
            return occ_errf(err, errlen, OCC_RATING_EINVAL,
                                   "%s: sample %d: time step %.9g differs from the mean step %.9g by more "
                                   "than %g %% (ratings need a uniform grid)",
                                   who, i, h, mean, 100 * rel_tol);
    }
    return 0;
}

int occ_rating_resample(const occ_time_curve *ref, const occ_time_curve *sim, int *first, int *count, double *out,
                        char *err, size_t errlen)
{
    int st = occ_rating_check_grid(ref->t, ref->n, 0, "reference", err, errlen);
    if (!st)
        st = occ_rating_check_grid(sim->t, sim->n, 0, "simulation", err, errlen);
    if (st)
        return st;
    /* overlap, widened by a part in 1e9 of the reference step so that equal end times printed
     * with rounding still count as shared */
    double slack = 1e-9 * (ref->t[ref->n - 1] - ref->t[0]) / (ref->n - 1);
    double lo = sim->t[0] - slack, hi = sim->t[sim->n - 1] + slack;
    int i0 = 0, i1 = ref->n - 1;
    while (i0 < ref->n && ref->t[i0] < lo)
        i0++;
    while (i1 >= 0 && ref->t[i1] > hi)
        i1--;
    if (i1 - i0 + 1 < 2)
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "the curves overlap in %d reference samples (reference %.9g to %.9g s, "
                               "simulation %.9g to %.9g s; at least 2 needed)",
                               i1 >= i0 ? i1 - i0 + 1 : 0, ref->t[0], ref->t[ref->n - 1], sim->t[0],
                               sim->t[sim->n - 1]);
    int seg = 0;
    for (int i = i0; i <= i1; i++)
        out[i - i0] = occ_rating_interp(sim->t, sim->y, sim->n, ref->t[i], &seg);
    *first = i0;
    *count = i1 - i0 + 1;
    return 0;
}

/* ------------------------------------------------------------------ dispatch */

static const char *const metric_names[] = {"iso18571", "cora", "sprague-geers", "russell"};

const char *occ_rating_metric_name(occ_rating_metric metric)
{
    if ((int)metric < 0 || (int)metric > OCC_METRIC_RUSSELL)
        return "unknown";
    return metric_names[metric];
}

int occ_rating_metric_parse(const char *name)
{
    for (int i = 0; name && i <= OCC_METRIC_RUSSELL; i++)
        if (strcmp(name, metric_names[i]) == 0)
            return i;
    return -1;
}

int occ_rate(occ_rating_metric metric, const occ_rating_defs *defs, const double *ref, const double *sim,
             int n, occ_rating *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    out->metric = metric;
    int st;
    switch (metric) {
    case OCC_METRIC_ISO18571:
        st = occ_iso18571(ref, sim, n, defs ? defs->iso : NULL, &out->iso, err, errlen);
        out->value = out->iso.R;
        return st;
    case OCC_METRIC_CORA:
        st = occ_cora(ref, sim, n, defs ? defs->cora : NULL, &out->cora, err, errlen);
        out->value = out->cora.cora;
        return st;
    case OCC_METRIC_SPRAGUE_GEERS:
        st = occ_sprague_geers(ref, sim, n, &out->sg, err, errlen);
        out->value = out->sg.C;
        return st;
    case OCC_METRIC_RUSSELL:
        st = occ_russell(ref, sim, n, &out->russell, err, errlen);
        out->value = out->russell.RC;
        return st;
    }
    return occ_errf(err, errlen, OCC_RATING_EINVAL, "unknown rating metric %d", (int)metric);
}
