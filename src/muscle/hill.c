/* hill.c - Millard 2012 equilibrium muscle, activation dynamics, proprioceptors and the
 * muscle_params.csv reader; see muscle.h and docs/muscles.md.
 *
 * The muscle follows OpenSim 4's Millard2012EquilibriumMuscle and
 * MuscleFixedWidthPennationModel (opensim-core). Where this file differs (the integrator, the
 * root finders, the static-only equilibrium), docs/muscles.md says so. */
#include "occusim/muscle.h"
#include "util/errf.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* OpenSim's threshold below which fiber_damping means "no damping" */
#define MIN_DAMPING 0.001

static const double HALF_PI = 1.57079632679489661923;

static double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* ==== parameters ==== */

occ_muscle_params occ_muscle_params_default(void)
{
    occ_muscle_params p;
    memset(&p, 0, sizeof p);
    p.max_contraction_velocity = 10.0;
    p.fiber_damping = 0.1;
    p.activation_time_constant = 0.010;
    p.deactivation_time_constant = 0.040;
    p.minimum_activation = 0.01;
    p.default_activation = 0.05;
    p.default_fiber_length = NAN;
    p.maximum_pennation_angle = acos(0.1);
    p.ignore_tendon_compliance = 0;
    p.ignore_activation_dynamics = 0;
    p.applies_force = 1;
    p.activation_model = OCC_ACTIVATION_CONSTANT_TAU;
    p.afl = occ_afl_params_default();
    p.fv = occ_fv_params_default();
    p.fpe = occ_fpe_params_default();
    p.tfl = occ_tfl_params_default();
    return p;
}

/* The scalar rules of OpenSim's property checks; NULL if all hold. */
static const char *scalar_rule(const occ_muscle_params *p)
{
    if (!(p->max_isometric_force > 0.0 && isfinite(p->max_isometric_force)))
        return "max_isometric_force must be > 0";
    if (!(p->optimal_fiber_length > 0.0 && isfinite(p->optimal_fiber_length)))
        return "optimal_fiber_length must be > 0";
    if (!(p->tendon_slack_length > 0.0 && isfinite(p->tendon_slack_length)))
        return "tendon_slack_length must be > 0";
    if (!(p->pennation_angle_at_optimal >= 0.0 && p->pennation_angle_at_optimal < HALF_PI - 1e-12))
        return "pennation_angle_at_optimal must be in [0, pi/2)";
    if (!(p->maximum_pennation_angle >= 0.0 && p->maximum_pennation_angle <= HALF_PI))
        return "maximum_pennation_angle must be in [0, pi/2]";
    if (!(p->max_contraction_velocity > 0.0 && isfinite(p->max_contraction_velocity)))
        return "max_contraction_velocity must be > 0";
    if (!(p->fiber_damping >= 0.0 && isfinite(p->fiber_damping)))
        return "fiber_damping must be >= 0";
    if (!(p->activation_time_constant > 0.0) || !(p->deactivation_time_constant > 0.0))
        return "activation and deactivation time constants must be > 0";
    if (!(p->minimum_activation >= 0.0 && p->minimum_activation < 1.0))
        return "minimum_activation must be in [0, 1)";
    if (!(isnan(p->default_fiber_length) || p->default_fiber_length > 0.0))
        return "default_fiber_length must be > 0 (or NaN for optimal_fiber_length)";
    if (p->activation_model != OCC_ACTIVATION_CONSTANT_TAU && p->activation_model != OCC_ACTIVATION_OPENSIM)
        return "unknown activation_model";
    return NULL;
}

/* Adjustments OpenSim makes in Millard2012EquilibriumMuscle::extendFinalizeFromProperties. */
static void opensim_adjust(occ_muscle_params *p)
{
    if (p->fiber_damping < MIN_DAMPING)
        p->fiber_damping = 0.0;
    p->afl.minimum_value = 0.0;
    p->fv.concentric_slope_at_vmax = 0.0;
    p->fv.eccentric_slope_at_vmax = 0.0;
}

/* The four curves, each copied from `like` when its parameters are the same (all doubles,
 * compared bit for bit), else built. */
static int build_curves(occ_muscle *m, const occ_muscle *like, char *err, size_t errlen)
{
    int rc;
    if ((rc = occ_fpe_params_resolve(&m->p.fpe, err, errlen)) || (rc = occ_tfl_params_resolve(&m->p.tfl, err, errlen)))
        return rc;
#define SAME(field) (like && memcmp(&like->p.field, &m->p.field, sizeof m->p.field) == 0)
    if (SAME(afl)) m->f_al = like->f_al;
    else if ((rc = occ_curve_active_force_length(&m->f_al, &m->p.afl, err, errlen))) return rc;
    if (SAME(fv)) m->f_v = like->f_v;
    else if ((rc = occ_curve_force_velocity(&m->f_v, &m->p.fv, err, errlen))) return rc;
    if (SAME(fpe)) m->f_pe = like->f_pe;
    else if ((rc = occ_curve_fiber_force_length(&m->f_pe, &m->p.fpe, err, errlen))) return rc;
    if (SAME(tfl)) m->f_t = like->f_t;
    else if ((rc = occ_curve_tendon_force_length(&m->f_t, &m->p.tfl, err, errlen))) return rc;
#undef SAME
    return OCC_MUSCLE_OK;
}

/* Fixed-width pennation constants and the minimum fibre length (OpenSim). */
static void pennation_setup(occ_muscle *m)
{
    const occ_muscle_params *p = &m->p;
    m->height = p->optimal_fiber_length * sin(p->pennation_angle_at_optimal);
    m->sin_max_pennation = sin(p->maximum_pennation_angle);
    double lmin_pen = p->maximum_pennation_angle > 1e-14 ? m->height / m->sin_max_pennation
                                                        : 0.01 * p->optimal_fiber_length;
    double lmin_act = p->afl.min_norm_active_fiber_length * p->optimal_fiber_length;
    m->min_fiber_length = fmax(1e-14, fmax(lmin_act, lmin_pen));
    m->min_fiber_length_along_tendon =
        m->min_fiber_length * cos(occ_muscle_pennation(m, m->min_fiber_length));
    m->inv_velocity_scale = 1.0 / (p->optimal_fiber_length * p->max_contraction_velocity);
    m->inv_optimal_fiber_length = 1.0 / p->optimal_fiber_length;
}

