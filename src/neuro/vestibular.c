/* vestibular.c - semicircular canals, otoliths and orientation in space; see occusim/neuro.h
 * and docs/sensors.md.
 *
 * Choices the header leaves open, made here:
 *  - the canal is realised from its transfer function in time-constant form,
 *    k' Tc T2 / T1 s (1 + T1 s) / ((1 + Tc s)(1 + T2 s)), k' = k * 180/pi (rad/s in);
 *  - the otolith is the series adaptation -> (1 + kb C(s)) -> membrane, scaled by
 *    K_OTO / 9.80665; C(s) is Oustaloup's approximation built as first-order sections
 *    (s + w'_k)/(s + w_k) = 1 + (w'_k - w_k)/(s + w_k) in series (the discretisation balances
 *    the matrix it exponentiates, so the cascade is not balanced here); with kb = 0
 *    the fractional block is left out (no states);
 *  - the tilt of an upside-down body (u = -up exactly) turns about the body axis whose
 *    component along up is smallest, made orthogonal to up.
 */
#include "occusim/neuro.h"
#include "util/errf.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NEURO_PI 3.14159265358979323846

static int positive(double v)
{
    return v > 0.0 && isfinite(v);
}

/* ---- canals ---- */

occ_canal_def occ_canal_def_default(occ_afferent set)
{
    /* Schneider et al., as restated in SCIENCE.md section 4 */
    occ_canal_def d;
    if (set == OCC_AFFERENT_IRREGULAR) {
        d.k = 27.09;
        d.T1 = 0.03;
        d.T2 = 0.0006;
    } else {
        d.k = 2.83;
        d.T1 = 0.0175;
        d.T2 = 0.0027;
    }
    d.Tc = 5.7;
    return d;
}

static int canal_check(const occ_canal_def *d, char *err, size_t errlen)
{
    if (!positive(d->k) || !positive(d->T1) || !positive(d->T2) || !positive(d->Tc))
        return occ_errf(err, errlen, -1, "canal: k, T1, T2 and Tc must be > 0 (got %g, %g, %g, %g)", d->k, d->T1,
                    d->T2, d->Tc);
    return 0;
}

int occ_canal_tf(const occ_canal_def *def, occ_tf *out, char *err, size_t errlen)
{
    if (canal_check(def, err, errlen)) return -1;
    double k = def->k * 180.0 / NEURO_PI, g = k * def->Tc * def->T2 / def->T1;
    memset(out, 0, sizeof(*out));
    out->num_degree = out->den_degree = 2;
    /* g s (1 + T1 s) / ((1 + Tc s)(1 + T2 s)) */
    out->num[1] = g;
    out->num[2] = g * def->T1;
    out->den[0] = 1.0;
    out->den[1] = def->Tc + def->T2;
    out->den[2] = def->Tc * def->T2;
    return 0;
}

double occ_canal_midband_gain(const occ_canal_def *def)
{
    return def->k * def->T2 / def->T1;
}

int occ_canal_angle_tf(const occ_canal_def *def, occ_tf *out, char *err, size_t errlen)
{
    if (canal_check(def, err, errlen)) return -1;
    memset(out, 0, sizeof(*out));
    out->num_degree = 1;
    out->den_degree = 2;
    /* Tc (1 + T1 s) / ((1 + Tc s)(1 + T2 s)) */
    out->num[0] = def->Tc;
    out->num[1] = def->Tc * def->T1;
    out->den[0] = 1.0;
    out->den[1] = def->Tc + def->T2;
    out->den[2] = def->Tc * def->T2;
    return 0;
}

/* ---- otoliths ---- */

occ_otolith_def occ_otolith_def_default(occ_afferent set)
{
    /* Fernandez and Goldberg, as restated in SCIENCE.md section 4 */
    occ_otolith_def d;
    if (set == OCC_AFFERENT_IRREGULAR) {
        d.kv = 0.440;
        d.kA = 1.90;
        d.tauA = 101.0;
        d.tauM = 0.009;
        d.K = 20.5;
    } else {
        d.kv = 0.188;
        d.kA = 1.12;
        d.tauA = 69.0;
        d.tauM = 0.016;
        d.K = 25.6;
    }
    /* ASSUMPTIONS, not published: see neuro.h and docs/sensors.md 2.3 */
    d.kb = 1.0;
    d.taub = 1.0;
    d.frac_f_low = 1e-4;
    d.frac_f_high = 1e4;
    d.frac_order = 6;
    return d;
}

/* One section (s + z) / (s + p) = 1 + (z - p) / (s + p). */
static occ_ss section(double z, double p)
{
    occ_ss s = occ_ss_gain(1.0);
    s.n = 1;
    s.A[0] = -p;
    s.B[0] = 1.0;
    s.C[0] = z - p;
    return s;
}

