/* falling_head.c - inverse dynamics and metrics of the "falling heads" experiment
 * (shared/SCIENCE.md 6.6); definitions in occusim/falling_head.h. Self-contained: it uses
 * only libm. */
#include "occusim/falling_head.h"
#include "util/errf.h"

#include <math.h>
#include <stdio.h>

occ_falling_head_def occ_falling_head_def_default(void)
{
    occ_falling_head_def d;
    d.mass = 4.3;
    d.inertia = 0.022605;
    d.com_offset[0] = 0.0173;
    d.com_offset[1] = 0.063;
    d.gravity[0] = -9.81;
    d.gravity[1] = 0.0;
    d.t_release = 0.0;
    d.t_end = 0.0;
    d.stiffness_window = 0.150;
    return d;
}

/* Second derivative at sample i of a uniform history (n >= 4): central inside, the
 * one-sided four-point formula at the ends (both exact for cubics). */
static double second_diff(const double *x, int n, int i, double h)
{
    double h2 = h * h;
    if (i == 0) return (2 * x[0] - 5 * x[1] + 4 * x[2] - x[3]) / h2;
    if (i == n - 1) return (2 * x[n - 1] - 5 * x[n - 2] + 4 * x[n - 3] - x[n - 4]) / h2;
    return (x[i + 1] - 2 * x[i] + x[i - 1]) / h2;
}

/* Linear interpolation of x at time tq on the uniform grid t0 + i h. */
static double interp(const double *x, int n, double t0, double h, double tq)
{
    double u = (tq - t0) / h;
    int i = (int)floor(u);
    if (i < 0) return x[0];
    if (i >= n - 1) return x[n - 1];
    double f = u - i;
    return x[i] + f * (x[i + 1] - x[i]);
}

static int check_series(const double *x, int n, const char *what, char *err, size_t errlen)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i])) return occ_errf(err, errlen, 1, "falling head: %s[%d] is not finite", what, i);
    return 0;
}

/* Inverse dynamics at sample i: accelerations, joint force and moment on the head. */
typedef struct fh_sample {
    double ax, ay, al, fx, fy, M;
} fh_sample;

static fh_sample dyn_at(const occ_falling_head_input *in, const occ_falling_head_def *def, int n,
                        int i, double h)
{
    fh_sample q;
    q.ax = in->ax ? in->ax[i] : second_diff(in->x, n, i, h);
    q.ay = in->ay ? in->ay[i] : second_diff(in->y, n, i, h);
    q.al = in->alpha ? in->alpha[i] : second_diff(in->phi, n, i, h);
    double rx, ry; /* r = joint - COM, world axes */
    if (in->jx) {
        rx = in->jx[i] - in->x[i];
        ry = in->jy[i] - in->y[i];
    } else {
        double c = cos(in->phi[i]), s = sin(in->phi[i]);
        rx = -(c * def->com_offset[0] - s * def->com_offset[1]);
        ry = -(s * def->com_offset[0] + c * def->com_offset[1]);
    }
    q.fx = def->mass * (q.ax - def->gravity[0]);
    q.fy = def->mass * (q.ay - def->gravity[1]);
    q.M = def->inertia * q.al - rx * q.fy + ry * q.fx;
    return q;
}