int occ_muscle_init(occ_muscle *m, const occ_muscle_params *p, char *err, size_t errlen)
{
    return occ_muscle_init_like(m, p, NULL, err, errlen);
}

int occ_muscle_init_like(occ_muscle *m, const occ_muscle_params *p, const occ_muscle *like, char *err,
                         size_t errlen)
{
    const char *why = scalar_rule(p);
    if (why) {
        occ_errf(err, errlen, 0, "muscle '%s': %s", p->name, why);
        return OCC_MUSCLE_EPARAM;
    }
    memset(m, 0, sizeof *m);
    m->p = *p;
    m->p.name[OCC_MUSCLE_NAME_MAX - 1] = '\0';
    opensim_adjust(&m->p);
    if (!m->p.ignore_tendon_compliance && m->p.fiber_damping < MIN_DAMPING) {
        occ_errf(err, errlen, 0, "muscle '%s': the compliant tendon needs fiber_damping >= %g "
                "(the undamped model is not implemented)", p->name, MIN_DAMPING);
        return OCC_MUSCLE_ECONFIG;
    }
    char cerr[200] = "";
    int rc = build_curves(m, like, cerr, sizeof cerr);
    if (rc) {
        occ_errf(err, errlen, 0, "muscle '%s': %s", p->name, cerr);
        return rc;
    }
    pennation_setup(m);
    return OCC_MUSCLE_OK;
}

double occ_muscle_pennation(const occ_muscle *m, double l)
{
    if (m->p.pennation_angle_at_optimal <= DBL_EPSILON)
        return 0.0;
    /* OpenSim: asin(h / l) until it reaches the maximum pennation angle */
    double s = l > 0.0 ? m->height / l : 1.0;
    return s < m->sin_max_pennation ? asin(s) : m->p.maximum_pennation_angle;
}

/* ==== shared evaluation pieces ==== */

static int finite3(double a, double b, double c) { return isfinite(a) && isfinite(b) && isfinite(c); }

/* Elastic energies (OpenSim calcMusclePotentialEnergyInfo scaling: F_max l_opt and F_max l_s),
 * used where the curve values were not evaluated with their integrals (the end of a compliant
 * step). The integrals run from 1 + e0 (f_PE's x_lo) and from 1 (f_T's x_lo). */
static void energies(const occ_muscle *m, occ_muscle_out *o, int compliant)
{
    const occ_muscle_params *p = &m->p;
    o->fiber_potential_energy = p->max_isometric_force * p->optimal_fiber_length
                              * occ_curve_integral(&m->f_pe, m->f_pe.x_lo, o->norm_fiber_length);
    o->tendon_potential_energy = 0.0;
    if (compliant)
        o->tendon_potential_energy = p->max_isometric_force * p->tendon_slack_length
            * occ_curve_integral(&m->f_t, 1.0, o->tendon_length / p->tendon_slack_length);
}

/* Pennation angle and its cosine at l (>= l_min), constant thickness. cos(asin(s)) is
 * sqrt((1 - s)(1 + s)): one sqrt instead of a cos, and no cancellation near s = 1; the result
 * differs from cos(asin(s)) by rounding only (a few ulp; near alpha_max = 84 deg, where the
 * old form amplified the rounding of s by tan^2(alpha) ~ 100, by up to ~1e-14 relative). */
static double pennation_cos(const occ_muscle *m, double l, double *cos_out)
{
    if (m->p.pennation_angle_at_optimal <= DBL_EPSILON) {
        *cos_out = 1.0;
        return 0.0;
    }
    double s = l > 0.0 ? m->height / l : 1.0;
    if (s < m->sin_max_pennation) {
        *cos_out = sqrt((1.0 - s) * (1.0 + s));
        return asin(s);
    }
    *cos_out = cos(m->p.maximum_pennation_angle);
    return m->p.maximum_pennation_angle;
}

/* Fibre length, pennation and curve values at l_M (already clamped); pe_area (may be NULL)
 * receives the integral of f_PE from its x_lo, from the same table look-up as f_PE. */
static void fiber_geometry(const occ_muscle *m, double l, occ_muscle_out *o, double *dfal,
                           double *dfpe, double *pe_area)
{
    o->fiber_length = l;
    o->norm_fiber_length = l / m->p.optimal_fiber_length;
    o->pennation = pennation_cos(m, l, &o->cos_pennation);
    o->fiber_length_along_tendon = l * o->cos_pennation;
    o->f_al = occ_curve_eval(&m->f_al, o->norm_fiber_length, dfal);
    o->f_pe = occ_curve_eval_integral(&m->f_pe, o->norm_fiber_length, dfpe, pe_area);
}

/* Fibre force parts from the normalised velocity (fills f_v and the forces). */
static double fiber_forces(const occ_muscle *m, double a, double vn, occ_muscle_out *o, double *dfv)
{
    double fmax = m->p.max_isometric_force;
    o->f_v = occ_curve_eval(&m->f_v, vn, dfv);
    o->active_fiber_force = fmax * a * o->f_al * o->f_v;
    o->passive_fiber_force = fmax * o->f_pe;
    o->damping_fiber_force = fmax * m->p.fiber_damping * vn;
    o->fiber_force = o->active_fiber_force + o->passive_fiber_force + o->damping_fiber_force;
    return o->fiber_force;
}

/* ==== rigid tendon ==== */