int occ_fractional_ss(double kv, double taub, double f_low, double f_high, int N, occ_ss *out,
                      char *err, size_t errlen)
{
    if (!(kv >= 0.0 && kv < 1.0)) return occ_errf(err, errlen, -1, "fractional: exponent %g outside [0, 1)", kv);
    if (!positive(taub)) return occ_errf(err, errlen, -1, "fractional: taub %g must be > 0", taub);
    if (!positive(f_low) || !positive(f_high) || !(f_low < f_high))
        return occ_errf(err, errlen, -1, "fractional: band %g-%g Hz must have 0 < low < high", f_low, f_high);
    int pairs = 2 * N + 1;
    if (N < 1 || pairs > OCC_SS_MAX_STATES)
        return occ_errf(err, errlen, -1, "fractional: order %d outside 1..%d", N, (OCC_SS_MAX_STATES - 1) / 2);
    double wb = 2.0 * NEURO_PI * f_low, wh = 2.0 * NEURO_PI * f_high, span = wh / wb;
    occ_ss sys = occ_ss_gain(1.0);
    for (int k = -N; k <= N; k++) {
        double zk = wb * pow(span, (k + N + 0.5 * (1.0 - kv)) / pairs);
        double pk = wb * pow(span, (k + N + 0.5 * (1.0 + kv)) / pairs);
        occ_ss sec = section(zk, pk);
        occ_ss_series(&sys, &sec, &sys, NULL, 0); /* cannot overflow: pairs <= max states */
    }
    /* high-frequency gain (taub wh)^kv */
    occ_ss_scale(&sys, pow(taub * wh, kv));
    *out = sys;
    return 0;
}

static int otolith_check(const occ_otolith_def *d, char *err, size_t errlen)
{
    if (!isfinite(d->K) || !(d->kA >= 0.0) || !isfinite(d->kA) || !positive(d->tauA) || !positive(d->tauM))
        return occ_errf(err, errlen, -1, "otolith: K finite, kA >= 0, tauA > 0 and tauM > 0 required");
    if (!isfinite(d->kb)) return occ_errf(err, errlen, -1, "otolith: kb not finite");
    return 0;
}

int occ_otolith_ss(const occ_otolith_def *def, occ_ss *out, char *err, size_t errlen)
{
    if (otolith_check(def, err, errlen)) return -1;
    occ_tf adapt = {1, 1, {1.0, def->kA * def->tauA}, {1.0, def->tauA}};
    occ_tf memb = {0, 1, {1.0}, {1.0, def->tauM}};
    occ_ss a, m, sys;
    if (occ_ss_from_tf(&adapt, &a, err, errlen) || occ_ss_from_tf(&memb, &m, err, errlen)) return -1;
    sys = a;
    if (def->kb != 0.0) {
        /* 1 + kb (taub s)^kv */
        occ_ss frac, one = occ_ss_gain(1.0);
        if (occ_fractional_ss(def->kv, def->taub, def->frac_f_low, def->frac_f_high, def->frac_order, &frac,
                              err, errlen))
            return -1;
        occ_ss_scale(&frac, def->kb);
        if (occ_ss_parallel(&one, &frac, &frac, err, errlen) || occ_ss_series(&sys, &frac, &sys, err, errlen))
            return -1;
    }
    if (occ_ss_series(&sys, &m, &sys, err, errlen)) return -1;
    occ_ss_scale(&sys, def->K / OCC_STANDARD_GRAVITY);
    *out = sys;
    return 0;
}

/* ---- orientation in space ---- */

