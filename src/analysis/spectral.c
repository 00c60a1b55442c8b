/* spectral.c - DFT, Welch spectra, H1 and the exact multisine estimator; see
 * occusim/analysis.h.
 *
 * Every transform is an FFTW real-to-complex plan made with FFTW_ESTIMATE (no timing
 * measurements, so the plan and hence the rounding are the same on every run), created once
 * a call and executed for each segment or period on buffers allocated once a call. */
#include "analysis/an_common.h"
#include "util/errf.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- FFTW plan with its buffers ---- */

typedef struct rfft {
    int n;
    double *in;
    fftw_complex *out;
    fftw_plan plan;
} rfft;

static int rfft_init(rfft *f, int n)
{
    memset(f, 0, sizeof *f);
    f->n = n;
    f->in = fftw_malloc(sizeof(double) * (size_t)n);
    f->out = fftw_malloc(sizeof(fftw_complex) * ((size_t)n / 2 + 1));
    if (!f->in || !f->out)
        return -1;
    f->plan = fftw_plan_dft_r2c_1d(n, f->in, f->out, FFTW_ESTIMATE);
    return f->plan ? 0 : -1;
}

static void rfft_free(rfft *f)
{
    if (f->plan)
        fftw_destroy_plan(f->plan);
    fftw_free(f->in);
    fftw_free(f->out);
    memset(f, 0, sizeof *f);
}

int occ_dft_real(const double *x, int n, double *re, double *im, char *err, size_t errlen)
{
    if (n < 1 || !x || !re || !im)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "DFT: need 1 sample, got %d", n);
    int rc = occ_an_check_finite(x, n, 1, "DFT", err, errlen);
    if (rc)
        return rc;
    rfft f;
    if (rfft_init(&f, n) != 0) {
        rfft_free(&f);
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "DFT: cannot plan a transform of %d samples", n);
    }
    memcpy(f.in, x, sizeof(double) * (size_t)n);
    fftw_execute(f.plan);
    for (int k = 0; k <= n / 2; k++) {
        re[k] = f.out[k][0];
        im[k] = f.out[k][1];
    }
    rfft_free(&f);
    return 0;
}

/* ---- Welch ---- */

occ_welch_def occ_welch_def_default(void)
{
    occ_welch_def d;
    memset(&d, 0, sizeof d);
    d.segment = 0;
    d.overlap = 0.5;
    d.window = OCC_WINDOW_HANN;
    d.detrend = OCC_DETREND_MEAN;
    return d;
}

void occ_xspec_free(occ_xspec *s)
{
    if (!s)
        return;
    free(s->f);
    free(s->gxx);
    free(s->gyy);
    free(s->gxy_re);
    free(s->gxy_im);
    memset(s, 0, sizeof *s);
}

/* Copies one segment into the transform buffer: mean removed if asked, then windowed. */
static void load_segment(const double *x, int len, const double *w, occ_detrend detrend, double *buf)
{
    double mean = 0;
    if (detrend == OCC_DETREND_MEAN) {
        for (int j = 0; j < len; j++)
            mean += x[j];
        mean /= len;
    }
    for (int j = 0; j < len; j++)
        buf[j] = (x[j] - mean) * w[j];
}

static int welch_check(const double *x, int n, double dt, const occ_welch_def *d, int *seg,
                       int *step, char *err, size_t errlen)
{
    int rc = occ_an_check_dt(dt, "Welch", err, errlen);
    if (rc)
        return rc;
    if (!x || n < 2)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "Welch: need 2 samples, got %d", n);
    if (d->window != OCC_WINDOW_HANN && d->window != OCC_WINDOW_RECT)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "Welch: unknown window %d", (int)d->window);
    if (d->detrend != OCC_DETREND_MEAN && d->detrend != OCC_DETREND_NONE)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "Welch: unknown detrend %d", (int)d->detrend);
    if (!(d->overlap >= 0 && d->overlap < 1))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "Welch: overlap must be in [0, 1) (got %g)", d->overlap);
    *seg = d->segment > 0 ? d->segment : (int)(n / 4.5);
    if (*seg < 2 || *seg > n)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "Welch: segment of %d samples does not fit %d samples (need 2 .. n)", *seg, n);
    *step = *seg - (int)lround(d->overlap * *seg);
    if (*step < 1)
        *step = 1;
    return 0;
}