int occ_muscle_rigid(const occ_muscle *m, double lmt, double vmt, double a, occ_muscle_out *o)
{
    if (!finite3(lmt, vmt, a)) {
        memset(o, 0, sizeof *o);
        return OCC_MUSCLE_EINPUT;
    }
    /* Every output is assigned below, from locals (no clearing memset first: it was a library
     * call, and narrow reads of fields its wide stores had written stalled store forwarding;
     * together ~9 ns). The ints and the struct's tail padding are cleared with one small
     * store so that equal inputs give equal bytes. */
    memset(&o->clamped, 0, sizeof *o - offsetof(occ_muscle_out, clamped));
    const occ_muscle_params *p = &m->p;
    double ls = p->tendon_slack_length, fmax = p->max_isometric_force;
    double lopt = p->optimal_fiber_length, lmin = m->min_fiber_length;
    double act = clampd(a, p->minimum_activation, 1.0);
    double lat = lmt - ls, h = m->height;
    /* constant thickness: l_M^2 = h^2 + (L_MT - l_s)^2, never below the minimum. sqrt rather
     * than hypot: the operands are lengths (mm to m), far from overflow and underflow, where the
     * two differ by one rounding at most, and hypot costs several times more. With h = 0
     * (32 of the 72 Mortensen muscles) l_M is lat itself, as hypot(0, lat) and sqrt(lat^2)
     * are exactly, and the sqrt's latency is off the path to the curve look-ups. */
    double l = lat > 0.0 ? (h > 0.0 ? sqrt(h * h + lat * lat) : lat) : 0.0;
    if (l < lmin)
        l = lmin;
    /* one reciprocal serves the pennation, the partials and (through 1/l_opt, 1/(l_opt v_max)
     * cached by occ_muscle_init) the normalisations: the divider was the busiest unit here,
     * and a division on the path to the curve look-ups costs its full latency. Each product
     * differs from the quotient by one rounding at most. */
    double il = 1.0 / l, pen, c;
    if (l == lmin || p->pennation_angle_at_optimal <= DBL_EPSILON) {
        pen = pennation_cos(m, l, &c);
    } else {
        /* sin(alpha) = h / l and cos(alpha) = lat / l on the right triangle itself: no
         * trigonometric call except the asin for the reported angle (which nothing below
         * waits for) */
        double s = h * il;
        if (s < m->sin_max_pennation) {
            pen = asin(s);
            c = lat * il;
        } else {
            pen = p->maximum_pennation_angle;
            c = cos(p->maximum_pennation_angle);
        }
    }
    double ln = l * m->inv_optimal_fiber_length, lat_f = l * c, lt = lmt - lat_f;
    int slack = lt < ls * (1.0 - 1e-12);
    double v = slack ? 0.0 : vmt * c;
    int clamped = l <= lmin && v <= 0.0;
    if (clamped)
        v = 0.0;
    double vn = v * m->inv_velocity_scale;
    /* the three curves in one batch (their look-ups overlap), f_PE with its integral */
    const occ_curve *curves[3] = {&m->f_al, &m->f_pe, &m->f_v};
    double xs[3] = {ln, ln, vn};
    occ_curve_value cv[3];
    occ_curve_eval_batch(3, curves, xs, 2u, cv);
    double fal = cv[0].y, fpe = cv[1].y, fv = cv[2].y;
    double active = fmax * act * fal * fv, passive = fmax * fpe;
    double damping = fmax * p->fiber_damping * vn;
    double ff = active + passive + damping;
    /* OpenSim: with a rigid tendon the damping may not make the fibre push. Selections
     * rather than branches here and for the partials: whether the fibre saturates depends on
     * the data from call to call, and a mispredicted branch costs as much as the partials. */
    int saturated = ff < 0.0;
    damping = saturated ? -active - passive : damping;
    ff = saturated ? 0.0 : ff;
    double force = ff * c;
    /* partial derivatives at fixed activation (docs/muscles.md 1.4); 0 while slack, clamped
     * or saturated */
    double s2 = 1.0 - c * c, ivs = m->inv_velocity_scale;
    double dn_dl = (act * cv[0].dydx * fv + cv[1].dydx) * m->inv_optimal_fiber_length;
    double dn_dv = act * fal * cv[2].dydx + p->fiber_damping; /* per unit v_norm */
    double dvn_dL = vmt * s2 * il * ivs;
    int moving = !slack && !clamped && !saturated;
    /* F_max N s^2 / l_M with F_max N = ff */
    o->dforce_dlength = moving ? fmax * (dn_dl * c + dn_dv * dvn_dL) * c + ff * s2 * il : 0.0;
    o->dforce_dvelocity = moving ? fmax * dn_dv * c * c * ivs : 0.0;
    o->force = force;
    o->activation = act;
    o->fiber_length = l;
    o->fiber_velocity = v;
    o->norm_fiber_length = ln;
    o->norm_fiber_velocity = vn;
    o->pennation = pen;
    o->cos_pennation = c;
    o->fiber_length_along_tendon = lat_f;
    /* v / cos(alpha): the path velocity itself while the fibre moves with the path (the rigid
     * tendon does not stretch, so its velocity is 0), else 0 */
    o->fiber_velocity_along_tendon = slack || clamped ? 0.0 : vmt;
    o->tendon_length = lt;
    o->tendon_velocity = vmt - o->fiber_velocity_along_tendon;
    o->f_al = fal;
    o->f_v = fv;
    o->f_pe = fpe;
    o->f_t = force / fmax;
    o->active_fiber_force = active;
    o->passive_fiber_force = passive;
    o->damping_fiber_force = damping;
    o->fiber_force = ff;
    /* the elastic energy F_max l_opt * integral of f_PE from 1 + e0 (its x_lo), from the f_PE
     * look-up above; the rigid tendon stores none */
    o->fiber_potential_energy = fmax * lopt * cv[1].integral;
    o->tendon_potential_energy = 0.0;
    o->clamped = clamped;
    o->tendon_slack = slack;
    o->saturated = saturated;
    return OCC_MUSCLE_OK;
}

