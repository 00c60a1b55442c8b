/* sickness.c - the 6-DOF subjective vertical conflict (SVC) motion-sickness model; see
 * occusim/analysis.h for the equations.
 *
 * Structure. Bos and Bles (1998) define the conflict between the vertical sensed through the
 * otoliths and canals and the vertical an internal model expects; Kamiji et al. (2007) gave
 * the 6-DOF form with otolith-canal interaction; Inoue, Liu and Wada (SAE 2023-01-0176)
 * revisited it ("IN1") and their co-author's published reference code (T. Wada, MIT
 * licence, 6DoF-SVC_model-IN1_Vestibular) fixes every feedback path used here: the internal
 * gravity estimate is K_vc times the integral of the vertical conflict, which makes every
 * stationary posture an equilibrium with zero conflict. shared/METRICS.md lists the same
 * parameter set without K_vc; its value 5 is that of the IN1 set (Wada, Fujisawa and Doi
 * 2018 also used 5). The equations are implemented from that description; no code is
 * copied (the reference integrates with explicit Euler at 10 ms; here RK4, see below).
 *
 * State (21 values, 7 vectors): canal filter x_scc and its rate, v_s, v_hat, the internal
 * canal model's state x_hscc, the conflict integral x_vc, gravity g in the head frame.
 *   omega_s     = (1/tau_d + 1/tau_a) x_scc' + x_scc / (tau_d tau_a) + omega
 *   x_scc''     = -(1/tau_d + 1/tau_a) x_scc' - x_scc / (tau_d tau_a) - omega
 *   omega_s_hat = (x_hscc + K_w omega + K_wc omega_s) / (1 + K_wc)   (the algebraic loop solved)
 *   x_hscc'     = -(x_hscc + K_w omega + K_wc (omega_s - omega_s_hat)) / tau_d
 *   f_hat       = (K_a a + K_vc x_vc + K_ac (a_s + v_hat)) / (1 + K_ac),  a = f - g, a_s = f - v_s
 *   v_s'        = (f - v_s) / tau_LP - omega_s x v_s
 *   v_hat'      = (f_hat - v_hat) / tau_LP - omega_s_hat x v_hat
 *   x_vc'       = v_s - v_hat
 *   g'          = -omega x g
 * Integration: one classical RK4 step a sample interval with f and omega linear in between
 * (exact for any smooth model to O(dt^4) given such inputs); after each step g is scaled back
 * to |f(0)| (RK4 alone preserves it only to O(dt^5)). The sickness stage is a pure cascade
 * (no feedback into the model), so it runs afterwards on the sampled conflict: the second
 * order lag 1 / (tau_I s + 1)^2 is discretised exactly for an input held constant over each
 * interval at the mean of H at its two ends. */
#include "analysis/an_common.h"
#include "util/errf.h"

#include <math.h>
#include <string.h>

enum { SVC_N = 21 };

occ_svc_def occ_svc_def_default(void)
{
    occ_svc_def d;
    memset(&d, 0, sizeof d);
    d.k_a = 0.1;
    d.k_w = 0.1;
    d.k_wc = 10;
    d.k_ac = 0.5;
    d.k_vc = 5;
    d.tau_lp = 2;
    d.tau_a = 190;
    d.tau_d = 7;
    d.b = 0.5;
    d.tau_i = 720;
    d.p = 85;
    return d;
}

double occ_svc_hill(double conflict, double b)
{
    if (!(b > 0) || !isfinite(b) || !isfinite(conflict))
        return NAN;
    double q = (conflict / b) * (conflict / b);
    return q / (1 + q);
}

static int check_def(const occ_svc_def *d, char *err, size_t errlen)
{
    const struct {
        const char *name;
        double v;
        int strict; /* 1: > 0, 0: >= 0 */
    } p[] = {
        {"k_a", d->k_a, 0},       {"k_w", d->k_w, 0},     {"k_wc", d->k_wc, 0}, {"k_ac", d->k_ac, 0},
        {"k_vc", d->k_vc, 1},     {"tau_lp", d->tau_lp, 1}, {"tau_a", d->tau_a, 1}, {"tau_d", d->tau_d, 1},
        {"b", d->b, 1},           {"tau_i", d->tau_i, 1}, {"p", d->p, 0},
    };
    for (size_t i = 0; i < sizeof p / sizeof p[0]; i++)
        if (!isfinite(p[i].v) || (p[i].strict ? !(p[i].v > 0) : !(p[i].v >= 0)))
            return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "SVC model: %s must be %s (got %g)", p[i].name,
                               p[i].strict ? "> 0" : ">= 0", p[i].v);
    return 0;
}

/* ---- the sickness stage ---- */