int occ_falling_head_analyse(const occ_falling_head_input *in, const occ_falling_head_def *def,
                             double *Fx, double *Fy, double *Mnet, occ_falling_head_result *res,
                             char *err, size_t errlen)
{
    if (!in || !def || !res) return occ_errf(err, errlen, 1, "falling head: NULL argument");
    if (!in->t || !in->x || !in->y || !in->phi)
        return occ_errf(err, errlen, 1, "falling head: t, x, y and phi are required");
    if ((in->jx == NULL) != (in->jy == NULL))
        return occ_errf(err, errlen, 1, "falling head: give both jx and jy or neither");
    int n = in->n;
    if (n < 4) return occ_errf(err, errlen, 1, "falling head: need at least 4 samples (got %d)", n);
    if (!(isfinite(def->mass) && def->mass > 0))
        return occ_errf(err, errlen, 1, "falling head: mass must be > 0 (got %g)", def->mass);
    if (!(isfinite(def->inertia) && def->inertia >= 0))
        return occ_errf(err, errlen, 1, "falling head: inertia must be >= 0 (got %g)", def->inertia);
    double gn = hypot(def->gravity[0], def->gravity[1]);
    if (!(isfinite(gn) && gn > 0)) return occ_errf(err, errlen, 1, "falling head: gravity must be non-zero");
    double win = def->stiffness_window;
    if (!(isfinite(win) && win > 0)) return occ_errf(err, errlen, 1, "falling head: stiffness_window must be > 0");
    const double *chk[] = {in->t, in->x, in->y, in->phi, in->ax, in->ay, in->alpha, in->jx, in->jy};
    const char *names[] = {"t", "x", "y", "phi", "ax", "ay", "alpha", "jx", "jy"};
    for (int k = 0; k < 9; k++)
        if (chk[k] && check_series(chk[k], n, names[k], err, errlen)) return 1;
    const double *t = in->t;
    double h = (t[n - 1] - t[0]) / (n - 1);
    if (!(h > 0)) return occ_errf(err, errlen, 1, "falling head: time must increase");
    for (int i = 1; i < n; i++)
        if (fabs(t[i] - t[i - 1] - h) > 1e-6 * h)
            return occ_errf(err, errlen, 1, "falling head: time is not uniform at sample %d", i);
    double t_rel = def->t_release;
    double t_end = def->t_end > 0 ? def->t_end : t[n - 1];
    if (t_rel < t[0] - 1e-9 * h || t_rel > t[n - 1])
        return occ_errf(err, errlen, 1, "falling head: t_release %g is outside the record [%g, %g]", t_rel,
                       t[0], t[n - 1]);
    if (t_end <= t_rel) return occ_errf(err, errlen, 1, "falling head: t_end must follow t_release");

    double ex = def->gravity[0] / gn, ey = def->gravity[1] / gn;
    double x0 = interp(in->x, n, t[0], h, t_rel), y0 = interp(in->y, n, t[0], h, t_rel);
    double p0 = interp(in->phi, n, t[0], h, t_rel);

    occ_falling_head_result r = {0};
    double best_a = -1, best_al = -1, best_fall = -INFINITY, best_dp = -1;
    /* S fit accumulators; phi is taken relative to phi(t_release), which keeps the sums well
       conditioned */
    double sp = 0, sm = 0, spp = 0, spm = 0, smm = 0;
    int nf = 0, i_first = -1, i_last = -1;
    double t_fit_end = t_rel + win;
    double tol = 1e-9 * h;
    for (int i = 0; i < n; i++) {
        fh_sample q = dyn_at(in, def, n, i, h);
        double ax = q.ax, ay = q.ay, al = q.al, fx = q.fx, fy = q.fy, M = q.M;
        if (Fx) Fx[i] = fx;
        if (Fy) Fy[i] = fy;
        if (Mnet) Mnet[i] = M;
        if (t[i] < t_rel - tol || t[i] > t_end + tol) continue;
        double tr = t[i] - t_rel;
        double a = hypot(ax, ay);
        if (a > best_a) { best_a = a; r.peak_lin_acc = a; r.t_peak_lin_acc = tr; }
        if (fabs(al) > best_al) { best_al = fabs(al); r.peak_rot_acc = al; r.t_peak_rot_acc = tr; }
        double fall = (in->x[i] - x0) * ex + (in->y[i] - y0) * ey;
        if (fall > best_fall) { best_fall = fall; r.max_fall = fall; r.t_max_fall = tr; }
        double dp = in->phi[i] - p0;
        if (fabs(dp) > best_dp) { best_dp = fabs(dp); r.max_dphi = dp; r.t_max_dphi = tr; }
        if (t[i] <= t_fit_end + tol) {
            double q = in->phi[i] - p0;
            sp += q; sm += M; spp += q * q; spm += q * M; smm += M * M;
            if (i_first < 0) i_first = i;
            i_last = i;
            nf++;
        }
    }
    if (nf < 3) return occ_errf(err, errlen, 1, "falling head: fewer than 3 samples in the stiffness window");
    double vpp = spp - sp * sp / nf, vpm = spm - sp * sm / nf, vmm = smm - sm * sm / nf;
    if (!(vpp > 0)) return occ_errf(err, errlen, 1, "falling head: phi does not change in the stiffness window");
    r.S = -vpm / vpp;
    r.S_r2 = vmm > 0 ? vpm * vpm / (vpp * vmm) : 1.0;
    r.n_fit = nf;
    double dphi = in->phi[i_last] - in->phi[i_first];
    r.S_delta = dphi != 0
                    ? -(dyn_at(in, def, n, i_last, h).M - dyn_at(in, def, n, i_first, h).M) / dphi
                    : NAN;
    *res = r;
    return 0;
}
