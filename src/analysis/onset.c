/* onset.c - onset of activity in activation-like or EMG-like signals; see
 * occusim/analysis.h.
 *
 * shared/SCIENCE.md (section 7, after Wochner et al. 2022) asks for a sliding-window test
 * on the rectified signal against h standard deviations of a baseline, without numbers. The
 * form is that of Hodges and Bui (1996): the mean of the rectified signal over a window is
 * compared with mu + h sigma of the baseline. Defaults, assumptions of this implementation
 * (documented in docs/analysis.md): a 25 ms window and h = 3 (values within the ranges
 * Hodges and Bui evaluated), a 100 ms baseline at the start of the record, the offset (the
 * baseline mean of the raw signal) removed before rectification, and a causal window ending
 * at the tested sample. */
#include "analysis/an_common.h"
#include "util/errf.h"

#include <math.h>
#include <string.h>

occ_onset_def occ_onset_def_default(void)
{
    occ_onset_def d;
    memset(&d, 0, sizeof d);
    d.baseline_start = 0;
    d.baseline_end = 0.1;
    d.window = 0.025;
    d.h = 3;
    d.min_delta = 0;
    d.remove_offset = 1;
    return d;
}

int occ_onset_detect(const double *x, int n, double t0, double dt, const occ_onset_def *def, occ_onset *out,
                     char *err, size_t errlen)
{
    if (!out)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "onset: no output");
    memset(out, 0, sizeof *out);
    out->index = -1;
    out->time = NAN;
    if (n < 1 || !x)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "onset: need samples, got %d", n);
    occ_onset_def d = def ? *def : occ_onset_def_default();
    int rc = occ_an_check_dt(dt, "onset", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(x, n, 1, "onset", err, errlen);
    if (rc)
        return rc;
    if (!isfinite(t0) || !isfinite(d.h) || d.h < 0 || !isfinite(d.min_delta) || d.min_delta < 0)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "onset: h and min_delta must be >= 0 (got %g, %g)",
                           d.h, d.min_delta);
    /* baseline samples [b0, b1) and window length in samples */
    double fb0 = d.baseline_start / dt, fb1 = d.baseline_end / dt, fw = d.window / dt;
    if (!isfinite(fb0) || !isfinite(fb1) || fb0 < 0 || !(fb1 > fb0) || fb1 > n + 0.5)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "onset: baseline [%g, %g] s must be an interval inside the record (%g s)",
                           d.baseline_start, d.baseline_end, n * dt);
    long b0 = lround(fb0), b1 = lround(fb1);
    if (b1 > n)
        b1 = n;
    if (b1 - b0 < 2)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "onset: the baseline holds %ld samples, need 2",
                           b1 - b0);
    if (!isfinite(fw) || lround(fw) < 1 || fw > 2e9)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "onset: window %g s must be at least one step", d.window);
    long w = lround(fw);

    /* offset and baseline statistics of the rectified signal */
    double m = 0;
    if (d.remove_offset) {
        for (long i = b0; i < b1; i++)
            m += x[i];
        m /= (double)(b1 - b0);
    }
    double mu = 0, var = 0;
    for (long i = b0; i < b1; i++)
        mu += fabs(x[i] - m);
    mu /= (double)(b1 - b0);
    for (long i = b0; i < b1; i++)
        var += (fabs(x[i] - m) - mu) * (fabs(x[i] - m) - mu);
    double sigma = sqrt(var / (double)(b1 - b0 - 1));
    out->mu = mu;
    out->sigma = sigma;
    out->threshold = mu + fmax(d.h * sigma, d.min_delta);

    /* trailing-window mean of r, tested from the end of the baseline on */
    long start = b1 > w - 1 ? b1 : w - 1;
    if (start >= n)
        return 0; /* no full window after the baseline: nothing to test */
    double s = 0;
    for (long i = start - w + 1; i < start; i++)
        s += fabs(x[i] - m);
    for (long i = start; i < n; i++) {
        s += fabs(x[i] - m);
        if (i - w >= start - w + 1)
            s -= fabs(x[i - w] - m);
        if (s / w > out->threshold) {
            out->found = 1;
            out->index = (int)i;
            out->time = t0 + i * dt;
            break;
        }
    }
    return 0;
}