int occ_welch(const double *x, const double *y, int n, double dt, const occ_welch_def *def,
              occ_xspec *out, char *err, size_t errlen)
{
    if (!out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "Welch: no output");
    memset(out, 0, sizeof *out);
    occ_welch_def d = def ? *def : occ_welch_def_default();
    int seg = 0, step = 0;
    int rc = welch_check(x, n, dt, &d, &seg, &step, err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "Welch x", err, errlen);
    if (!rc && y)
        rc = occ_an_check_finite(y, n, 1, "Welch y", err, errlen);
    if (rc)
        return rc;

    int nf = seg / 2 + 1;
    int k_seg = 1 + (n - seg) / step;
    rfft fx, fy;
    memset(&fy, 0, sizeof fy);
    double *w = malloc(sizeof(double) * (size_t)seg);
    out->f = malloc(sizeof(double) * (size_t)nf);
    out->gxx = calloc((size_t)nf, sizeof(double));
    if (y) {
        out->gyy = calloc((size_t)nf, sizeof(double));
        out->gxy_re = calloc((size_t)nf, sizeof(double));
        out->gxy_im = calloc((size_t)nf, sizeof(double));
    }
    int bad = rfft_init(&fx, seg) != 0 || (y && rfft_init(&fy, seg) != 0) || !w || !out->f ||
              !out->gxx || (y && (!out->gyy || !out->gxy_re || !out->gxy_im));
    if (bad) {
        rfft_free(&fx);
        rfft_free(&fy);
        free(w);
        occ_xspec_free(out);
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "Welch: out of memory (segment %d)", seg);
    }
    /* window and its power sum U */
    double u = 0;
    for (int j = 0; j < seg; j++) {
        w[j] = d.window == OCC_WINDOW_HANN ? 0.5 * (1 - cos(2 * OCC_AN_PI * j / seg)) : 1.0;
        u += w[j] * w[j];
    }
    /* accumulate conj(X) Y over the segments */
    for (int s = 0; s < k_seg; s++) {
        long off = (long)s * step;
        load_segment(x + off, seg, w, d.detrend, fx.in);
        fftw_execute(fx.plan);
        if (y) {
            load_segment(y + off, seg, w, d.detrend, fy.in);
            fftw_execute(fy.plan);
        }
        for (int k = 0; k < nf; k++) {
            double xr = fx.out[k][0], xi = fx.out[k][1];
            out->gxx[k] += xr * xr + xi * xi;
            if (y) {
                double yr = fy.out[k][0], yi = fy.out[k][1];
                out->gyy[k] += yr * yr + yi * yi;
                out->gxy_re[k] += xr * yr + xi * yi;
                out->gxy_im[k] += xr * yi - xi * yr;
            }
        }
    }
    /* one-sided density scaling: doubled except at 0 Hz and (even segment) at fs / 2 */
    double fs = 1 / dt;
    for (int k = 0; k < nf; k++) {
        double c = (k == 0 || (seg % 2 == 0 && k == seg / 2)) ? 1.0 : 2.0;
        double sc = c / (fs * u * k_seg);
        out->f[k] = k * fs / seg;
        out->gxx[k] *= sc;
        if (y) {
            out->gyy[k] *= sc;
            out->gxy_re[k] *= sc;
            out->gxy_im[k] *= sc;
        }
    }
    out->n_freq = nf;
    out->n_segments = k_seg;
    out->segment = seg;
    out->df = fs / seg;
    rfft_free(&fx);
    rfft_free(&fy);
    free(w);
    return 0;
}

/* ---- frequency responses ---- */

void occ_frf_free(occ_frf *r)
{
    if (!r)
        return;
    free(r->f);
    free(r->re);
    free(r->im);
    free(r->gain);
    free(r->phase);
    free(r->coherence);
    memset(r, 0, sizeof *r);
}

