/* comfort.c - ISO 2631-1 frequency weightings, r.m.s., running r.m.s., MTVV, VDV, MSDV and
 * MSI; see occusim/analysis.h.
 *
 * Weightings. Each analogue stage of ISO 2631-1 Annex A (table in analysis.h, from
 * shared/METRICS.md) is one second-order section. The digital filter maps each section
 * through the bilinear transform pre-warped at that section's own characteristic frequency
 * (f1, f2, f4; sqrt(f5 f6) for the step), so that every corner lies exactly where the
 * standard puts it; the price is the bilinear frequency compression far above a corner,
 * which for f << fs changes a response of local slope m (in log-log) by about
 * m (pi f / fs)^2 / 3: -0.36 % for Wk at 80 Hz and fs = 2 kHz (measured in
 * tests/analysis/test_comfort.c). The sections run in cascade, sample by sample, from rest. */
#include "analysis/an_common.h"
#include "util/errf.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the table ---- */

int occ_weighting_table(occ_weighting w, occ_weighting_params *out)
{
    /* ISO 2631-1:1997 Annex A (Table A.2, A.3), as restated in shared/METRICS.md; 0 / inf mark absent stages */
    static const struct {
        occ_weighting w;
        occ_weighting_params p;
    } table[] = {
        {OCC_WEIGHT_K, {0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91}},
        {OCC_WEIGHT_D, {0.4, 100, 2.0, 2.0, 0.63, 0, 0, 0, 0}},
        {OCC_WEIGHT_F, {0.08, 0.63, INFINITY, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80}},
        {OCC_WEIGHT_C, {0.4, 100, 8.0, 8.0, 0.63, 0, 0, 0, 0}},
        {OCC_WEIGHT_E, {0.4, 100, 1.0, 1.0, 0.63, 0, 0, 0, 0}},
        {OCC_WEIGHT_J, {0.4, 100, INFINITY, 0, 0, 3.75, 0.91, 5.32, 0.91}},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (table[i].w == w) {
            if (out)
                *out = table[i].p;
            return 0;
        }
    return -1;
}

const char *occ_weighting_name(occ_weighting w)
{
    static const char *names[] = {"Wk", "Wd", "Wf", "Wc", "We", "Wj"};
    return (int)w >= 0 && (int)w < 6 ? names[w] : NULL;
}

/* ---- analogue sections ---- */

typedef struct stage {
    double n[3], d[3]; /* (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0), index = power of s */
    double w_p;        /* rad/s: pre-warping frequency */
} stage;

/* The analogue stages of a weighting (up to 4); returns their number, -1 if unknown. */
static int weighting_stages(occ_weighting w, stage st[4])
{
    occ_weighting_params p;
    if (occ_weighting_table(w, &p) != 0)
        return -1;
    const double tp = 2 * OCC_AN_PI, r2 = sqrt(2.0);
    int k = 0;
    if (p.f1 > 0) { /* high-pass: s^2 / (s^2 + sqrt2 w1 s + w1^2) */
        double w1 = tp * p.f1;
        st[k++] = (stage){{0, 0, 1}, {w1 * w1, r2 * w1, 1}, w1};
    }
    if (isfinite(p.f2)) { /* low-pass: w2^2 / (s^2 + sqrt2 w2 s + w2^2) */
        double w2 = tp * p.f2;
        st[k++] = (stage){{w2 * w2, 0, 0}, {w2 * w2, r2 * w2, 1}, w2};
    }
    if (p.f4 > 0) { /* transition: (w4^2 + w4^2/w3 s) / (s^2 + w4/Q4 s + w4^2) */
        double w4 = tp * p.f4;
        double n1 = isfinite(p.f3) ? w4 * w4 / (tp * p.f3) : 0;
        st[k++] = (stage){{w4 * w4, n1, 0}, {w4 * w4, w4 / p.q4, 1}, w4};
    }
    if (p.f5 > 0) { /* step: (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2); (w5/w6)^2 cancels */
        double w5 = tp * p.f5, w6 = tp * p.f6;
        st[k++] = (stage){{w5 * w5, w5 / p.q5, 1}, {w6 * w6, w6 / p.q6, 1}, sqrt(w5 * w6)};
    }
    return k;
}

/* Digital sections of a weighting at step dt; returns their number or a negative status. */
static int weighting_sections(occ_weighting w, double dt, occ_an_biquad q[4], char *err, size_t errlen)
{
    stage st[4];
    int k = weighting_stages(w, st);
    if (k < 0)
        return -occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "weighting: unknown weighting %d", (int)w);
    for (int i = 0; i < k; i++) {
        if (!(st[i].w_p * dt < OCC_AN_PI) || occ_an_bilinear(st[i].n, st[i].d, st[i].w_p, dt, &q[i]) != 0)
            return -occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                                "weighting %s: sampling rate %g Hz must exceed twice its corner %g Hz",
                                occ_weighting_name(w), 1 / dt, st[i].w_p / (2 * OCC_AN_PI));
    }
    return k;
}

