/* frf_matrix.c - transfer matrix from several excitation directions (one run each) to
 * several responses, at the lines of a periodic excitation; see occusim/analysis.h.
 *
 * Each run's periods after the skipped ones are transformed (FFTW r2c, rectangular window,
 * one plan for all channels) and only the bins of the requested lines are kept. SISO sums
 * conj(X_j) Y_i over run j's periods; MIMO sums X X^H and Y X^H over every run and period
 * and solves H G_xx = G_yx by Gaussian elimination with partial pivoting (G_xx is inverted
 * explicitly, n_in is small, which also gives its 1-norm condition number). */
#include "analysis/an_common.h"
#include "util/errf.h"

#include <fftw3.h> /* before complex.h: fftw_complex stays double[2] */

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef double complex cplx;

void occ_frf_matrix_free(occ_frf_matrix *m)
{
    if (!m)
        return;
    free(m->f);
    free(m->re);
    free(m->im);
    free(m->gain);
    free(m->phase);
    free(m->coherence);
    free(m->crosstalk);
    memset(m, 0, sizeof *m);
}

static int matrix_alloc(occ_frf_matrix *m, int n_in, int n_out, int n_freq)
{
    size_t nh = (size_t)n_in * n_out * n_freq;
    m->f = malloc(sizeof(double) * (size_t)n_freq);
    m->re = malloc(sizeof(double) * nh);
    m->im = malloc(sizeof(double) * nh);
    m->gain = malloc(sizeof(double) * nh);
    m->phase = malloc(sizeof(double) * nh);
    m->coherence = malloc(sizeof(double) * nh);
    m->crosstalk = malloc(sizeof(double) * (size_t)n_in * n_freq);
    if (!m->f || !m->re || !m->im || !m->gain || !m->phase || !m->coherence || !m->crosstalk)
        return -1;
    m->n_in = n_in;
    m->n_out = n_out;
    m->n_freq = n_freq;
    return 0;
}

/* Inverts the n x n matrix a (row-major) into inv by Gauss-Jordan elimination with partial
 * pivoting; a is destroyed. Returns the reciprocal 1-norm condition number (0 if singular). */
static double invert(cplx *a, cplx *inv, int n)
{
    double norm_a = 0;
    for (int c = 0; c < n; c++) {
        double s = 0;
        for (int r = 0; r < n; r++)
            s += cabs(a[r * n + c]);
        norm_a = fmax(norm_a, s);
    }
    for (int r = 0; r < n; r++)
        for (int c = 0; c < n; c++)
            inv[r * n + c] = r == c ? 1 : 0;
    for (int c = 0; c < n; c++) {
        int piv = c;
        for (int r = c + 1; r < n; r++)
            if (cabs(a[r * n + c]) > cabs(a[piv * n + c]))
                piv = r;
        if (!(cabs(a[piv * n + c]) > 0))
            return 0;
        if (piv != c)
            for (int k = 0; k < n; k++) {
                cplx t = a[c * n + k];
                a[c * n + k] = a[piv * n + k];
                a[piv * n + k] = t;
                t = inv[c * n + k];
                inv[c * n + k] = inv[piv * n + k];
                inv[piv * n + k] = t;
            }
        cplx d = a[c * n + c];
        for (int k = 0; k < n; k++) {
            a[c * n + k] /= d;
            inv[c * n + k] /= d;
        }
        for (int r = 0; r < n; r++) {
            if (r == c)
                continue;
            cplx m = a[r * n + c];
            if (m == 0)
                continue;
            for (int k = 0; k < n; k++) {
                a[r * n + k] -= m * a[c * n + k];
                inv[r * n + k] -= m * inv[c * n + k];
            }
        }
    }
    double norm_i = 0;
    for (int c = 0; c < n; c++) {
        double s = 0;
        for (int r = 0; r < n; r++)
            s += cabs(inv[r * n + c]);
        norm_i = fmax(norm_i, s);
    }
    return (norm_a > 0 && norm_i > 0) ? 1 / (norm_a * norm_i) : 0;
}

/* Accumulators of all lines. SISO: per run, s_xx[k] (input j), s_ll[k l] (every input, for
 * crosstalk), s_yy[k i], s_xy[k i]. MIMO: g_xx[k][a b], g_yx[k][i b], s_yy[k i] over all runs. */