static int frf_alloc(occ_frf *r, int n, char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    r->f = malloc(sizeof(double) * (size_t)n);
    r->re = malloc(sizeof(double) * (size_t)n);
    r->im = malloc(sizeof(double) * (size_t)n);
    r->gain = malloc(sizeof(double) * (size_t)n);
    r->phase = malloc(sizeof(double) * (size_t)n);
    r->coherence = malloc(sizeof(double) * (size_t)n);
    if (!r->f || !r->re || !r->im || !r->gain || !r->phase || !r->coherence) {
        occ_frf_free(r);
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "FRF: out of memory (%d lines)", n);
    }
    r->n = n;
    return 0;
}

int occ_frf_from_xspec(const occ_xspec *s, int unwrap, occ_frf *out, char *err, size_t errlen)
{
    if (!out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "FRF: no output");
    memset(out, 0, sizeof *out);
    if (!s || s->n_freq < 1 || !s->gxx || !s->gyy || !s->gxy_re || !s->gxy_im)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "FRF: the spectra were computed without y");
    int rc = frf_alloc(out, s->n_freq, err, errlen);
    if (rc)
        return rc;
    for (int k = 0; k < s->n_freq; k++) {
        double gxx = s->gxx[k], gyy = s->gyy[k], cr = s->gxy_re[k], ci = s->gxy_im[k];
        out->f[k] = s->f[k];
        if (gxx > 0) {
            out->re[k] = cr / gxx;
            out->im[k] = ci / gxx;
            out->gain[k] = hypot(out->re[k], out->im[k]);
            out->phase[k] = atan2(ci, cr);
            out->coherence[k] = gyy > 0 ? fmin(1.0, (cr * cr + ci * ci) / (gxx * gyy)) : 0;
        } else {
            out->re[k] = out->im[k] = out->gain[k] = out->phase[k] = NAN;
            out->coherence[k] = 0;
        }
    }
    if (unwrap)
        occ_an_unwrap(out->phase, out->n, 1);
    return 0;
}

int occ_frf_welch(const double *x, const double *y, int n, double dt, const occ_welch_def *def,
                  int unwrap, occ_frf *out, char *err, size_t errlen)
{
    if (out)
        memset(out, 0, sizeof *out);
    if (!y)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "FRF: no output signal y");
    occ_xspec s;
    int rc = occ_welch(x, y, n, dt, def, &s, err, errlen);
    if (rc)
        return rc;
    rc = occ_frf_from_xspec(&s, unwrap, out, err, errlen);
    occ_xspec_free(&s);
    return rc;
}

/* ---- exact multisine estimator ---- */

occ_multisine_def occ_multisine_def_default(void)
{
    occ_multisine_def d;
    memset(&d, 0, sizeof d);
    d.period = 0;
    d.skip_periods = 1;
    d.unwrap = 0;
    return d;
}

/* Samples a period and the DFT bin of each line; shared with the transfer matrix. */
int occ_an_multisine_plan(const occ_multisine_def *d, double dt, const double *freqs, int n_freq,
                          int *p_len, int *bins, char *err, size_t errlen)
{
    int rc = occ_an_check_dt(dt, "multisine FRF", err, errlen);
    if (rc)
        return rc;
    if (!(d->period > 0) || !isfinite(d->period))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "multisine FRF: period must be > 0 (got %g)", d->period);
    if (d->skip_periods < 0)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "multisine FRF: skip_periods must be >= 0 (got %d)",
                           d->skip_periods);
    double p = d->period / dt;
    if (!(p < 2e9) || fabs(p - round(p)) > 1e-9 * p || round(p) < 2)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "multisine FRF: period %.9g s is not a whole number (>= 2) of %.9g s samples", d->period, dt);
    *p_len = (int)round(p);
    if (n_freq < 1 || !freqs)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "multisine FRF: no frequencies given");
    for (int k = 0; k < n_freq; k++) {
        double b = freqs[k] * d->period;
        if (!isfinite(b) || b < -0.5 || fabs(b - round(b)) > 1e-6 * fmax(1.0, fabs(b)))
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                               "multisine FRF: %.9g Hz is not a line of the period %.9g s (spacing %.9g Hz)",
                               freqs[k], d->period, 1 / d->period);
        if (round(b) > *p_len / 2)
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                               "multisine FRF: %.9g Hz is above the Nyquist frequency %.9g Hz", freqs[k], 0.5 / dt);
        bins[k] = (int)round(b);
    }
    return 0;
}