/* ==== compliant tendon ==== */

/* The normalised fibre velocity that balances fibre and tendon (Millard 2013 eq. 8):
 * a_fal f_v(v) + beta v = target, the left side strictly increasing. Since 0 <= f_v <= f_max,E
 * (zero end slopes) the root lies in [(target - a_fal f_max,E) / beta, target / beta]. */
static int solve_norm_velocity(const occ_muscle *m, double a_fal, double target, double guess,
                               double *vn_out)
{
    double beta = m->p.fiber_damping;
    double fe = m->p.fv.max_eccentric_velocity_force_multiplier;
    double hi = target / beta, lo = (target - a_fal * fe) / beta;
    if (a_fal <= 0.0) {
        *vn_out = hi;
        return OCC_MUSCLE_OK;
    }
    double v = clampd(isfinite(guess) ? guess : 0.0, lo, hi);
    double tol = 1e-14 * fmax(1.0, fabs(target));
    for (int it = 0; it < 200; it++) {
        double dfv;
        double g = a_fal * occ_curve_eval(&m->f_v, v, &dfv) + beta * v - target;
        if (fabs(g) <= tol) {
            *vn_out = v;
            return OCC_MUSCLE_OK;
        }
        if (g < 0.0) lo = v; else hi = v;
        double vn = v - g / (a_fal * dfv + beta);
        if (!(vn > lo && vn < hi))
            vn = 0.5 * (lo + hi);
        if (hi - lo <= 4.0 * DBL_EPSILON * fmax(1.0, fabs(v))) {
            *vn_out = vn;
            return OCC_MUSCLE_OK;
        }
        v = vn;
    }
    return OCC_MUSCLE_ENOCONV;
}

/* d(v_M)/d(l_M) at fixed inputs: the implicit derivative of
 * g(v_N, l) = N(v_N, l) cos(alpha) - f_t(l_T / l_s) = 0, with d(l cos alpha)/dl = 1 / cos(alpha)
 * and d(cos alpha)/dl = sin^2(alpha) / (l cos(alpha)) for constant thickness. */
static double compliant_dv_dl(const occ_muscle *m, const occ_muscle_out *o, double dfal,
                              double dfpe, double dft, double dfv)
{
    const occ_muscle_params *p = &m->p;
    double c = o->cos_pennation, s2 = 1.0 - c * c, l = o->fiber_length;
    double n = o->fiber_force / p->max_isometric_force;
    double g_l = (o->activation * dfal * o->f_v + dfpe) * c / p->optimal_fiber_length
               + n * s2 / (l * c) + dft / (p->tendon_slack_length * c);
    double g_v = (o->activation * o->f_al * dfv + p->fiber_damping) * c;
    return -p->optimal_fiber_length * p->max_contraction_velocity * g_l / g_v;
}

/* The compliant evaluation. Inside the step solver (dv_dl not NULL) it also gives
 * d(v_M)/d(l_M), starts the velocity solve from vn_guess (NaN: from 0) and skips the energies. */
static int compliant_core(const occ_muscle *m, double lstate, double lmt, double vmt, double a,
                          double vn_guess, occ_muscle_out *o, double *dv_dl)
{
    memset(o, 0, sizeof *o);
    if (dv_dl) *dv_dl = 0.0;
    if (!finite3(lstate, lmt, vmt) || !isfinite(a))
        return OCC_MUSCLE_EINPUT;
    const occ_muscle_params *p = &m->p;
    if (p->fiber_damping < MIN_DAMPING)
        return OCC_MUSCLE_ECONFIG;
    double ls = p->tendon_slack_length, fmax = p->max_isometric_force;
    o->activation = clampd(a, p->minimum_activation, 1.0);
    double l = lstate > m->min_fiber_length ? lstate : m->min_fiber_length;
    double dfal, dfpe, dft, dfv, pe_area, t_area;
    /* outside the step solver the energies come with the curve values (one look-up each) */
    fiber_geometry(m, l, o, &dfal, &dfpe, dv_dl ? NULL : &pe_area);
    o->tendon_length = lmt - o->fiber_length_along_tendon;
    o->f_t = occ_curve_eval_integral(&m->f_t, o->tendon_length / ls, &dft, dv_dl ? NULL : &t_area);
    double vn;
    int rc = solve_norm_velocity(m, o->activation * o->f_al, o->f_t / o->cos_pennation - o->f_pe,
                                 vn_guess, &vn);
    if (rc)
        return rc;
    /* OpenSim: a fibre at its minimum length may not shorten further */
    o->clamped = (l <= m->min_fiber_length && vn <= 0.0) || lstate < m->min_fiber_length;
    if (o->clamped)
        vn = 0.0;
    o->norm_fiber_velocity = vn;
    o->fiber_velocity = vn * p->optimal_fiber_length * p->max_contraction_velocity;
    o->fiber_velocity_along_tendon = o->fiber_velocity / o->cos_pennation;
    o->tendon_velocity = vmt - o->fiber_velocity_along_tendon;
    fiber_forces(m, o->activation, vn, o, &dfv);
    o->force = fmax * o->f_t;
    o->dforce_dlength = fmax * dft / ls;
    if (!dv_dl) { /* integrals from 1 + e0 and from 1, f_PE's and f_T's x_lo, as energies() */
        o->fiber_potential_energy = fmax * p->optimal_fiber_length * pe_area;
        o->tendon_potential_energy = fmax * ls * t_area;
    } else if (!o->clamped)
        *dv_dl = compliant_dv_dl(m, o, dfal, dfpe, dft, dfv);
    return OCC_MUSCLE_OK;
}

int occ_muscle_compliant(const occ_muscle *m, double fiber_length, double lmt, double vmt,
                         double a, occ_muscle_out *out)
{
    return compliant_core(m, fiber_length, lmt, vmt, a, NAN, out, NULL);
}

