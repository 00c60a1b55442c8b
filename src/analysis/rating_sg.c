/* rating_sg.c - Sprague-Geers and Russell magnitude, phase and comprehensive errors
 * (definitions in shared/METRICS.md; on a uniform grid the time integrals are sums, the
 * common factor dt cancelling in every ratio). */
#include <math.h>
#include <string.h>

#include "analysis/rating_common.h"
#include "util/errf.h"

/* psi_mm = sum m^2, psi_cc = sum c^2, psi_mc = sum m c. */
typedef struct psi_sums {
    double mm, cc, mc;
} psi_sums;

static int psi(const double *m, const double *c, int n, const char *who, psi_sums *p, char *err,
               size_t errlen)
{
    if (n < 1)
        return occ_errf(err, errlen, OCC_RATING_EINVAL, "%s: %d samples (at least 1 needed)", who, n);
    int st = occ_rating_check_finite(m, n, "measured curve", err, errlen);
    if (!st)
        st = occ_rating_check_finite(c, n, "computed curve", err, errlen);
    if (st)
        return st;
    p->mm = p->cc = p->mc = 0;
    for (int i = 0; i < n; i++) {
        p->mm += m[i] * m[i];
        p->cc += c[i] * c[i];
        p->mc += m[i] * c[i];
    }
    if (p->mm == 0 || p->cc == 0)
        return occ_errf(err, errlen, OCC_RATING_EINVAL,
                               "%s: the %s curve is zero everywhere (the errors are undefined)", who,
                               p->mm == 0 ? "measured" : "computed");
    return 0;
}

/* arccos(psi_mc / sqrt(psi_mm psi_cc)) / pi, the argument clamped to [-1, 1] against rounding. */
static double phase_error(const psi_sums *p)
{
    double r = p->mc / sqrt(p->mm * p->cc);
    r = r > 1 ? 1 : (r < -1 ? -1 : r);
    return acos(r) / OCC_RATING_PI;
}

int occ_sprague_geers(const double *m, const double *c, int n, occ_sprague_geers_result *out, char *err,
                      size_t errlen)
{
    memset(out, 0, sizeof *out);
    psi_sums p;
    int st = psi(m, c, n, "sprague-geers", &p, err, errlen);
    if (st)
        return st;
    out->M = sqrt(p.cc / p.mm) - 1;
    out->P = phase_error(&p);
    out->C = sqrt(out->M * out->M + out->P * out->P);
    return 0;
}

int occ_russell(const double *m, const double *c, int n, occ_russell_result *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    psi_sums p;
    int st = psi(m, c, n, "russell", &p, err, errlen);
    if (st)
        return st;
    double mag = (p.cc - p.mm) / sqrt(p.cc * p.mm);
    out->RM = (mag < 0 ? -1 : 1) * log10(1 + fabs(mag));
    out->RP = phase_error(&p);
    out->RC = sqrt(OCC_RATING_PI / 4 * (out->RM * out->RM + out->RP * out->RP));
    return 0;
}