typedef struct accum {
    int n_in, n_out, n_freq, mimo;
    double *s_ll;  /* n_freq n_in: sum |X_l|^2 of the current run */
    double *s_yy;  /* n_freq n_out */
    cplx *s_xy;    /* n_freq n_out: sum conj(X_j) Y_i of the current run (SISO) */
    cplx *g_xx;    /* n_freq n_in n_in (MIMO) */
    cplx *g_yx;    /* n_freq n_out n_in (MIMO) */
    cplx *xp, *yp; /* this period's bins: n_in n_freq, n_out n_freq */
} accum;

static void accum_free(accum *a)
{
    free(a->s_ll);
    free(a->s_yy);
    free(a->s_xy);
    free(a->g_xx);
    free(a->g_yx);
    free(a->xp);
    free(a->yp);
}

static int check_runs(const occ_frf_run *runs, int n_in, int n_out, int p_len, int skip,
                      char *err, size_t errlen)
{
    for (int j = 0; j < n_in; j++) {
        const occ_frf_run *r = &runs[j];
        if (!r->in || !r->out || r->n < 1)
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "transfer matrix: run %d has no channels", j);
        if (r->n / p_len - skip < 1)
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                               "transfer matrix: run %d: %d samples hold %d whole periods of %d; need %d",
                               j, r->n, r->n / p_len, p_len, skip + 1);
        for (int c = 0; c < n_in + n_out; c++) {
            const double *x = c < n_in ? r->in[c] : r->out[c - n_in];
            char what[64];
            snprintf(what, sizeof what, "transfer matrix: run %d %s %d", j, c < n_in ? "input" : "output",
                     c < n_in ? c : c - n_in);
            if (!x)
                return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "%s is missing", what);
            int rc = occ_an_check_finite(x, r->n, 1, what, err, errlen);
            if (rc)
                return rc;
        }
    }
    return 0;
}

/* Transforms one period of every channel of a run and keeps the bins of the lines. */
static void transform_period(const occ_frf_run *r, int n_in, int n_out, long off, int p_len,
                             const int *bins, int n_freq, double *in, fftw_complex *out,
                             fftw_plan plan, cplx *xp, cplx *yp)
{
    for (int c = 0; c < n_in + n_out; c++) {
        const double *x = c < n_in ? r->in[c] : r->out[c - n_in];
        memcpy(in, x + off, sizeof(double) * (size_t)p_len);
        fftw_execute(plan);
        cplx *dst = c < n_in ? xp + (size_t)c * n_freq : yp + (size_t)(c - n_in) * n_freq;
        for (int k = 0; k < n_freq; k++)
            dst[k] = out[bins[k]][0] + I * out[bins[k]][1];
    }
}

/* Stores H, gain, phase and coherence of entry (k, i, j). */
static void store(occ_frf_matrix *m, int k, int i, int j, cplx h, double coh)
{
    size_t at = ((size_t)k * m->n_out + i) * m->n_in + j;
    m->re[at] = creal(h);
    m->im[at] = cimag(h);
    m->gain[at] = cabs(h);
    m->phase[at] = carg(h);
    m->coherence[at] = coh;
}

/* Crosstalk of run j at every line: the largest other input relative to input j. */
static void store_crosstalk(occ_frf_matrix *m, const accum *a, int j)
{
    for (int k = 0; k < m->n_freq; k++) {
        const double *sl = a->s_ll + (size_t)k * m->n_in;
        double worst = 0;
        for (int l = 0; l < m->n_in; l++)
            if (l != j)
                worst = fmax(worst, sl[j] > 0 ? sqrt(sl[l] / sl[j]) : INFINITY);
        m->crosstalk[(size_t)k * m->n_in + j] = worst;
    }
}