/* Static balance H(l) = (a f_al + f_pe) cos(alpha) - f_t and dH/dl. */
static double static_balance(const occ_muscle *m, double l, double lmt, double a, double *dh)
{
    occ_muscle_out o;
    double dfal, dfpe, dft;
    fiber_geometry(m, l, &o, &dfal, &dfpe, NULL);
    double c = o.cos_pennation, s2 = 1.0 - c * c, ls = m->p.tendon_slack_length;
    double ft = occ_curve_eval(&m->f_t, (lmt - o.fiber_length_along_tendon) / ls, &dft);
    double n = a * o.f_al + o.f_pe;
    *dh = (a * dfal + dfpe) * c / m->p.optimal_fiber_length + n * s2 / (l * c) + dft / (ls * c);
    return n * c - ft;
}

int occ_muscle_equilibrium(const occ_muscle *m, double lmt, double a, double *fiber_length)
{
    if (!isfinite(lmt) || !isfinite(a))
        return OCC_MUSCLE_EINPUT;
    a = clampd(a, m->p.minimum_activation, 1.0);
    double lat = lmt - m->p.tendon_slack_length;
    /* the tendon is slack even with the shortest fibre */
    if (lat <= m->min_fiber_length_along_tendon) {
        *fiber_length = m->min_fiber_length;
        return OCC_MUSCLE_OK;
    }
    double lo = m->min_fiber_length, hi = hypot(m->height, lat);
    double l = 0.5 * (lo + hi);
    for (int it = 0; it < 200; it++) {
        double dh, h = static_balance(m, l, lmt, a, &dh);
        if (fabs(h) <= 1e-13) {
            *fiber_length = l;
            return OCC_MUSCLE_OK;
        }
        if (h < 0.0) lo = l; else hi = l;
        double ln = dh > 0.0 ? l - h / dh : -1.0;
        if (!(ln > lo && ln < hi))
            ln = 0.5 * (lo + hi);
        if (hi - lo <= 4.0 * DBL_EPSILON * l) {
            *fiber_length = ln;
            return OCC_MUSCLE_OK;
        }
        l = ln;
    }
    return OCC_MUSCLE_ENOCONV;
}

/* ---- the implicit step ---- */

/* r(l) = l - base - gh v(l) and dr/dl at one stage's inputs, with the evaluation in *o; *vn
 * carries the normalised fibre velocity from call to call as the velocity solver's guess. */
static int stage_residual(const occ_muscle *m, double l, double base, double gh,
                          const occ_mt_input *in, double *vn, occ_muscle_out *o, double *r, double *dr)
{
    double dvdl;
    int rc = compliant_core(m, l, in->length, in->velocity, in->activation, *vn, o, &dvdl);
    if (rc)
        return rc;
    *vn = o->norm_fiber_velocity;
    *r = l - base - gh * o->fiber_velocity;
    *dr = 1.0 - gh * dvdl;
    return OCC_MUSCLE_OK;
}

/* Solve l = base + gh v(l) for l >= l_min by Newton from the guess x, kept inside the bracket
 * [lo, hi] that the signs of r build up (r < 0 below the root). r(l_min) is looked at only
 * when Newton heads below l_min: r(l_min) >= 0 means the fibre is held at l_min. While no upper
 * bound is known, steps that leave the bracket expand upwards. Converged when |r| is below
 * 1e-13 l_opt (the fibre length to 1e-13 relative). *o is the evaluation at the solution. */
static int stage_solve(const occ_muscle *m, double base, double gh, const occ_mt_input *in,
                       double x, double *vn, double *l_out, occ_muscle_out *o)
{
    double lmin = m->min_fiber_length, lopt = m->p.optimal_fiber_length;
    double vscale = lopt * m->p.max_contraction_velocity;
    double lo = lmin, hi = INFINITY, r, dr;
    int lo_known = 0, rc;
    x = fmax(x, lmin);
    for (int it = 0;; it++) {
        if ((rc = stage_residual(m, x, base, gh, in, vn, o, &r, &dr)))
            return rc;
        if (fabs(r) <= 1e-13 * lopt || hi - lo <= 4.0 * DBL_EPSILON * x)
            break;
        if (it == 100)
            return OCC_MUSCLE_ENOCONV;
        if (r < 0.0) { lo = x; lo_known = 1; } else hi = x;
        double xn = dr > 0.0 ? x - r / dr : -INFINITY;
        if (!(xn > lo) && !lo_known) {
            double rmin, drmin, vnmin = *vn;
            occ_muscle_out omin;
            if ((rc = stage_residual(m, lmin, base, gh, in, &vnmin, &omin, &rmin, &drmin)))
                return rc;
            if (rmin >= 0.0) { /* the fibre is held at its minimum length */
                x = lmin;
                *o = omin;
                *vn = vnmin;
                break;
            }
            lo_known = 1;
        }
        if (!(xn > lo && xn < hi))
            xn = isfinite(hi) ? 0.5 * (lo + hi) : x + fmax(2.0 * (x - lo), 1e-3 * lopt);
        /* the velocity solver's next guess, from dv/dl = (1 - dr/dl) / gh */
        if (!o->clamped)
            *vn += (1.0 - dr) / gh / vscale * (xn - x);
        x = xn;
    }
    *l_out = x;
    return OCC_MUSCLE_OK;
}

/* Inputs at fraction s of the step: cubic Hermite L_MT (and its rate), linear a. */
static occ_mt_input interpolate_input(const occ_mt_input *a, const occ_mt_input *b, double s, double h)
{
    double s2 = s * s, s3 = s2 * s;
    occ_mt_input r;
    r.length = (2 * s3 - 3 * s2 + 1) * a->length + (s3 - 2 * s2 + s) * h * a->velocity
             + (-2 * s3 + 3 * s2) * b->length + (s3 - s2) * h * b->velocity;
    r.velocity = ((6 * s2 - 6 * s) * a->length + (-6 * s2 + 6 * s) * b->length) / h
               + (3 * s2 - 4 * s + 1) * a->velocity + (3 * s2 - 2 * s) * b->velocity;
    r.activation = a->activation + s * (b->activation - a->activation);
    return r;
}