int occ_frf_multisine(const double *x, const double *y, int n, double dt, const occ_multisine_def *def,
                      const double *freqs, int n_freq, occ_frf *out, char *err, size_t errlen)
{
    if (!out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "multisine FRF: no output");
    memset(out, 0, sizeof *out);
    if (!def)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "multisine FRF: no definition (the period is needed)");
    if (!x || !y || n < 1)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "multisine FRF: no samples");
    int *bins = malloc(sizeof(int) * (size_t)(n_freq > 0 ? n_freq : 1));
    if (!bins)
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "multisine FRF: out of memory");
    int p_len = 0;
    int rc = occ_an_multisine_plan(def, dt, freqs, n_freq, &p_len, bins, err, errlen);
    int k_per = rc ? 0 : n / p_len - def->skip_periods;
    if (!rc && k_per < 1)
        rc = occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                         "multisine FRF: %d samples hold %d whole periods of %d; need skip_periods + 1 = %d",
                         n, n / p_len, p_len, def->skip_periods + 1);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "multisine FRF x", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(y, n, 1, "multisine FRF y", err, errlen);
    if (!rc)
        rc = frf_alloc(out, n_freq, err, errlen);
    if (rc) {
        free(bins);
        return rc;
    }
    /* sums over the periods at each line: sum |X|^2, sum |Y|^2, sum conj(X) Y */
    double *acc = calloc((size_t)n_freq * 4, sizeof(double));
    rfft fx, fy;
    memset(&fx, 0, sizeof fx);
    memset(&fy, 0, sizeof fy);
    if (!acc || rfft_init(&fx, p_len) != 0 || rfft_init(&fy, p_len) != 0) {
        rfft_free(&fx);
        rfft_free(&fy);
        free(acc);
        free(bins);
        occ_frf_free(out);
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "multisine FRF: out of memory (period %d)", p_len);
    }
    for (int p = 0; p < k_per; p++) {
        long off = (long)(def->skip_periods + p) * p_len;
        memcpy(fx.in, x + off, sizeof(double) * (size_t)p_len);
        memcpy(fy.in, y + off, sizeof(double) * (size_t)p_len);
        fftw_execute(fx.plan);
        fftw_execute(fy.plan);
        for (int k = 0; k < n_freq; k++) {
            double xr = fx.out[bins[k]][0], xi = fx.out[bins[k]][1];
            double yr = fy.out[bins[k]][0], yi = fy.out[bins[k]][1];
            acc[4 * k] += xr * xr + xi * xi;
            acc[4 * k + 1] += yr * yr + yi * yi;
            acc[4 * k + 2] += xr * yr + xi * yi;
            acc[4 * k + 3] += xr * yi - xi * yr;
        }
    }
    for (int k = 0; k < n_freq && !rc; k++) {
        double sxx = acc[4 * k], syy = acc[4 * k + 1], cr = acc[4 * k + 2], ci = acc[4 * k + 3];
        if (!(sxx > 0)) {
            rc = occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "multisine FRF: no input at %.9g Hz", freqs[k]);
            break;
        }
        out->f[k] = freqs[k];
        out->re[k] = cr / sxx;
        out->im[k] = ci / sxx;
        out->gain[k] = hypot(out->re[k], out->im[k]);
        out->phase[k] = atan2(ci, cr);
        out->coherence[k] = syy > 0 ? fmin(1.0, (cr * cr + ci * ci) / (sxx * syy)) : 0;
    }
    if (!rc && def->unwrap)
        occ_an_unwrap(out->phase, out->n, 1);
    rfft_free(&fx);
    rfft_free(&fy);
    free(acc);
    free(bins);
    if (rc)
        occ_frf_free(out);
    return rc;
}