void occ_specific_force(const double R[9], const double acc_world[3], const double gravity_world[3],
                        double f_body[3])
{
    double v[3];
    for (int i = 0; i < 3; i++) v[i] = acc_world[i] - gravity_world[i];
    for (int i = 0; i < 3; i++) f_body[i] = R[0 * 3 + i] * v[0] + R[1 * 3 + i] * v[1] + R[2 * 3 + i] * v[2];
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* A unit axis orthogonal to the unit e: the body axis least aligned with e, minus its e part. */
static void orthogonal_axis(const double e[3], double axis[3])
{
    int best = 0;
    for (int i = 1; i < 3; i++)
        if (fabs(e[i]) < fabs(e[best])) best = i;
    for (int i = 0; i < 3; i++) axis[i] = (i == best ? 1.0 : 0.0) - e[best] * e[i];
    double n = norm3(axis);
    for (int i = 0; i < 3; i++) axis[i] /= n;
}

int occ_tilt_from_gia(const double f_body[3], const double up[3], double min_gia, double tilt[3])
{
    double nf = norm3(f_body), nu = norm3(up), u[3], e[3], w[3];
    tilt[0] = tilt[1] = tilt[2] = 0.0;
    if (!(nf >= min_gia) || !(nf > 0.0) || !isfinite(nf) || !(nu > 0.0) || !isfinite(nu)) return -1;
    for (int i = 0; i < 3; i++) {
        u[i] = f_body[i] / nf;
        e[i] = up[i] / nu;
    }
    cross3(u, e, w);
    double sn = norm3(w), cs = u[0] * e[0] + u[1] * e[1] + u[2] * e[2];
    double angle = atan2(sn, cs);
    if (sn > 0.0) {
        for (int i = 0; i < 3; i++) tilt[i] = angle * w[i] / sn;
    } else if (cs < 0.0) {
        /* upside down: any horizontal axis; choose one deterministically */
        orthogonal_axis(e, w);
        for (int i = 0; i < 3; i++) tilt[i] = NEURO_PI * w[i];
    }
    return 0;
}

/* ---- the vestibular sensor of one body ---- */

occ_vestibular_def occ_vestibular_def_default(occ_afferent set)
{
    occ_vestibular_def d;
    d.canal = occ_canal_def_default(set);
    d.otolith = occ_otolith_def_default(set);
    d.disc = occ_lti_def_default();
    d.up[0] = 0.0;
    d.up[1] = 1.0;
    d.up[2] = 0.0;
    /* below 0.1 g the direction of the GIA is taken as unusable for tilt (a threshold, not a
       physiological number; see docs/sensors.md 3.1) */
    d.min_gia = 0.1 * OCC_STANDARD_GRAVITY;
    return d;
}

/* Realise and discretise one transfer function; the block must have an equilibrium. */
static int build_tf(const occ_tf *tf, const occ_lti_def *disc, occ_lti *out, const char *what, char *err,
                    size_t errlen)
{
    occ_ss ss;
    if (occ_ss_from_tf(tf, &ss, err, errlen) || occ_lti_init(out, &ss, disc, err, errlen)) return -1;
    if (!out->has_equilibrium) return occ_errf(err, errlen, -1, "%s: no equilibrium", what);
    return 0;
}

int occ_vestibular_init(occ_vestibular *v, const occ_vestibular_def *def, char *err, size_t errlen)
{
    occ_tf tf;
    occ_ss oto;
    memset(v, 0, sizeof(*v));
    if (!(norm3(def->up) > 0.0) || !isfinite(norm3(def->up)))
        return occ_errf(err, errlen, -1, "vestibular: up axis must be a non-zero vector");
    if (!(def->min_gia >= 0.0) || !isfinite(def->min_gia))
        return occ_errf(err, errlen, -1, "vestibular: min_gia %g must be >= 0", def->min_gia);
    if (occ_canal_tf(&def->canal, &tf, err, errlen) || build_tf(&tf, &def->disc, &v->canal, "canal", err, errlen))
        return -1;
    if (occ_canal_angle_tf(&def->canal, &tf, err, errlen) ||
        build_tf(&tf, &def->disc, &v->angle, "canal angle", err, errlen))
        return -1;
    if (occ_otolith_ss(&def->otolith, &oto, err, errlen) || occ_lti_init(&v->otolith, &oto, &def->disc, err, errlen))
        return -1;
    if (!v->otolith.has_equilibrium) return occ_errf(err, errlen, -1, "otolith: no equilibrium");
    memcpy(v->up, def->up, sizeof(v->up));
    v->min_gia = def->min_gia;
    return 0;
}

void occ_vestibular_settle(occ_vestibular *v, const double omega[3], const double f[3])
{
    /* every block was checked for an equilibrium in occ_vestibular_init */
    for (int i = 0; i < 3; i++) {
        occ_lti_settle(&v->canal, &v->canal_x[i], omega[i], NULL, 0);
        occ_lti_settle(&v->angle, &v->angle_x[i], omega[i], NULL, 0);
        occ_lti_settle(&v->otolith, &v->otolith_x[i], f[i], NULL, 0);
    }
}

void occ_vestibular_step(occ_vestibular *v, const double omega[3], const double f[3], occ_vestibular_out *out)
{
    for (int i = 0; i < 3; i++) {
        out->canal[i] = occ_lti_step(&v->canal, &v->canal_x[i], omega[i]);
        out->angle[i] = occ_lti_step(&v->angle, &v->angle_x[i], omega[i]);
        out->otolith[i] = occ_lti_step(&v->otolith, &v->otolith_x[i], f[i]);
    }
    out->tilt_valid = occ_tilt_from_gia(f, v->up, v->min_gia, out->tilt) == 0;
}
