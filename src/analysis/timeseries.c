/* timeseries.c - resampling, derivatives, integrals, peaks and CSV input; see
 * occusim/analysis.h.
 *
 * The cubic is the not-a-knot spline (de Boor; MATLAB's `spline`): third derivative
 * continuous at the second and the last but one knot, so that a cubic polynomial is
 * reproduced exactly. It is solved for the knot slopes s_i with a tridiagonal system
 * (Thomas algorithm; the leading minors are positive, so no pivoting is needed) and
 * evaluated in Hermite form. */
#include "analysis/an_common.h"

#include "util/csv_table.h"
#include "util/errf.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- grids ---- */

int occ_grid_count(double t_start, double t_end, double dt)
{
    if (!(dt > 0) || !isfinite(dt) || !isfinite(t_start) || !isfinite(t_end) || t_end < t_start)
        return 0;
    double span = t_end - t_start;
    double k = floor(span / dt + 1e-9 * (span / dt > 1 ? span / dt : 1));
    if (k > 2e9)
        return 0;
    return (int)k + 1;
}

static int check_times(const double *t, int n, const char *what, char *err, size_t errlen)
{
    if (!t)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "%s: no times", what);
    for (int i = 0; i < n; i++) {
        if (!isfinite(t[i]))
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "%s: time %d is not finite", what, i);
        if (i > 0 && !(t[i] > t[i - 1]))
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                               "%s: sample %d: time %.17g is not after %.17g", what, i, t[i], t[i - 1]);
    }
    return 0;
}

int occ_uniform_step(const double *t, int n, double rel_tol, double *dt, char *err, size_t errlen)
{
    if (n < 2)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "uniform step: need 2 samples, got %d", n);
    int rc = check_times(t, n, "uniform step", err, errlen);
    if (rc)
        return rc;
    double mean = (t[n - 1] - t[0]) / (n - 1);
    for (int i = 1; i < n; i++) {
        double h = t[i] - t[i - 1];
        if (fabs(h - mean) > rel_tol * mean)
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                               "uniform step: step %d (%.9g s) differs from the mean step %.9g s by more than %g",
                               i, h, mean, rel_tol);
    }
    if (dt)
        *dt = mean;
    return 0;
}

/* ---- resampling ---- */

/* Knot slopes of the not-a-knot spline through (t, x), n >= 4, into s; w is 2n scratch. */
static void notaknot_slopes(const double *t, const double *x, int n, double *s, double *w)
{
    double *c = w, *r = w + n; /* modified super-diagonal and right-hand side */
    /* row 0: h1 s0 + (h0 + h1) s1 = ((h0 + 2 x20) h1 d0 + h0^2 d1) / x20 */
    double h0 = t[1] - t[0], h1 = t[2] - t[1], x20 = t[2] - t[0];
    double d0 = (x[1] - x[0]) / h0, d1 = (x[2] - x[1]) / h1;
    double diag = h1, sup = x20, rhs = ((h0 + 2 * x20) * h1 * d0 + h0 * h0 * d1) / x20;
    c[0] = sup / diag;
    r[0] = rhs / diag;
    /* interior rows: h_i s_{i-1} + 2 (h_{i-1} + h_i) s_i + h_{i-1} s_{i+1} = 3 (h_i d_{i-1} + h_{i-1} d_i) */
    for (int i = 1; i < n - 1; i++) {
        double hl = t[i] - t[i - 1], hr = t[i + 1] - t[i];
        double dl = (x[i] - x[i - 1]) / hl, dr = (x[i + 1] - x[i]) / hr;
        double sub = hr;
        diag = 2 * (hl + hr) - sub * c[i - 1];
        c[i] = hl / diag;
        r[i] = (3 * (hr * dl + hl * dr) - sub * r[i - 1]) / diag;
    }
    /* last row (the mirror of row 0): xn s_{n-2} + h_{n-3} s_{n-1}
       = (h_{n-2}^2 d_{n-3} + (2 xn + h_{n-2}) h_{n-3} d_{n-2}) / xn, xn = t_{n-1} - t_{n-3} */
    double ha = t[n - 2] - t[n - 3], hb = t[n - 1] - t[n - 2], xn = t[n - 1] - t[n - 3];
    double da = (x[n - 2] - x[n - 3]) / ha, db = (x[n - 1] - x[n - 2]) / hb;
    double sub = xn;
    diag = ha - sub * c[n - 2];
    rhs = (hb * hb * da + (2 * xn + hb) * ha * db) / xn;
    s[n - 1] = (rhs - sub * r[n - 2]) / diag;
    for (int i = n - 2; i >= 0; i--)
        s[i] = r[i] - c[i] * s[i + 1];
}

