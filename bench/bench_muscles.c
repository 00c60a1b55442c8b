/* bench_muscles.c - the neck with its 72 muscles under the MuJoCo peer benchmark's protocol
 * and controller (../shared/peers/README.md), so that the two can be timed side by side.
 *
 * Protocol: 7 repeats; each creates a fresh occ_data (T1 fixed, gravity (0, -9.81, 0)),
 * settles 1.0 s with the controller on (untimed), then times 20000 steps with CLOCK_MONOTONIC.
 * Reported: median us/step, steps/s, real-time factor, an FNV-1a checksum of every body's
 * pose and velocity and every muscle's activation after the timed steps, and the head pitch.
 * Controller (as the peer's): theta = head pitch (rotation about world z, extension +),
 * omega = head angular velocity z; u = 2 (0 - theta) - 0.2 omega; excitation_i =
 * clamp(0.05 + s_i u, 0.01, 1), s_i = +1 for an extensor, -1 for a flexor, classified once at
 * the neutral posture from the sign of the muscle's summed moment arms about z over the eight
 * joints (positive moment arm about +z = extensor).
 * Differences from the peer: Millard 2012 rigid-tendon muscles (active and passive force-length,
 * force-velocity, pennation, fibre damping) where MuJoCo's muscle is a simpler rigid-tendon
 * model; per-axis joint stiffness and range stiffening; ODE's constraint solver.
 *
 * Usage: bench_muscles [REPEATS [STEPS]]; prints figures only (never pass/fail). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "occusim/occusim.h"

#include "bench_util.h"

typedef struct pd_controller {
    int head;
    double *sign; /* per muscle */
} pd_controller;

/* Extensor/flexor signs at the current (neutral) state: summed moment arms about world z. */
static void classify(const occ_model *m, const occ_data *d, pd_controller *c)
{
    const double z[3] = {0, 0, 1};
    for (int i = 0; i < m->n_muscles; i++) {
        double r = 0;
        for (int j = 0; j < m->n_joints; j++) r += occ_data_moment_arm(d, i, j, z);
        c->sign[i] = r > 0 ? 1 : -1;
    }
}

static void control(const occ_model *m, occ_data *d, const pd_controller *c)
{
    static const double origin[3] = {0, 0, 0};
    occ_kinematics k;
    occ_data_point_kinematics(d, c->head, origin, &k);
    double theta = atan2(k.rot[3], k.rot[0]), omega = k.angvel[2];
    double u = 2.0 * (0 - theta) - 0.2 * omega;
    for (int i = 0; i < m->n_muscles; i++) {
        double e = 0.05 + c->sign[i] * u;
        occ_data_set_excitation(d, i, e < 0.01 ? 0.01 : e > 1 ? 1 : e);
    }
}

static uint64_t checksum(const occ_model *m, const occ_data *d)
{
    uint64_t h = bench_state_hash(1469598103934665603ull, m, d);
    for (int i = 0; i < m->n_muscles; i++) h = occ_fnv1a(h, &occ_data_muscle(d, i)->activation, sizeof(double));
    return h;
}

int main(int argc, char **argv)
{
    int repeats = argc > 1 ? atoi(argv[1]) : 7;
    long steps = argc > 2 ? atol(argv[2]) : 20000;
    char err[2048];
    occ_model *m = occ_model_load(OCC_SOURCE_DIR "/models/neck_m50.urdf", err, sizeof err);
    if (!m) {
        fprintf(stderr, "bench_muscles: %s\n", err);
        return 1;
    }
    printf("model %s: %d bodies, %d muscles\n", m->name, m->n_bodies, m->n_muscles);
    printf("| model | step | us/step median [min-max] | steps/s | real-time factor | checksums identical | head pitch end |\n");
    printf("|---|---|---|---|---|---|---|\n");
    pd_controller c = {occ_model_body(m, "head"), calloc(m->n_muscles ? m->n_muscles : 1, sizeof(double))};
    const double dts[2] = {5e-4, 1e-3};
    for (int s = 0; s < 2; s++) {
        double *us = calloc(repeats, sizeof(double)), pitch = 0;
        uint64_t first = 0;
        int same = 1;
        for (int r = 0; r < repeats; r++) {
            occ_sim_def def = occ_sim_def_default();
            def.step = dts[s];
            occ_data *d = occ_data_create(m, &def, err, sizeof err);
            if (!d) {
                fprintf(stderr, "bench_muscles: %s\n", err);
                return 1;
            }
            if (r == 0 && s == 0) classify(m, d, &c);
            long settle = lround(1.0 / dts[s]);
            for (long k = 0; k < settle; k++) {
                control(m, d, &c);
                if (occ_step(m, d)) break;
            }
            double t0 = now_s();
            for (long k = 0; k < steps; k++) {
                control(m, d, &c);
                if (occ_step(m, d)) {
                    fprintf(stderr, "bench_muscles: %s\n", occ_data_error(d));
                    break;
                }
            }
            us[r] = (now_s() - t0) / (double)steps * 1e6;
            uint64_t h = checksum(m, d);
            if (r == 0) first = h;
            same &= h == first;
            occ_kinematics k;
            const double origin[3] = {0, 0, 0};
            occ_data_point_kinematics(d, c.head, origin, &k);
            pitch = atan2(k.rot[3], k.rot[0]) * 180 / M_PI;
            occ_data_free(d);
        }
        double med = median(us, repeats); /* sorts us */
        printf("| neck_m50 (%d muscles + PD) | %.1f ms | %.3f [%.3f-%.3f] | %.0f | %.1fx | %s (%016llx) | %.2f deg |\n",
               m->n_muscles, dts[s] * 1e3, med, us[0], us[repeats - 1], 1e6 / med, dts[s] / (med * 1e-6),
               same ? "yes" : "NO", (unsigned long long)first, pitch);
        free(us);
    }
    free(c.sign);
    occ_model_free(m);
    return 0;
}