int occ_weighting_response(occ_weighting w, double f, double fs, double *re, double *im, char *err,
                           size_t errlen)
{
    if (!re || !im)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "weighting response: no output");
    if (!(f > 0) || !isfinite(f) || !isfinite(fs) || (fs > 0 && !(f < 0.5 * fs)))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "weighting response: need 0 < f < fs / 2 (got f = %g Hz, fs = %g Hz)", f, fs);
    double hr = 1, hi = 0;
    if (fs > 0) {
        occ_an_biquad q[4];
        int k = weighting_sections(w, 1 / fs, q, err, errlen);
        if (k < 0)
            return -k;
        for (int i = 0; i < k; i++) {
            double sr, si;
            occ_an_biquad_response(&q[i], 2 * OCC_AN_PI * f / fs, &sr, &si);
            double t = hr * sr - hi * si;
            hi = hr * si + hi * sr;
            hr = t;
        }
    } else {
        stage st[4];
        int k = weighting_stages(w, st);
        if (k < 0)
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "weighting: unknown weighting %d", (int)w);
        double om = 2 * OCC_AN_PI * f; /* s = j om: s^2 = -om^2 */
        for (int i = 0; i < k; i++) {
            double nr = st[i].n[0] - st[i].n[2] * om * om, ni = st[i].n[1] * om;
            double dr = st[i].d[0] - st[i].d[2] * om * om, di = st[i].d[1] * om;
            double den = dr * dr + di * di;
            double sr = (nr * dr + ni * di) / den, si = (ni * dr - nr * di) / den;
            double t = hr * sr - hi * si;
            hi = hr * si + hi * sr;
            hr = t;
        }
    }
    *re = hr;
    *im = hi;
    return 0;
}

int occ_weighting_filter(occ_weighting w, const double *x, int n, double dt, double *y, char *err,
                         size_t errlen)
{
    if (n < 1 || !x || !y)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "weighting: need 1 sample, got %d", n);
    int rc = occ_an_check_dt(dt, "weighting", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "weighting", err, errlen);
    if (rc)
        return rc;
    occ_an_biquad q[4];
    int k = weighting_sections(w, dt, q, err, errlen);
    if (k < 0)
        return -k;
    occ_an_biquad_state s[4];
    memset(s, 0, sizeof s);
    for (int i = 0; i < n; i++) {
        double v = x[i];
        for (int j = 0; j < k; j++)
            v = occ_an_biquad_step(&q[j], &s[j], v);
        y[i] = v;
    }
    return 0;
}

/* ---- r.m.s., running r.m.s., VDV, MSDV ---- */

static int bad_samples(const double *x, int n)
{
    if (!x || n < 1)
        return 1;
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return 1;
    return 0;
}

double occ_rms(const double *x, int n)
{
    if (bad_samples(x, n))
        return NAN;
    double s = 0;
    for (int i = 0; i < n; i++)
        s += x[i] * x[i];
    return sqrt(s / n);
}

double occ_vdv(const double *x, int n, double dt)
{
    if (bad_samples(x, n) || !(dt > 0) || !isfinite(dt))
        return NAN;
    double s = 0;
    for (int i = 0; i < n; i++) {
        double q = x[i] * x[i];
        s += q * q;
    }
    return pow(s * dt, 0.25);
}

double occ_msdv(const double *x, int n, double dt)
{
    if (bad_samples(x, n) || !(dt > 0) || !isfinite(dt))
        return NAN;
    double s = 0;
    for (int i = 0; i < n; i++)
        s += x[i] * x[i];
    return sqrt(s * dt);
}

/* Samples in the integration window: round(tau / dt), >= 1. */
static int window_samples(double tau, double dt, int *m, char *err, size_t errlen)
{
    int rc = occ_an_check_dt(dt, "running r.m.s.", err, errlen);
    if (rc)
        return rc;
    double k = tau / dt;
    if (!(tau > 0) || !isfinite(tau) || !(k < 2e9) || lround(k) < 1)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "running r.m.s.: integration time %g s must be >= one step %g s", tau, dt);
    *m = (int)lround(k);
    return 0;
}

/* The running mean square over m samples; every m samples the window sum is recomputed
 * from scratch so that rounding of the add/subtract updates cannot accumulate. */
static void running_ms(const double *x, int n, int m, double *out)
{
    double s = 0;
    for (int i = 0; i < n; i++) {
        if (i % m == 0 && i >= m) {
            s = 0;
            for (int j = i - m + 1; j < i; j++)
                s += x[j] * x[j];
            s += x[i] * x[i];
        } else {
            s += x[i] * x[i];
            if (i >= m)
                s -= x[i - m] * x[i - m];
        }
        out[i] = s > 0 ? s / m : 0;
    }
}