/* SISO: H_ij and the coherence of run j from its sums. */
static int finish_siso_run(occ_frf_matrix *m, const accum *a, int j, const double *freqs,
                           char *err, size_t errlen)
{
    int n_in = m->n_in, n_out = m->n_out;
    for (int k = 0; k < m->n_freq; k++) {
        double sxx = a->s_ll[(size_t)k * n_in + j];
        if (!(sxx > 0))
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                               "transfer matrix: run %d has no input %d at %.9g Hz", j, j, freqs[k]);
        for (int i = 0; i < n_out; i++) {
            cplx sxy = a->s_xy[(size_t)k * n_out + i];
            double syy = a->s_yy[(size_t)k * n_out + i];
            double coh = syy > 0 ? fmin(1.0, creal(sxy * conj(sxy)) / (sxx * syy)) : 0;
            store(m, k, i, j, sxy / sxx, coh);
        }
    }
    return 0;
}

/* Adds one period of run j (its bins in a->xp, a->yp) to the sums. */
static void accumulate(accum *a, int j)
{
    size_t nf = (size_t)a->n_freq;
    int n_in = a->n_in, n_out = a->n_out;
    for (size_t k = 0; k < nf; k++) {
        for (int l = 0; l < n_in; l++) {
            cplx xl = a->xp[l * nf + k];
            a->s_ll[k * n_in + l] += creal(xl * conj(xl));
        }
        cplx xj = a->xp[j * nf + k];
        for (int i = 0; i < n_out; i++) {
            cplx yi = a->yp[i * nf + k];
            a->s_yy[k * n_out + i] += creal(yi * conj(yi));
            if (!a->mimo)
                a->s_xy[k * n_out + i] += conj(xj) * yi;
        }
        if (!a->mimo)
            continue;
        /* G_xx += X X^H, G_yx += Y X^H */
        cplx *gx = a->g_xx + k * n_in * n_in, *gy = a->g_yx + k * n_out * n_in;
        for (int r = 0; r < n_in; r++)
            for (int c = 0; c < n_in; c++)
                gx[r * n_in + c] += a->xp[r * nf + k] * conj(a->xp[c * nf + k]);
        for (int i = 0; i < n_out; i++)
            for (int c = 0; c < n_in; c++)
                gy[i * n_in + c] += a->yp[i * nf + k] * conj(a->xp[c * nf + k]);
    }
}

/* MIMO: H = G_yx G_xx^-1 at every line, with the multiple coherence of each output. */
static int finish_mimo(occ_frf_matrix *m, const accum *a, const double *freqs, char *err, size_t errlen)
{
    int n_in = m->n_in, n_out = m->n_out;
    cplx *g = malloc(sizeof(cplx) * (size_t)n_in * n_in * 2);
    if (!g)
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "transfer matrix: out of memory");
    cplx *inv = g + (size_t)n_in * n_in;
    int rc = 0;
    for (int k = 0; k < m->n_freq && !rc; k++) {
        memcpy(g, a->g_xx + (size_t)k * n_in * n_in, sizeof(cplx) * (size_t)n_in * n_in);
        double rcond = invert(g, inv, n_in);
        if (!(rcond >= 1e-12)) {
            rc = occ_errf(err, errlen, OCC_ANALYSIS_ENUM,
                             "transfer matrix: the inputs do not span all %d directions at %.9g Hz "
                             "(reciprocal condition %.3g)", n_in, freqs[k], rcond);
            break;
        }
        for (int i = 0; i < n_out; i++) {
            const cplx *gy = a->g_yx + ((size_t)k * n_out + i) * n_in;
            /* row i of H: h_b = sum_c gy_c inv[c][b]; h G_xx h^H = sum_b gy_b conj(h_b) */
            double explained = 0;
            for (int b = 0; b < n_in; b++) {
                cplx s = 0;
                for (int c = 0; c < n_in; c++)
                    s += gy[c] * inv[(size_t)c * n_in + b];
                explained += creal(gy[b] * conj(s));
                store(m, k, i, b, s, 0);
            }
            double syy = a->s_yy[(size_t)k * n_out + i];
            double coh = syy > 0 ? fmin(1.0, fmax(0.0, explained / syy)) : 0;
            for (int b = 0; b < n_in; b++)
                m->coherence[((size_t)k * n_out + i) * n_in + b] = coh;
        }
    }
    free(g);
    return rc;
}