int occ_muscle_compliant_step(const occ_muscle *m, double *fiber_length, double h,
                              const occ_mt_input *start, const occ_mt_input *end,
                              occ_muscle_out *out)
{
    if (!(h > 0.0) || !isfinite(h) || !isfinite(*fiber_length) ||
        !finite3(start->length, start->velocity, start->activation) ||
        !finite3(end->length, end->velocity, end->activation))
        return OCC_MUSCLE_EINPUT;
    if (m->p.fiber_damping < MIN_DAMPING)
        return OCC_MUSCLE_ECONFIG;
    /* Alexander's SDIRK2: c = (g, 1), A = [[g, 0], [1 - g, g]], stiffly accurate */
    const double g = 1.0 - sqrt(0.5);
    double l0 = *fiber_length > m->min_fiber_length ? *fiber_length : m->min_fiber_length;
    occ_mt_input in1 = interpolate_input(start, end, g, h);
    occ_muscle_out o1, o2;
    double vn = NAN, y1, y2;
    int rc = stage_solve(m, l0, g * h, &in1, l0, &vn, &y1, &o1);
    if (rc)
        return rc;
    /* stage 2 starts from the stage-1 slope extrapolated to the end of the step */
    double base2 = l0 + (1.0 - g) * h * o1.fiber_velocity;
    rc = stage_solve(m, base2, g * h, end, base2 + g * h * o1.fiber_velocity, &vn, &y2, &o2);
    if (rc)
        return rc;
    *fiber_length = y2;
    if (out) { /* the last stage evaluation is the end state; add its energies */
        *out = o2;
        energies(m, out, 1);
    }
    return OCC_MUSCLE_OK;
}

/* ==== activation dynamics ==== */

double occ_activation_derivative(occ_activation_model model, double a, double u, double tau_act,
                                 double tau_deact, double a_min)
{
    a = clampd(a, a_min, 1.0);
    u = clampd(u, a_min, 1.0);
    double tau = u > a ? tau_act : tau_deact;
    if (model == OCC_ACTIVATION_OPENSIM)
        tau = u > a ? tau_act * (0.5 + 1.5 * a) : tau_deact / (0.5 + 1.5 * a);
    return (u - a) / tau;
}

/* OpenSim rise: with w = u - a, c = 0.5 + 1.5 u, the exact solution keeps
 * c ln w - 1.5 w + t / tau_act constant; solve in s = ln w (increasing, concave: Newton
 * converges monotonically after its first step). */
static double opensim_rise(double a, double u, double h, double tau)
{
    double c = 0.5 + 1.5 * u;
    double s = log(u - a);
    double target = c * s - 1.5 * (u - a) - h / tau;
    for (int it = 0; it < 100; it++) {
        double w = exp(s);
        double ds = (c * s - 1.5 * w - target) / (c - 1.5 * w);
        s -= ds;
        if (fabs(ds) <= 1e-15 * fmax(1.0, fabs(s)))
            break;
    }
    return u - exp(s);
}

/* OpenSim fall: ln((0.5 + 1.5 a) / (a - u)) grows at (0.5 + 1.5 u) / tau_deact; closed form. */
static double opensim_fall(double a, double u, double h, double tau)
{
    double c = 0.5 + 1.5 * u;
    double q = (0.5 + 1.5 * a) / (a - u) * exp(c * h / tau);
    return isinf(q) ? u : u + c / (q - 1.5);
}

double occ_activation_step(occ_activation_model model, double a, double u, double h,
                           double tau_act, double tau_deact, double a_min)
{
    if (!isfinite(a) || !isfinite(u) || !isfinite(h) || h < 0.0)
        return NAN;
    a = clampd(a, a_min, 1.0);
    u = clampd(u, a_min, 1.0);
    if (h == 0.0 || u == a)
        return a;
    double r;
    if (model == OCC_ACTIVATION_OPENSIM)
        r = u > a ? opensim_rise(a, u, h, tau_act) : opensim_fall(a, u, h, tau_deact);
    else
        r = u + (a - u) * exp(-h / (u > a ? tau_act : tau_deact));
    return clampd(r, a_min, 1.0);
}

double occ_muscle_activation_step(const occ_muscle *m, double a, double u, double h)
{
    const occ_muscle_params *p = &m->p;
    return occ_activation_step(p->activation_model, a, u, h, p->activation_time_constant,
                               p->deactivation_time_constant, p->minimum_activation);
}

/* ==== proprioceptors ==== */

occ_spindle_mileusnic occ_spindle_mileusnic_bag1(void)
{
    occ_spindle_mileusnic p = {20000.0, 10.4649, 0.0423, 0.04};
    return p;
}

double occ_spindle_ia_mileusnic(const occ_spindle_mileusnic *p, double tension)
{
    double ia = p->gain * (tension / p->k_sr - (p->l_sr_threshold - p->l_sr_rest));
    return ia > 0.0 ? ia : 0.0;
}

double occ_spindle_ia_length(double kp, double kv, double fiber_length, double reference_length,
                             double fiber_velocity)
{
    return kp * (fiber_length - reference_length) + kv * fiber_velocity;
}

double occ_gto_ib(double force, double f_mvc, double threshold, double p)
{
    double r = force / f_mvc;
    return r < threshold ? 0.0 : p * r;
}

/* ==== muscle_params.csv ==== */

typedef enum { CK_NUM, CK_NUM_LOPT, CK_BOOL } col_kind;

typedef struct col_spec {
    const char *name;
    col_kind kind;
    size_t off;
} col_spec;