/* 1 - e^-x (1 + x) without cancellation for small x (series sum (-1)^k (k-1) x^k / k!). */
static double lag2_gain(double x)
{
    if (x > 0.1)
        return -expm1(-x) - x * exp(-x);
    double term = x * x / 2, s = 0; /* k = 2 term: (k-1) x^k / k! */
    double pow_fact = x * x / 2;    /* x^k / k! */
    for (int k = 2; k < 30 && fabs(term) > 1e-18 * fabs(s); k++) {
        term = (k % 2 ? -1.0 : 1.0) * (k - 1) * pow_fact;
        s += term;
        pow_fact *= x / (k + 1);
    }
    return s;
}

/* The incidence lag P / (tau_I s + 1)^2 as two first-order states, stepped exactly for an
 * input held constant over a step. */
typedef struct lag2 {
    double x, e, g1, g2, p; /* dt / tau_I, e^-x, 1 - e^-x, 1 - e^-x (1 + x), P */
    double y1, y2;
    double h_prev;          /* H at the previous sample */
} lag2;

static void lag2_init(lag2 *l, double dt, const occ_svc_def *d, double h0)
{
    l->x = dt / d->tau_i;
    l->e = exp(-l->x);
    l->g1 = -expm1(-l->x);
    l->g2 = lag2_gain(l->x);
    l->p = d->p;
    l->y1 = l->y2 = 0;
    l->h_prev = h0;
}

/* Advances by one step to the sample whose H is h; returns MSI there (%). */
static double lag2_step(lag2 *l, double h)
{
    double u = 0.5 * (l->h_prev + h); /* the input's mean over the step */
    double y2 = l->e * (l->x * l->y1 + l->y2) + l->g2 * u;
    l->y1 = l->e * l->y1 + l->g1 * u;
    l->y2 = y2;
    l->h_prev = h;
    return l->p * y2;
}

/* H and MSI of n conflict samples; hill and msi may be NULL. */
static void sickness_stage(const double *conflict, int n, double dt, const occ_svc_def *d, double *hill,
                           double *msi)
{
    lag2 l;
    lag2_init(&l, dt, d, occ_svc_hill(conflict[0], d->b));
    if (hill)
        hill[0] = l.h_prev;
    if (msi)
        msi[0] = 0;
    for (int i = 1; i < n; i++) {
        double h = occ_svc_hill(conflict[i], d->b);
        double m = lag2_step(&l, h);
        if (hill)
            hill[i] = h;
        if (msi)
            msi[i] = m;
    }
}

int occ_svc_msi(const double *conflict, int n, double dt, const occ_svc_def *def, double *hill, double *msi,
                char *err, size_t errlen)
{
    if (n < 1 || !conflict)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "SVC MSI: need 1 sample, got %d", n);
    occ_svc_def d = def ? *def : occ_svc_def_default();
    int rc = check_def(&d, err, errlen);
    if (!rc)
        rc = occ_an_check_dt(dt, "SVC MSI", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(conflict, n, 1, "SVC MSI", err, errlen);
    if (rc)
        return rc;
    sickness_stage(conflict, n, dt, &d, hill, msi);
    return 0;
}

/* ---- the vestibular model ---- */

