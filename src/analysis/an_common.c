/* an_common.c - messages, argument checks and second-order sections for src/analysis. */
#include "analysis/an_common.h"
#include "util/errf.h"

#include <math.h>
#include <stdio.h>

int occ_an_check_finite(const double *x, int n, int stride, const char *what, char *err,
                        size_t errlen)
{
    for (long i = 0; i < (long)n * stride; i++)
        if (!isfinite(x[i]))
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "%s: sample %ld is not finite (%g)",
                               what, i / stride, x[i]);
    return 0;
}

int occ_an_check_dt(double dt, const char *what, char *err, size_t errlen)
{
    if (isfinite(dt) && dt > 0)
        return 0;
    return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "%s: time step must be > 0 (got %g)", what, dt);
}

int occ_an_bilinear(const double n[3], const double d[3], double w_p, double dt,
                    occ_an_biquad *out)
{
    double k = w_p / tan(0.5 * w_p * dt);
    double k2 = k * k;
    /* substitute s = k (1 - z^-1) / (1 + z^-1) and multiply through by (1 + z^-1)^2 */
    double nb0 = n[2] * k2 + n[1] * k + n[0];
    double nb1 = 2 * (n[0] - n[2] * k2);
    double nb2 = n[2] * k2 - n[1] * k + n[0];
    double da0 = d[2] * k2 + d[1] * k + d[0];
    double da1 = 2 * (d[0] - d[2] * k2);
    double da2 = d[2] * k2 - d[1] * k + d[0];
    if (!(fabs(da0) > 0) || !isfinite(da0))
        return -1;
    out->b0 = nb0 / da0;
    out->b1 = nb1 / da0;
    out->b2 = nb2 / da0;
    out->a1 = da1 / da0;
    out->a2 = da2 / da0;
    return 0;
}

void occ_an_biquad_response(const occ_an_biquad *q, double theta, double *re, double *im)
{
    /* H = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2), z^-k = cos(k theta) - j sin(k theta) */
    double c1 = cos(theta), s1 = sin(theta), c2 = cos(2 * theta), s2 = sin(2 * theta);
    double nr = q->b0 + q->b1 * c1 + q->b2 * c2, ni = -(q->b1 * s1 + q->b2 * s2);
    double dr = 1 + q->a1 * c1 + q->a2 * c2, di = -(q->a1 * s1 + q->a2 * s2);
    double den = dr * dr + di * di;
    *re = (nr * dr + ni * di) / den;
    *im = (ni * dr - nr * di) / den;
}

void occ_an_unwrap(double *ph, int n, int stride)
{
    double prev = NAN, shift = 0;
    for (int k = 0; k < n; k++) {
        double *p = ph + (long)k * stride;
        if (!isfinite(*p))
            continue;
        double v = *p + shift;
        if (isfinite(prev)) {
            /* remove the whole turns of the step from the previous phase */
            double turns = round((v - prev) / (2 * OCC_AN_PI));
            shift -= turns * 2 * OCC_AN_PI;
            v -= turns * 2 * OCC_AN_PI;
        }
        *p = v;
        prev = v;
    }
}
