/* filters.c - SAE J211-1 / ISO 6487 channel frequency class filters; see occusim/analysis.h.
 *
 * The coefficients are the standard's (SAE J211-1 Appendix C), written with tan for
 * sin / cos. The standard leaves the ends to the user; here each end is extended by point
 * reflection (2 x_end - x[end -+ k]), which continues the value and the slope so that a
 * straight line passes unchanged, and each pass starts in the steady state of its first
 * sample (the DC gain is exactly 1), so no start-up step is filtered. The extension is as
 * long as the filter's impulse response needs to decay below 1e-12 of its start (the pole
 * radius r gives ln(1e-12) / ln(r) samples, plus margin for the double pole's t r^t), or the
 * whole record if that is shorter. */
#include "analysis/an_common.h"
#include "util/errf.h"

#include <math.h>
#include <stdlib.h>

#define J211_DESIGN_FACTOR 2.0775 /* wd = 2 pi CFC 2.0775 (SAE J211-1 Appendix C) */

/* The J211 section for class cfc at step dt, as an occ_an_biquad (a1 = -b1_J211, a2 = -b2_J211). */
static int cfc_section(double cfc, double dt, occ_an_biquad *q, char *err, size_t errlen)
{
    if (!(cfc > 0) || !isfinite(cfc))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "CFC filter: class must be > 0 (got %g)", cfc);
    int rc = occ_an_check_dt(dt, "CFC filter", err, errlen);
    if (rc)
        return rc;
    double wd = 2 * OCC_AN_PI * cfc * J211_DESIGN_FACTOR;
    if (!(wd * dt < OCC_AN_PI))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "CFC filter: class %g needs a sampling rate above %g Hz (got %g Hz)", cfc,
                           2 * J211_DESIGN_FACTOR * cfc, 1 / dt);
    double wa = tan(0.5 * wd * dt);
    double den = 1 + sqrt(2.0) * wa + wa * wa;
    q->b0 = wa * wa / den;
    q->b1 = 2 * q->b0;
    q->b2 = q->b0;
    q->a1 = 2 * (wa * wa - 1) / den;        /* -b1 of J211 */
    q->a2 = (1 - sqrt(2.0) * wa + wa * wa) / den; /* -b2 of J211 */
    return 0;
}

/* Samples for the section's transient to decay below 1e-12. */
static long decay_samples(const occ_an_biquad *q)
{
    /* poles of z^2 + a1 z + a2 */
    double disc = q->a1 * q->a1 - 4 * q->a2, r;
    if (disc < 0)
        r = sqrt(q->a2);
    else
        r = fmax(fabs(-q->a1 + sqrt(disc)), fabs(-q->a1 - sqrt(disc))) / 2;
    if (!(r > 0))
        return 2;
    if (!(r < 1))
        return 0x7fffffff;
    /* r^k < 1e-12 plus 30 % for the k r^k envelope of a (near) double pole */
    double k = 1.3 * log(1e-12) / log(r) + 10;
    return k > 2e9 ? 0x7fffffff : (long)ceil(k);
}

/* One pass of the section over e[0..m) in place, forward (dir = 1) or backward (-1),
 * starting in the steady state of the first sample. */
static void run_pass(const occ_an_biquad *q, double *e, long m, int dir)
{
    long i = dir > 0 ? 0 : m - 1;
    occ_an_biquad_state s = {e[i], e[i], e[i], e[i]};
    for (long k = 0; k < m; k++, i += dir)
        e[i] = occ_an_biquad_step(q, &s, e[i]);
}

int occ_cfc_filter(const double *x, int n, double dt, double cfc, double *y, char *err, size_t errlen)
{
    if (n < 1 || !x || !y)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "CFC filter: need 1 sample, got %d", n);
    occ_an_biquad q;
    int rc = cfc_section(cfc, dt, &q, err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "CFC filter", err, errlen);
    if (rc)
        return rc;
    long pad = decay_samples(&q);
    if (pad > n - 1)
        pad = n - 1;
    long m = n + 2 * pad;
    double *e = malloc((size_t)m * sizeof *e);
    if (!e)
        return occ_errf(err, errlen, OCC_ANALYSIS_ENOMEM, "CFC filter: out of memory (%ld samples)", m);
    /* point reflection about each end sample */
    for (long i = 0; i < n; i++)
        e[pad + i] = x[i];
    for (long k = 1; k <= pad; k++) {
        e[pad - k] = 2 * x[0] - x[k];
        e[pad + n - 1 + k] = 2 * x[n - 1] - x[n - 1 - k];
    }
    run_pass(&q, e, m, 1);
    run_pass(&q, e, m, -1);
    for (long i = 0; i < n; i++)
        y[i] = e[pad + i];
    free(e);
    return 0;
}

double occ_cfc_gain(double cfc, double dt, double f)
{
    occ_an_biquad q;
    if (cfc_section(cfc, dt, &q, NULL, 0) != 0 || !isfinite(f) || f < 0)
        return NAN;
    double re, im;
    occ_an_biquad_response(&q, 2 * OCC_AN_PI * f * dt, &re, &im);
    return re * re + im * im; /* forward and backward: H(z) H(1/z) = |H|^2 on the unit circle */
}