static void cross(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Offsets of the state vectors. */
enum { X_SCC = 0, X_SCC_D = 3, V_S = 6, V_HAT = 9, X_HSCC = 12, X_VC = 15, G_HEAD = 18 };

/* dx/dt of the model for inputs w (angular velocity) and f (specific force). */
static void svc_deriv(const occ_svc_def *d, const double *x, const double *w, const double *f, double *dx)
{
    double c1 = 1 / d->tau_d + 1 / d->tau_a, c0 = 1 / (d->tau_d * d->tau_a);
    double ws[3], wsh[3], fh[3], t1[3], t2[3];
    for (int k = 0; k < 3; k++) {
        ws[k] = c1 * x[X_SCC_D + k] + c0 * x[X_SCC + k] + w[k];
        wsh[k] = (x[X_HSCC + k] + d->k_w * w[k] + d->k_wc * ws[k]) / (1 + d->k_wc);
        double a = f[k] - x[G_HEAD + k], a_s = f[k] - x[V_S + k];
        fh[k] = (d->k_a * a + d->k_vc * x[X_VC + k] + d->k_ac * (a_s + x[V_HAT + k])) / (1 + d->k_ac);
    }
    cross(ws, x + V_S, t1);
    cross(wsh, x + V_HAT, t2);
    double gw[3];
    cross(w, x + G_HEAD, gw);
    for (int k = 0; k < 3; k++) {
        dx[X_SCC + k] = x[X_SCC_D + k];
        dx[X_SCC_D + k] = -c1 * x[X_SCC_D + k] - c0 * x[X_SCC + k] - w[k];
        dx[V_S + k] = (f[k] - x[V_S + k]) / d->tau_lp - t1[k];
        dx[V_HAT + k] = (fh[k] - x[V_HAT + k]) / d->tau_lp - t2[k];
        dx[X_HSCC + k] = -(x[X_HSCC + k] + d->k_w * w[k] + d->k_wc * (ws[k] - wsh[k])) / d->tau_d;
        dx[X_VC + k] = x[V_S + k] - x[V_HAT + k];
        dx[G_HEAD + k] = -gw[k];
    }
}

/* One RK4 step of length h from inputs (w0, f0) to (w1, f1), linear in between. */
static void svc_step(const occ_svc_def *d, double *x, const double *w0, const double *f0, const double *w1,
                     const double *f1, double h)
{
    double k1[SVC_N], k2[SVC_N], k3[SVC_N], k4[SVC_N], xt[SVC_N], wm[3], fm[3];
    for (int k = 0; k < 3; k++) {
        wm[k] = 0.5 * (w0[k] + w1[k]);
        fm[k] = 0.5 * (f0[k] + f1[k]);
    }
    svc_deriv(d, x, w0, f0, k1);
    for (int i = 0; i < SVC_N; i++)
        xt[i] = x[i] + 0.5 * h * k1[i];
    svc_deriv(d, xt, wm, fm, k2);
    for (int i = 0; i < SVC_N; i++)
        xt[i] = x[i] + 0.5 * h * k2[i];
    svc_deriv(d, xt, wm, fm, k3);
    for (int i = 0; i < SVC_N; i++)
        xt[i] = x[i] + h * k3[i];
    svc_deriv(d, xt, w1, f1, k4);
    for (int i = 0; i < SVC_N; i++)
        x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* Writes the per-sample outputs of state x at sample i; returns |dv|. */
static double svc_emit(const double *x, int i, occ_svc_out *o)
{
    double dv[3];
    for (int k = 0; k < 3; k++)
        dv[k] = x[V_S + k] - x[V_HAT + k];
    double c = sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
    for (int k = 0; k < 3; k++) {
        if (o->dv)
            o->dv[3 * i + k] = dv[k];
        if (o->v_s)
            o->v_s[3 * i + k] = x[V_S + k];
        if (o->v_hat)
            o->v_hat[3 * i + k] = x[V_HAT + k];
    }
    if (o->conflict)
        o->conflict[i] = c;
    return c;
}

int occ_svc_run(const double *f, const double *omega, int n, double dt, const occ_svc_def *def, occ_svc_out *out,
                char *err, size_t errlen)
{
    if (n < 1 || !f || !omega)
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL, "SVC model: need 1 sample, got %d", n);
    occ_svc_def d = def ? *def : occ_svc_def_default();
    occ_svc_out none;
    memset(&none, 0, sizeof none);
    occ_svc_out *o = out ? out : &none;
    int rc = check_def(&d, err, errlen);
    if (!rc)
        rc = occ_an_check_dt(dt, "SVC model", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(f, n, 3, "SVC model f", err, errlen);
    if (!rc)
        rc = occ_an_check_finite(omega, n, 3, "SVC model omega", err, errlen);
    if (rc)
        return rc;
    double g0 = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    if (!(g0 > 0))
        return occ_errf(err, errlen, OCC_ANALYSIS_EINVAL,
                           "SVC model: the specific force at the first sample is zero (the head must be at rest)");
    /* the at-rest equilibrium under f(0): v_s = v_hat = g = f(0), integral f(0) / K_vc */
    double x[SVC_N];
    memset(x, 0, sizeof x);
    for (int k = 0; k < 3; k++) {
        x[V_S + k] = x[V_HAT + k] = x[G_HEAD + k] = f[k];
        x[X_VC + k] = f[k] / d.k_vc;
    }
    /* the sickness stage runs alongside, so that no conflict history has to be stored */
    lag2 l;
    lag2_init(&l, dt, &d, occ_svc_hill(svc_emit(x, 0, o), d.b));
    if (o->hill)
        o->hill[0] = l.h_prev;
    if (o->msi)
        o->msi[0] = 0;
    for (int i = 1; i < n; i++) {
        svc_step(&d, x, omega + 3 * (i - 1), f + 3 * (i - 1), omega + 3 * i, f + 3 * i, dt);
        double gn = sqrt(x[G_HEAD] * x[G_HEAD] + x[G_HEAD + 1] * x[G_HEAD + 1] + x[G_HEAD + 2] * x[G_HEAD + 2]);
        for (int k = 0; k < 3; k++)
            x[G_HEAD + k] *= g0 / gn;
        double h = occ_svc_hill(svc_emit(x, i, o), d.b);
        double m = lag2_step(&l, h);
        if (o->hill)
            o->hill[i] = h;
        if (o->msi)
            o->msi[i] = m;
    }
    return 0;
}