#define NUMCOL(n, f) {n, CK_NUM, offsetof(occ_muscle_params, f)}
static const col_spec COLS[] = {
    NUMCOL("max_isometric_force_N", max_isometric_force),
    NUMCOL("optimal_fiber_length_m", optimal_fiber_length),
    NUMCOL("tendon_slack_length_m", tendon_slack_length),
    NUMCOL("pennation_angle_at_optimal_rad", pennation_angle_at_optimal),
    NUMCOL("max_contraction_velocity_Lopt_per_s", max_contraction_velocity),
    NUMCOL("activation_time_constant_s", activation_time_constant),
    NUMCOL("deactivation_time_constant_s", deactivation_time_constant),
    NUMCOL("minimum_activation", minimum_activation),
    NUMCOL("fiber_damping", fiber_damping),
    NUMCOL("default_activation", default_activation),
    {"default_fiber_length_m", CK_NUM_LOPT, offsetof(occ_muscle_params, default_fiber_length)},
    {"applies_force", CK_BOOL, offsetof(occ_muscle_params, applies_force)},
    {"ignore_tendon_compliance", CK_BOOL, offsetof(occ_muscle_params, ignore_tendon_compliance)},
    {"ignore_activation_dynamics", CK_BOOL, offsetof(occ_muscle_params, ignore_activation_dynamics)},
    NUMCOL("AFL_min_norm_active_fiber_length", afl.min_norm_active_fiber_length),
    NUMCOL("AFL_transition_norm_fiber_length", afl.transition_norm_fiber_length),
    NUMCOL("AFL_max_norm_active_fiber_length", afl.max_norm_active_fiber_length),
    NUMCOL("AFL_shallow_ascending_slope", afl.shallow_ascending_slope),
    NUMCOL("AFL_minimum_value", afl.minimum_value),
    NUMCOL("FV_concentric_slope_at_vmax", fv.concentric_slope_at_vmax),
    NUMCOL("FV_concentric_slope_near_vmax", fv.concentric_slope_near_vmax),
    NUMCOL("FV_isometric_slope", fv.isometric_slope),
    NUMCOL("FV_eccentric_slope_at_vmax", fv.eccentric_slope_at_vmax),
    NUMCOL("FV_eccentric_slope_near_vmax", fv.eccentric_slope_near_vmax),
    NUMCOL("FV_max_eccentric_velocity_force_multiplier", fv.max_eccentric_velocity_force_multiplier),
    NUMCOL("FV_concentric_curviness", fv.concentric_curviness),
    NUMCOL("FV_eccentric_curviness", fv.eccentric_curviness),
    NUMCOL("FPE_strain_at_zero_force", fpe.strain_at_zero_force),
    NUMCOL("FPE_strain_at_one_norm_force", fpe.strain_at_one_norm_force),
    NUMCOL("FPE_stiffness_at_low_force", fpe.stiffness_at_low_force),
    NUMCOL("FPE_stiffness_at_one_norm_force", fpe.stiffness_at_one_norm_force),
    NUMCOL("FPE_curviness", fpe.curviness),
    NUMCOL("TFL_strain_at_one_norm_force", tfl.strain_at_one_norm_force),
    NUMCOL("TFL_stiffness_at_one_norm_force", tfl.stiffness_at_one_norm_force),
    NUMCOL("TFL_norm_force_at_toe_end", tfl.norm_force_at_toe_end),
    NUMCOL("TFL_curviness", tfl.curviness),
};
#define N_COLS ((int)(sizeof COLS / sizeof COLS[0]))
enum { MAX_CSV_COLS = 128 };

/* Split a NUL-terminated line into trimmed cells (in place). Returns the count, or -1. */
static int split_cells(char *line, char **cells, int max)
{
    int n = 0;
    char *s = line;
    for (;;) {
        if (n == max)
            return -1;
        char *comma = strchr(s, ',');
        if (comma) *comma = '\0';
        while (*s == ' ' || *s == '\t') s++;
        char *e = s + strlen(s);
        while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r')) *--e = '\0';
        cells[n++] = s;
        if (!comma)
            return n;
        s = comma + 1;
    }
}

/* A finite number filling the whole string. */
static int parse_number(const char *s, double *v)
{
    char *end;
    if (!*s)
        return 0;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && isfinite(*v);
}

/* "default(x)" -> x copied into inner (NUL-terminated); 1 if the form matches. */
static int default_inner(const char *s, char *inner, size_t n)
{
    size_t len = strlen(s);
    if (len < 10 || strncmp(s, "default(", 8) != 0 || s[len - 1] != ')' || len - 9 >= n)
        return 0;
    memcpy(inner, s + 8, len - 9);
    inner[len - 9] = '\0';
    return 1;
}

/* Read one cell into the parameters; a message (without file:line) on failure. */
static int read_cell(const col_spec *c, const char *cell, occ_muscle_params *p, char *why, size_t n)
{
    char inner[64];
    const char *v = default_inner(cell, inner, sizeof inner) ? inner : cell;
    if (c->kind == CK_BOOL) {
        int *dst = (int *)((char *)p + c->off);
        if (strcmp(v, "true") == 0) *dst = 1;
        else if (strcmp(v, "false") == 0) *dst = 0;
        else if (strcmp(cell, "default") != 0) {
            snprintf(why, n, "'%s' is not true, false or default(...)", cell);
            return -1;
        }
        return 0;
    }
    double *dst = (double *)((char *)p + c->off);
    double x;
    if (strcmp(cell, "default") == 0)
        return 0; /* keep occ_muscle_params_default's value */
    if (c->kind == CK_NUM_LOPT && strcmp(v, "optimal_fiber_length") == 0) {
        *dst = NAN;
        return 0;
    }
    if (!parse_number(v, &x)) {
        snprintf(why, n, "'%s' is not a number or default(number)", cell);
        return -1;
    }
    *dst = x;
    return 0;
}

typedef struct csv_ctx {
    const char *path;
    int idx[N_COLS];  /* file column of each spec */
    int name_col, class_col, n_cols;
} csv_ctx;

