/* test_contact_base_excitation.c - a ball on a linear spring-damper contact whose ground moves
 * up and down sinusoidally: its displacement transmissibility against the closed form of the
 * base-excited spring-mass-damper,
 *     |H| = sqrt(k^2 + (c w)^2) / sqrt((k - m w^2)^2 + (c w)^2),
 * and its step convergence. The contact forces of a step are those of the state at its start,
 * for the driven ground as for the ball: before the fix this test came with, the ground's
 * velocity there was its mean over the coming step, half a step ahead of its position, and
 * that lead was a first-order error in the damping force (docs/architecture.md, drivers). */
#include <stdlib.h>

#include "contact_util.h"
#include "occusim/signal.h"

static const double MASS = 1, K = 1e4, C = 20, R = 0.05, AMP = 0.5e-3;

/* Complex amplitude of x(t) at angular frequency w over the samples (t, x). */
static void phasor(const double *t, const double *x, int n, double w, double *re, double *im)
{
    *re = *im = 0;
    for (int i = 0; i < n; i++) {
        *re += x[i] * cos(w * t[i]);
        *im -= x[i] * sin(w * t[i]);
    }
}

/* |Y_ball / Y_ground| at f Hz with step h (s): 1 s to settle on the moving ground, then ten
 * periods discarded (the transient decays as exp(-c t / 2m): 1e-4 after them at 10 Hz) and ten
 * analysed. Returns NAN on failure. */
static double transmissibility(const occ_model *m, double f, double h)
{
    char err[1024];
    occ_signal_def sd = occ_signal_def_default();
    sd.kind = OCC_SIGNAL_MULTISINE; /* one line: the only multiple of 1 / period in the band */
    sd.quantity = OCC_QUANTITY_POSITION;
    sd.f_min = 0.95 * f;
    sd.f_max = 1.05 * f;
    sd.period = 1 / f;
    sd.amplitude = AMP / sqrt(2); /* r.m.s. of the sine */
    sd.seed = 3;
    occ_signal *sig = occ_signal_create(&sd, "test", err, sizeof err);
    occ_data *d = cu_data(m, h, NULL);
    if (!sig || !d) {
        fprintf(stderr, "%s\n", err);
        return NAN;
    }
    occ_motion mo = {{NULL, sig, NULL, NULL, NULL, NULL}, {0, 0, 0}};
    int ground = occ_model_body(m, "ground");
    if (occ_data_drive(d, ground, &mo)) fprintf(stderr, "%s\n", occ_data_error(d));
    cu_place(d, m, "ball_free", 0, R - MASS * 9.81 / K, 0, 0, 0, 0);
    occ_contact_law_def law = cu_linear_law(OCC_CONTACT_FORCE, 0.01, 0.01 * K);
    law.damping = C;
    occ_contact_set *s = cu_contact(m, d, OCC_CONTACT_ODE, &law, "ball", "ground/floor");
    long settle = lround(1.0 / h), skip = lround(10 / f / h), n = lround(10 / f / h);
    double *t = malloc(sizeof *t * (size_t)n), *yb = malloc(sizeof *yb * (size_t)n), *yg = malloc(sizeof *yg * (size_t)n);
    double result = NAN;
    int ok = s && t && yb && yg;
    for (long i = 0; ok && i < settle + skip + n; i++) {
        if (occ_step(m, d)) {
            fprintf(stderr, "%s\n", occ_data_error(d));
            ok = 0;
            break;
        }
        long k = i - settle - skip;
        if (k < 0) continue;
        double pb[3], pg[3];
        cu_origin(d, m, "ball", pb);
        cu_origin(d, m, "ground", pg);
        t[k] = occ_data_time(d);
        yb[k] = pb[1];
        yg[k] = pg[1];
    }
    if (ok) {
        double br, bi, gr, gi, w = 2 * M_PI * f;
        phasor(t, yb, (int)n, w, &br, &bi);
        phasor(t, yg, (int)n, w, &gr, &gi);
        result = sqrt((br * br + bi * bi) / (gr * gr + gi * gi));
    }
    free(t);
    free(yb);
    free(yg);
    occ_contact_free(s);
    occ_data_free(d);
    occ_signal_free(sig);
    return result;
}

int main(void)
{
    occ_model *m = cu_model(CU_BODIES);
    CHECK(m != NULL);
    if (!m) return check_report("test_contact_base_excitation");
    /* w_n = 100 rad/s, zeta = 0.1; at 10 Hz the ball moves 1.0 mm peak-to-peak on its
     * 0.98 mm static penetration: its acceleration (2.6 m/s^2) stays below g, the contact closed */
    const double f = 10, w = 2 * M_PI * f;
    double exact = sqrt(K * K + C * C * w * w) / sqrt(pow(K - MASS * w * w, 2) + C * C * w * w);
    double e[3];
    const double steps[3] = {1e-3, 0.5e-3, 0.25e-3};
    for (int i = 0; i < 3; i++) e[i] = transmissibility(m, f, steps[i]) / exact - 1;
    printf("|H| at 10 Hz: exact %.6f; relative error at 1, 0.5, 0.25 ms: %+.3e %+.3e %+.3e\n", exact, e[0],
           e[1], e[2]);
    /* semi-implicit Euler's errors here are of order (w_n h)^2 / 24 in frequency and
     * zeta w_n h in damping (4e-4 and 1e-2 relative at 1 ms): measured -0.64 % at 1 ms, first
     * order. With the ground's velocity half a step ahead of its position (before the fix) it
     * was -1.03 %. The bound, 0.8 %, lies between the two. */
    CHECK(fabs(e[0]) < 8e-3);
    /* converging with the step: halving it at least halves the error */
    CHECK(fabs(e[1]) < fabs(e[0]) / 1.8);
    CHECK(fabs(e[2]) < fabs(e[1]) / 1.8);
    occ_model_free(m);
    return check_report("test_contact_base_excitation");
}