/* Slopes of the parabola through three points, at each of them. */
static void parabola_slopes(const double *t, const double *x, double *s)
{
    double h0 = t[1] - t[0], h1 = t[2] - t[1];
    double d0 = (x[1] - x[0]) / h0, d1 = (x[2] - x[1]) / h1;
    double c2 = (d1 - d0) / (h0 + h1); /* the parabola's second divided difference */
    s[0] = d0 - c2 * h0;
    s[1] = d0 + c2 * h0;
    s[2] = d1 + c2 * h1;
}

/* Cubic Hermite on [t0, t1] with values x0, x1 and slopes s0, s1 at u in [t0, t1]. */
static double hermite(double t0, double t1, double x0, double x1, double s0, double s1, double u)
{
    double h = t1 - t0, v = (u - t0) / h;
    double v2 = v * v, v3 = v2 * v;
    return (2 * v3 - 3 * v2 + 1) * x0 + (v3 - 2 * v2 + v) * h * s0 + (-2 * v3 + 3 * v2) * x1 +
           (v3 - v2) * h * s1;
}

int occ_resample(const double *t, const double *x, int n, double t0, double dt, int m,
                 occ_interp method, double *out, char *err, size_t errlen)
{
    if (n < 2)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "resample: need 2 samples, got %d", n);
    if (m < 1 || !out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "resample: need an output of >= 1 point (got %d)", m);
    if (method != OCC_INTERP_LINEAR && method != OCC_INTERP_CUBIC)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "resample: unknown method %d", (int)method);
    int rc = check_times(t, n, "resample", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "resample", err, errlen);
    if (rc)
        return rc;
    if (!isfinite(t0) || !isfinite(dt) || (m > 1 && !(dt > 0)))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "resample: bad grid t0 = %g, dt = %g", t0, dt);
    /* the grid must stay inside the samples (a 1e-9 of the span is tolerated and clamped) */
    double slack = 1e-9 * (t[n - 1] - t[0]);
    double g_last = t0 + (m - 1) * dt;
    if (t0 < t[0] - slack || g_last > t[n - 1] + slack)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "resample: grid [%.9g, %.9g] s extends beyond the samples [%.9g, %.9g] s",
                           t0, g_last, t[0], t[n - 1]);

    double *s = NULL;
    if (method == OCC_INTERP_CUBIC && n >= 3) {
        s = malloc((size_t)3 * n * sizeof *s);
        if (!s)
            return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "resample: out of memory (%d samples)", n);
        if (n == 3)
            parabola_slopes(t, x, s);
        else
            notaknot_slopes(t, x, n, s, s + n);
    }
    /* one forward walk over the segments: the grid is increasing */
    int seg = 0;
    for (int k = 0; k < m; k++) {
        double u = t0 + k * dt;
        if (u < t[0])
            u = t[0];
        if (u > t[n - 1])
            u = t[n - 1];
        while (seg < n - 2 && u > t[seg + 1])
            seg++;
        if (s)
            out[k] = hermite(t[seg], t[seg + 1], x[seg], x[seg + 1], s[seg], s[seg + 1], u);
        else
            out[k] = x[seg] + (u - t[seg]) / (t[seg + 1] - t[seg]) * (x[seg + 1] - x[seg]);
    }
    free(s);
    return 0;
}

/* ---- derivatives and integrals ---- */

int occ_derivative(const double *x, int n, double dt, double *out, char *err, size_t errlen)
{
    if (n < 2 || !x || !out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "derivative: need 2 samples, got %d", n);
    int rc = occ_an_check_dt(dt, "derivative", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "derivative", err, errlen);
    if (rc)
        return rc;
    if (n == 2) {
        out[0] = out[1] = (x[1] - x[0]) / dt;
        return 0;
    }
    for (int i = 1; i < n - 1; i++)
        out[i] = (x[i + 1] - x[i - 1]) / (2 * dt);
    /* second-order one-sided differences keep the ends as accurate as the interior */
    out[0] = (-3 * x[0] + 4 * x[1] - x[2]) / (2 * dt);
    out[n - 1] = (3 * x[n - 1] - 4 * x[n - 2] + x[n - 3]) / (2 * dt);
    return 0;
}

int occ_integrate(const double *x, int n, double dt, double y0, double *out, char *err, size_t errlen)
{
    if (n < 1 || !x || !out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "integrate: need 1 sample, got %d", n);
    int rc = occ_an_check_dt(dt, "integrate", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "integrate", err, errlen);
    if (!rc && !isfinite(y0))
        rc = occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "integrate: initial value is not finite");
    if (rc)
        return rc;
    double prev = x[0], acc = y0; /* keep x[i-1] before out[i] overwrites it (in place) */
    out[0] = y0;
    for (int i = 1; i < n; i++) {
        double cur = x[i];
        acc += 0.5 * dt * (prev + cur);
        out[i] = acc;
        prev = cur;
    }
    return 0;
}