int occ_frf_matrix_estimate(const occ_frf_run *runs, int n_in, int n_out, double dt,
                            const occ_multisine_def *def, const double *freqs, int n_freq,
                            occ_frf_estimator estimator, occ_frf_matrix *out, char *err,
                            size_t errlen)
{
    if (!out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "transfer matrix: no output");
    memset(out, 0, sizeof *out);
    if (!runs || !def || n_in < 1 || n_out < 1)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "transfer matrix: need runs, a definition, >= 1 input and >= 1 output (got %d, %d)",
                           n_in, n_out);
    if (estimator != OCC_FRF_SISO && estimator != OCC_FRF_MIMO)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "transfer matrix: unknown estimator %d", (int)estimator);
    int *bins = malloc(sizeof(int) * (size_t)(n_freq > 0 ? n_freq : 1));
    if (!bins)
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "transfer matrix: out of memory");
    int p_len = 0;
    int rc = occ_an_multisine_plan(def, dt, freqs, n_freq, &p_len, bins, err, errlen);
    if (!rc)
        rc = check_runs(runs, n_in, n_out, p_len, def->skip_periods, err, errlen);
    if (rc) {
        free(bins);
        return rc;
    }

    accum a;
    memset(&a, 0, sizeof a);
    a.n_in = n_in;
    a.n_out = n_out;
    a.n_freq = n_freq;
    a.mimo = estimator == OCC_FRF_MIMO;
    size_t nf = (size_t)n_freq;
    a.s_ll = malloc(sizeof(double) * nf * n_in);
    a.s_yy = malloc(sizeof(double) * nf * n_out);
    a.s_xy = malloc(sizeof(cplx) * nf * n_out);
    a.xp = malloc(sizeof(cplx) * nf * n_in);
    a.yp = malloc(sizeof(cplx) * nf * n_out);
    if (estimator == OCC_FRF_MIMO) {
        a.g_xx = calloc(nf * n_in * n_in, sizeof(cplx));
        a.g_yx = calloc(nf * n_out * n_in, sizeof(cplx));
    }
    double *in = fftw_malloc(sizeof(double) * (size_t)p_len);
    fftw_complex *spec = fftw_malloc(sizeof(fftw_complex) * ((size_t)p_len / 2 + 1));
    fftw_plan plan = (in && spec) ? fftw_plan_dft_r2c_1d(p_len, in, spec, FFTW_ESTIMATE) : NULL;
    if (!a.s_ll || !a.s_yy || !a.s_xy || !a.xp || !a.yp ||
        (estimator == OCC_FRF_MIMO && (!a.g_xx || !a.g_yx)) || !plan ||
        matrix_alloc(out, n_in, n_out, n_freq) != 0)
        rc = occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "transfer matrix: out of memory");

    for (int j = 0; j < n_in && !rc; j++) {
        const occ_frf_run *r = &runs[j];
        int k_per = r->n / p_len - def->skip_periods;
        /* the SISO and crosstalk sums restart with each run */
        memset(a.s_ll, 0, sizeof(double) * nf * n_in);
        if (estimator == OCC_FRF_SISO) {
            memset(a.s_yy, 0, sizeof(double) * nf * n_out);
            memset(a.s_xy, 0, sizeof(cplx) * nf * n_out);
        } else if (j == 0) {
            memset(a.s_yy, 0, sizeof(double) * nf * n_out);
        }
        for (int p = 0; p < k_per; p++) {
            long off = (long)(def->skip_periods + p) * p_len;
            transform_period(r, n_in, n_out, off, p_len, bins, n_freq, in, spec, plan, a.xp, a.yp);
            accumulate(&a, j);
        }
        store_crosstalk(out, &a, j);
        if (estimator == OCC_FRF_SISO)
            rc = finish_siso_run(out, &a, j, freqs, err, errlen);
    }
    if (!rc && estimator == OCC_FRF_MIMO)
        rc = finish_mimo(out, &a, freqs, err, errlen);
    if (!rc) {
        for (int k = 0; k < n_freq; k++)
            out->f[k] = freqs[k];
        /* unwrap each (i, j) entry along the lines */
        if (def->unwrap)
            for (int ij = 0; ij < n_in * n_out; ij++)
                occ_an_unwrap(out->phase + ij, n_freq, n_in * n_out);
    }
    if (plan)
        fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(spec);
    accum_free(&a);
    free(bins);
    if (rc)
        occ_frf_matrix_free(out);
    return rc;
}