static int read_header(csv_ctx *cx, char *line, int lineno, char *err, size_t errlen)
{
    char *cells[MAX_CSV_COLS];
    int n = split_cells(line, cells, MAX_CSV_COLS);
    if (n < 0) {
        occ_errf(err, errlen, 0, "%s:%d: more than %d columns", cx->path, lineno, MAX_CSV_COLS);
        return OCC_MUSCLE_EIO;
    }
    cx->n_cols = n;
    cx->name_col = cx->class_col = -1;
    for (int k = 0; k < N_COLS; k++)
        cx->idx[k] = -1;
    for (int i = 0; i < n; i++) {
        if (strcmp(cells[i], "muscle") == 0) cx->name_col = i;
        if (strcmp(cells[i], "muscle_class") == 0) cx->class_col = i;
        for (int k = 0; k < N_COLS; k++)
            if (strcmp(cells[i], COLS[k].name) == 0) cx->idx[k] = i;
    }
    const char *missing = cx->name_col < 0 ? "muscle" : cx->class_col < 0 ? "muscle_class" : NULL;
    for (int k = 0; !missing && k < N_COLS; k++)
        if (cx->idx[k] < 0) missing = COLS[k].name;
    if (missing) {
        occ_errf(err, errlen, 0, "%s:%d: column '%s' not found", cx->path, lineno, missing);
        return OCC_MUSCLE_EIO;
    }
    return OCC_MUSCLE_OK;
}

static int read_row(const csv_ctx *cx, char *line, int lineno, occ_muscle_params *p,
                    char *err, size_t errlen)
{
    char *cells[MAX_CSV_COLS], why[160];
    int n = split_cells(line, cells, MAX_CSV_COLS);
    if (n != cx->n_cols) {
        occ_errf(err, errlen, 0, "%s:%d: expected %d cells, found %d", cx->path, lineno, cx->n_cols, n);
        return OCC_MUSCLE_EIO;
    }
    *p = occ_muscle_params_default();
    const char *name = cells[cx->name_col];
    if (!*name || strlen(name) >= OCC_MUSCLE_NAME_MAX) {
        occ_errf(err, errlen, 0, "%s:%d: column 'muscle': name empty or longer than %d characters",
                cx->path, lineno, OCC_MUSCLE_NAME_MAX - 1);
        return OCC_MUSCLE_EIO;
    }
    strcpy(p->name, name);
    if (strcmp(cells[cx->class_col], "Millard2012EquilibriumMuscle") != 0) {
        occ_errf(err, errlen, 0, "%s:%d: column 'muscle_class': '%s' is not Millard2012EquilibriumMuscle",
                cx->path, lineno, cells[cx->class_col]);
        return OCC_MUSCLE_EIO;
    }
    for (int k = 0; k < N_COLS; k++) {
        if (read_cell(&COLS[k], cells[cx->idx[k]], p, why, sizeof why)) {
            occ_errf(err, errlen, 0, "%s:%d: column '%s': %s", cx->path, lineno, COLS[k].name, why);
            return OCC_MUSCLE_EIO;
        }
    }
    return OCC_MUSCLE_OK;
}

/* The whole file, NUL-terminated, or NULL. */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = NULL;
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0)
        buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    if (buf) {
        buf[n] = '\0';
        *len = (size_t)n;
    }
    return buf;
}

/* Check a parsed row by compiling it; names must be unique. */
static int check_row(const char *path, int lineno, const occ_muscle_params *out, int i,
                     const int *lines, char *err, size_t errlen)
{
    occ_muscle tmp;
    char why[256];
    if (occ_muscle_init(&tmp, &out[i], why, sizeof why)) {
        occ_errf(err, errlen, 0, "%s:%d: %s", path, lineno, why);
        return OCC_MUSCLE_EPARAM;
    }
    for (int j = 0; j < i; j++)
        if (strcmp(out[j].name, out[i].name) == 0) {
            occ_errf(err, errlen, 0, "%s:%d: column 'muscle': '%s' repeats line %d", path, lineno,
                    out[i].name, lines[j]);
            return OCC_MUSCLE_EIO;
        }
    return OCC_MUSCLE_OK;
}

int occ_muscle_params_read_csv(const char *path, occ_muscle_params *out, int max_muscles,
                               char *err, size_t errlen)
{
    size_t len = 0;
    char *buf = slurp(path, &len);
    if (!buf) {
        occ_errf(err, errlen, 0, "%s: cannot read: %s", path, strerror(errno));
        return OCC_MUSCLE_EIO;
    }
    int *lines = malloc(sizeof(int) * (size_t)(max_muscles > 0 ? max_muscles : 1));
    csv_ctx cx;
    memset(&cx, 0, sizeof cx);
    cx.path = path;
    int n = 0, lineno = 0, have_header = 0, rc = lines ? OCC_MUSCLE_OK : OCC_MUSCLE_EIO;
    if (!lines)
        occ_errf(err, errlen, 0, "%s: out of memory", path);
    char *p = buf + (len >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0);
    while (!rc && p && *p) {
        char *nl = strchr(p, '\n');
        if (nl) *nl = '\0';
        char *line = p;
        p = nl ? nl + 1 : NULL;
        lineno++;
        if (strspn(line, " \t\r") == strlen(line))
            continue; /* blank */
        if (!have_header) {
            rc = read_header(&cx, line, lineno, err, errlen);
            have_header = 1;
        } else if (n == max_muscles) {
            occ_errf(err, errlen, 0, "%s:%d: more than %d muscles", path, lineno, max_muscles);
            rc = OCC_MUSCLE_EIO;
        } else if (!(rc = read_row(&cx, line, lineno, &out[n], err, errlen))) {
            lines[n] = lineno;
            rc = check_row(path, lineno, out, n, lines, err, errlen);
            n++;
        }
    }
    if (!rc && !have_header) {
        occ_errf(err, errlen, 0, "%s: empty file", path);
        rc = OCC_MUSCLE_EIO;
    }
    free(lines);
    free(buf);
    return rc ? rc : n;
}