double occ_trapz(const double *x, int n, double dt)
{
    if (n < 1 || !x || !(dt > 0) || !isfinite(dt))
        return NAN;
    double s = 0;
    for (int i = 1; i < n; i++)
        s += x[i - 1] + x[i];
    return 0.5 * dt * s;
}

/* ---- peaks ---- */

int occ_find_peak(const double *x, int n, double t0, double dt, occ_peak_kind kind, int refine,
                  occ_peak *out, char *err, size_t errlen)
{
    if (n < 1 || !x || !out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "peak: need 1 sample, got %d", n);
    if (kind != OCC_PEAK_ABS && kind != OCC_PEAK_MAX && kind != OCC_PEAK_MIN)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "peak: unknown kind %d", (int)kind);
    int rc = occ_an_check_dt(dt, "peak", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "peak", err, errlen);
    if (!rc && !isfinite(t0))
        rc = occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "peak: start time is not finite");
    if (rc)
        return rc;
    /* the extreme in the sense of `kind`, as a maximum of sign * x */
    int best = 0;
    double bv = kind == OCC_PEAK_MIN ? -x[0] : kind == OCC_PEAK_ABS ? fabs(x[0]) : x[0];
    for (int i = 1; i < n; i++) {
        double v = kind == OCC_PEAK_MIN ? -x[i] : kind == OCC_PEAK_ABS ? fabs(x[i]) : x[i];
        if (v > bv) {
            bv = v;
            best = i;
        }
    }
    out->index = best;
    out->value = x[best];
    out->time = t0 + best * dt;
    if (!refine || best == 0 || best == n - 1)
        return 0;
    /* parabola through the three samples in the peak's own sign, vertex offset in samples */
    double sg = kind == OCC_PEAK_MIN ? -1 : kind == OCC_PEAK_MAX ? 1 : (x[best] < 0 ? -1 : 1);
    double ym = sg * x[best - 1], y0 = sg * x[best], yp = sg * x[best + 1];
    double curv = ym - 2 * y0 + yp;
    if (!(curv < 0))
        return 0;
    double d = 0.5 * (ym - yp) / curv;
    if (d > 0.5)
        d = 0.5;
    if (d < -0.5)
        d = -0.5;
    out->value = sg * (y0 - 0.25 * (ym - yp) * d);
    out->time = t0 + (best + d) * dt;
    return 0;
}

/* ---- CSV input ---- */

void occ_series_free(occ_series *s)
{
    if (!s)
        return;
    if (s->x)
        for (int c = 0; c < s->n_cols; c++)
            free(s->x[c]);
    free(s->x);
    free(s->t);
    memset(s, 0, sizeof *s);
}

int occ_series_read_csv(const char *path, const char *time_column, const char *const *columns,
                        int n_cols, double time_units, occ_series *out, char *err, size_t errlen)
{
    if (!out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "read csv: no output");
    memset(out, 0, sizeof *out);
    if (!path || n_cols < 0 || (n_cols > 0 && !columns))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "read csv: no file or columns given");
    if (!(time_units > 0) || !isfinite(time_units))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "%s: time_units must be > 0 (got %g)", path, time_units);
    occ_csv_table *tab = occ_csv_read(path, err, errlen);
    if (!tab)
        return OCC_ANALYSIS_EIO;
    int tc = time_column ? occ_csv_column(tab, time_column) : 0;
    if (tc < 0) {
        occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "%s: time column '%s' not found", path, time_column);
        occ_csv_free(tab);
        return OCC_ANALYSIS_EINVAL;
    }
    int rc = 0;
    int n = tab->n_rows;
    out->n = n;
    out->t = malloc((size_t)n * sizeof *out->t);
    out->x = calloc(n_cols > 0 ? (size_t)n_cols : 1, sizeof *out->x);
    if (!out->t || !out->x)
        rc = occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "%s: out of memory", path);
    for (int i = 0; !rc && i < n; i++)
        out->t[i] = tab->cols[tc][i] * time_units;
    for (int c = 0; !rc && c < n_cols; c++) {
        int k = columns[c] ? occ_csv_column(tab, columns[c]) : -1;
        if (k < 0) {
            rc = occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "%s: column '%s' not found", path,
                             columns[c] ? columns[c] : "(null)");
            break;
        }
        out->x[c] = malloc((size_t)n * sizeof **out->x);
        out->n_cols = c + 1;
        if (!out->x[c]) {
            rc = occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "%s: out of memory", path);
            break;
        }
        memcpy(out->x[c], tab->cols[k], (size_t)n * sizeof **out->x);
    }
    /* times must increase; record the step when the grid is uniform */
    if (!rc) {
        rc = check_times(out->t, n, path, err, errlen);
        if (!rc && n >= 2 && occ_uniform_step(out->t, n, 1e-6, &out->dt, NULL, 0) != 0)
            out->dt = 0;
    }
    occ_csv_free(tab);
    if (rc)
        occ_series_free(out);
    return rc;
}