int occ_running_rms(const double *x, int n, double dt, double tau, double *out, char *err, size_t errlen)
{
    if (n < 1 || !x || !out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "running r.m.s.: need 1 sample, got %d", n);
    int m = 0;
    int rc = window_samples(tau, dt, &m, err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "running r.m.s.", err, errlen);
    if (rc)
        return rc;
    running_ms(x, n, m, out);
    for (int i = 0; i < n; i++)
        out[i] = sqrt(out[i]);
    return 0;
}

/* MTVV from a mean-square history: the largest value over full windows. */
static double mtvv_of(const double *ms, int n, int m)
{
    double best = 0;
    for (int i = m - 1; i < n; i++)
        if (ms[i] > best)
            best = ms[i];
    return sqrt(best);
}

int occ_mtvv(const double *x, int n, double dt, double tau, double *mtvv, char *err, size_t errlen)
{
    if (n < 1 || !x || !mtvv)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "MTVV: need 1 sample, got %d", n);
    int m = 0;
    int rc = window_samples(tau, dt, &m, err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "MTVV", err, errlen);
    if (!rc && n < m)
        rc = occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                         "MTVV: %d samples are shorter than the integration time (%d samples)", n, m);
    if (rc)
        return rc;
    double *ms = malloc(sizeof(double) * (size_t)n);
    if (!ms)
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "MTVV: out of memory (%d samples)", n);
    running_ms(x, n, m, ms);
    *mtvv = mtvv_of(ms, n, m);
    free(ms);
    return 0;
}

/* ---- summaries ---- */

occ_comfort_def occ_comfort_def_default(void)
{
    occ_comfort_def d;
    memset(&d, 0, sizeof d);
    d.weighting = OCC_WEIGHT_K;
    d.weight = 1;
    d.k = 1;
    d.tau = 1;
    return d;
}

int occ_comfort_evaluate(const double *x, int n, double dt, const occ_comfort_def *def, occ_comfort *out,
                         char *err, size_t errlen)
{
    if (!out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "comfort: no output");
    memset(out, 0, sizeof *out);
    occ_comfort_def d = def ? *def : occ_comfort_def_default();
    if (n < 1 || !x)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "comfort: need 1 sample, got %d", n);
    if (!isfinite(d.k))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "comfort: axis factor is not finite");
    int m = 0;
    int rc = window_samples(d.tau, dt, &m, err, errlen);
    if (!rc && n < m)
        rc = occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                         "comfort: %d samples are shorter than the integration time (%d samples)", n, m);
    if (rc)
        return rc;
    double *a = malloc(sizeof(double) * (size_t)n * 2);
    if (!a)
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "comfort: out of memory (%d samples)", n);
    double *ms = a + n;
    if (d.weight)
        rc = occ_weighting_filter(d.weighting, x, n, dt, a, err, errlen);
    else
        rc = occ_an_check_finite(x, n, 1, "comfort", err, errlen);
    if (rc) {
        free(a);
        return rc;
    }
    /* the axis factor scales the weighted signal */
    double peak = 0, s2 = 0, s4 = 0;
    for (int i = 0; i < n; i++) {
        double v = d.k * (d.weight ? a[i] : x[i]);
        a[i] = v;
        double q = v * v;
        s2 += q;
        s4 += q * q;
        if (fabs(v) > peak)
            peak = fabs(v);
    }
    running_ms(a, n, m, ms);
    out->duration = n * dt;
    out->rms = sqrt(s2 / n);
    out->peak = peak;
    out->mtvv = mtvv_of(ms, n, m);
    out->vdv = pow(s4 * dt, 0.25);
    out->msdv = sqrt(s2 * dt);
    out->crest = out->rms > 0 ? peak / out->rms : 0;
    out->mtvv_ratio = out->rms > 0 ? out->mtvv / out->rms : 0;
    out->vdv_ratio = out->rms > 0 ? out->vdv / (out->rms * pow(out->duration, 0.25)) : 0;
    free(a);
    return 0;
}

int occ_motion_sickness_dose(const double *az, int n, double dt, int weight, double km, double *msdv,
                             double *msi, char *err, size_t errlen)
{
    if (n < 1 || !az)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "MSDV: need 1 sample, got %d", n);
    if (!isfinite(km))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "MSDV: K_m is not finite");
    int rc = occ_an_check_dt(dt, "MSDV", err, errlen);
    if (rc)
        return rc;
    double *a = NULL;
    const double *src = az;
    if (weight) {
        a = malloc(sizeof(double) * (size_t)n);
        if (!a)
            return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "MSDV: out of memory (%d samples)", n);
        rc = occ_weighting_filter(OCC_WEIGHT_F, az, n, dt, a, err, errlen);
        src = a;
    } else {
        rc = occ_an_check_finite(az, n, 1, "MSDV", err, errlen);
    }
    if (!rc) {
        double v = occ_msdv(src, n, dt);
        if (msdv)
            *msdv = v;
        if (msi)
            *msi = (km > 0 ? km : OCC_MSI_KM_MIXED) * v;
    }
    free(a);
    return rc;
}
