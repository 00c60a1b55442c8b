/* bench_active_neck.c - the active neck of issue 4, item 7: neck_m50 with its 72 muscles under
 * Happee VCR + CCR control (occ_controller_def_default(OCC_CTRL_HAPPEE): VCR through the
 * synergies, CCR per muscle, balance baseline, cocontraction 1 %).
 *
 *   bench_active_neck [-r REPEATS] [-n STEPS] [-p SECTIONS] [-s STEP_MS]...
 *
 * Prints figures only (never pass/fail). Protocol: sitting gravity (0, -9.81, 0), neutral
 * posture, T1 driven by an AP (x) translation multisine, 0.2-4 Hz (SCIENCE.md 6.1), r.m.s.
 * 5 mm, period 5 s, 25 log-spaced lines, seed 1. Sections (-p, default "ac"):
 *   a  timing: for each step (-s, default 1 2 4 ms; 4 ms is the largest converged step,
 *      docs/performance.md): REPEATS x (fresh occ_data and
 *      controller set, 1.0 s untimed, then STEPS timed steps of occ_controller_step +
 *      occ_step, CLOCK_MONOTONIC); median us/step [min-max], real-time factor, FNV-1a
 *      checksum of every body's pose and velocity and every muscle's activation (identical
 *      over the repeats = deterministic); and the split of a step (median of the repeats):
 *        controllers  occ_controller_step minus the sensors below (VCR, CCR, delay lines,
 *                     synergy mapping, clamping, writing the excitations);
 *        sensors      the head sensing the VCR does each step, timed alone on the final state
 *                     over STEPS calls: head kinematics, the three canal filters, the head
 *                     rotation error;
 *        muscles      occ_step's force-producer phase (forces along the 72 paths) plus its
 *                     output phase minus that of the same run with the muscles off (the paths,
 *                     activation dynamics and Hill mechanics at the new state);
 *        ODE, passive laws and drivers, joint outputs as occ_step's profile gives them;
 *   c  step convergence: 5 s (one period) of the response at each step and at 0.125 ms; head
 *      pitch in space (rad) and the head CG's x displacement relative to T1 (m), sampled every
 *      2 ms (every step for 4 ms: 4 ms); the largest difference from the 0.125 ms run over the
 *      common samples, relative to that run's largest absolute value, and the peaks.
 * Defaults: REPEATS 5, STEPS 20000. */
#define _DEFAULT_SOURCE /* M_PI, clock_gettime */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "math/rot.h"
#include "occusim/control.h"
#include "occusim/occusim.h"

#include "bench_util.h"

#ifndef OCC_SOURCE_DIR
#define OCC_SOURCE_DIR "."
#endif

static char err[2048];

typedef struct rig {
    occ_data *d;
    occ_controller_set *cs;
    occ_signal *x;
} rig;

static occ_signal *t1_multisine(void)
{
    occ_signal_def sd = occ_signal_def_default();
    sd.kind = OCC_SIGNAL_MULTISINE;
    sd.amplitude = 0.005; /* m r.m.s. */
    sd.f_min = 0.2;
    sd.f_max = 4.0;
    sd.period = 5.0;
    sd.n_lines = 25;
    sd.seed = 1;
    return occ_signal_create(&sd, "bench_active_neck", err, sizeof err);
}

/* A fresh data with the T1 motion and (with_control) the Happee controller set. */
static int rig_make(rig *r, const occ_model *m, double h, int with_control, int profile)
{
    memset(r, 0, sizeof *r);
    occ_sim_def def = occ_sim_def_default();
    def.step = h;
    def.profile = profile;
    def.muscles_off = !with_control;
    r->d = occ_data_create(m, &def, err, sizeof err);
    r->x = t1_multisine();
    if (!r->d || !r->x) return 0;
    occ_motion mo;
    memset(&mo, 0, sizeof mo);
    mo.dof[0] = r->x;
    if (occ_data_drive(r->d, occ_model_body(m, "T1"), &mo)) return 0;
    if (!with_control) return 1;
    occ_controller_def cd = occ_controller_def_default(OCC_CTRL_HAPPEE);
    r->cs = occ_controller_set_create(m, r->d, &cd, 1, h, err, sizeof err);
    return r->cs != NULL;
}

static void rig_free(rig *r)
{
    occ_controller_set_free(r->cs);
    occ_data_free(r->d);
    occ_signal_free(r->x);
}

/* One step; *t_ctrl accumulates the controllers' wall time. */
static int rig_step(const occ_model *m, rig *r, double *t_ctrl)
{
    if (r->cs) {
        double t0 = t_ctrl ? now_s() : 0;
        if (occ_controller_step(r->cs, m, r->d)) {
            fprintf(stderr, "bench_active_neck: %s\n", occ_controller_set_error(r->cs));
            return 0;
        }
        if (t_ctrl) *t_ctrl += now_s() - t0;
    }
    if (occ_step(m, r->d)) {
        fprintf(stderr, "bench_active_neck: %s\n", occ_data_error(r->d));
        return 0;
    }
    return 1;
}

static uint64_t checksum(const occ_model *m, const occ_data *d)
{
    uint64_t h = bench_state_hash(1469598103934665603ull, m, d);
    for (int i = 0; i < m->n_muscles; i++) h = occ_fnv1a(h, &occ_data_muscle(d, i)->activation, sizeof(double));
    return h;
}

/* The head sensing of the Happee VCR (happee.c, sense()), timed alone: us per call. */
static double sensor_us(const occ_model *m, const occ_data *d, long n)
{
    occ_vestibular v;
    occ_vestibular_def vd = occ_vestibular_def_default(OCC_AFFERENT_REGULAR);
    vd.disc.step = occ_sim_def_default().step;
    if (occ_vestibular_init(&v, &vd, err, sizeof err)) return NAN;
    int head = occ_model_body(m, "head"), pt = occ_model_point(m, "head_cg");
    const double *cg = pt >= 0 ? m->points[pt].pos : m->bodies[head].com;
    double w0[3] = {0, 0, 0}, f0[3] = {0, 9.81, 0}, R0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, sink = 0;
    occ_vestibular_settle(&v, w0, f0);
    double t0 = now_s();
    for (long k = 0; k < n; k++) {
        occ_kinematics kh;
        occ_data_point_kinematics(d, head, cg, &kh);
        double w[3], c[3], rv[3], D[9];
        occ_mat_tvec(kh.rot, kh.angvel, w);
        for (int i = 0; i < 3; i++) c[i] = occ_lti_step(&v.canal, &v.canal_x[i], w[i]);
        occ_mat_mult(kh.rot, R0, D);
        occ_mat_to_rotvec(D, rv);
        sink += c[0] + rv[2];
    }
    double us = (now_s() - t0) / (double)n * 1e6;
    return isfinite(sink) ? us : NAN;
}

typedef struct split {
    double total, ctrl, sensors, producers, ode, damping, passive, drivers, outputs, outputs_bare;
} split;

static int time_step(const occ_model *m, double h, int repeats, long steps)
{
    double *us = calloc((size_t)repeats, sizeof *us);
    split *sp = calloc((size_t)repeats, sizeof *sp);
    uint64_t first = 0;
    int same = 1, ok = us && sp;
    for (int r = 0; ok && r < repeats; r++) {
        rig a, b;
        /* the active run, then the same motion with the muscles off for the output phase */
        ok = rig_make(&a, m, h, 1, 1) && rig_make(&b, m, h, 0, 1);
        long settle = lround(1.0 / h);
        for (long k = 0; ok && k < settle; k++) ok = rig_step(m, &a, NULL) && rig_step(m, &b, NULL);
        occ_step_profile pa0 = ok ? occ_data_profile(a.d) : (occ_step_profile){0};
        occ_step_profile pb0 = ok ? occ_data_profile(b.d) : (occ_step_profile){0};
        double t_ctrl = 0, t0 = now_s();
        for (long k = 0; ok && k < steps; k++) ok = rig_step(m, &a, &t_ctrl);
        double wall = now_s() - t0;
        for (long k = 0; ok && k < steps; k++) ok = rig_step(m, &b, NULL);
        if (ok) {
            occ_step_profile pa = occ_data_profile(a.d), pb = occ_data_profile(b.d);
            double per = 1e6 / (double)steps;
            us[r] = wall * per;
            sp[r] = (split){wall * per,
                            t_ctrl * per,
                            sensor_us(m, a.d, steps),
                            (pa.producers - pa0.producers) * per,
                            (pa.ode - pa0.ode) * per,
                            (pa.damping - pa0.damping) * per,
                            (pa.passive - pa0.passive) * per,
                            (pa.drivers - pa0.drivers) * per,
                            (pa.outputs - pa0.outputs) * per,
                            (pb.outputs - pb0.outputs) * per};
            uint64_t hs = checksum(m, a.d);
            if (r == 0) first = hs;
            same &= hs == first;
        } else {
            fprintf(stderr, "bench_active_neck: %s\n", err);
        }
        rig_free(&a);
        rig_free(&b);
    }
    if (ok) {
        double med = median(us, repeats); /* sorts us */
        printf("| %.3g ms | %.3f [%.3f-%.3f] | %.0f | **%.0fx** | %s (%016llx) |\n", h * 1e3, med, us[0],
               us[repeats - 1], 1e6 / med, h / (med * 1e-6), same ? "yes" : "NO", (unsigned long long)first);
        /* the split: per-field medians */
        double f[9][64];
        int n = repeats < 64 ? repeats : 64;
        for (int r = 0; r < n; r++) {
            f[0][r] = sp[r].total;
            f[1][r] = sp[r].ctrl - sp[r].sensors;
            f[2][r] = sp[r].sensors;
            f[3][r] = sp[r].producers + sp[r].outputs - sp[r].outputs_bare;
            f[4][r] = sp[r].ode;
            f[5][r] = sp[r].passive + sp[r].drivers;
            f[6][r] = sp[r].outputs_bare;
            f[7][r] = sp[r].ctrl;
            f[8][r] = sp[r].damping;
        }
        double v[9];
        for (int i = 0; i < 9; i++) v[i] = median(f[i], n);
        printf("|   split | controllers %.2f | sensors %.2f | muscles %.2f | ODE %.2f | joint damping %.2f | "
               "passive laws + drivers %.2f | joint outputs %.2f | (controller step %.2f, rest %.2f) |\n",
               v[1], v[2], v[3], v[4], v[8], v[5], v[6], v[7],
               v[0] - (v[1] + v[2] + v[3] + v[4] + v[8] + v[5] + v[6]));
    }
    free(us);
    free(sp);
    return ok;
}

/* Section c: the histories at one step, sampled every `every` s over 5 s. */
static int history(const occ_model *m, double h, double every, double *pitch, double *xrel, int n)
{
    rig r;
    int ok = rig_make(&r, m, h, 1, 0);
    int head = occ_model_body(m, "head"), t1 = occ_model_body(m, "T1"), pt = occ_model_point(m, "head_cg");
    const double *cg = m->points[pt].pos, o[3] = {0, 0, 0};
    long stride = lround(every / h), k = 0;
    for (int s = 0; ok && s < n; s++) {
        for (; ok && k < (long)s * stride; k++) ok = rig_step(m, &r, NULL);
        occ_kinematics kh, kt;
        occ_data_point_kinematics(r.d, head, cg, &kh);
        occ_data_point_kinematics(r.d, t1, o, &kt);
        pitch[s] = atan2(kh.rot[3], kh.rot[0]);
        xrel[s] = kh.pos[0] - kt.pos[0];
    }
    if (!ok) fprintf(stderr, "bench_active_neck: %s\n", err);
    rig_free(&r);
    return ok;
}

static void convergence(const occ_model *m, const double *steps, int n_steps)
{
    enum { N = 1251 }; /* 5 s every 4 ms, the coarsest common grid */
    static double p_ref[N], x_ref[N], p[N], x[N];
    const double h_ref = 1.25e-4, every = 4e-3;
    if (!history(m, h_ref, every, p_ref, x_ref, N)) return;
    double pmax = 0, xmax = 0;
    for (int s = 0; s < N; s++) {
        pmax = fmax(pmax, fabs(p_ref[s]));
        xmax = fmax(xmax, fabs(x_ref[s] - x_ref[0]));
    }
    printf("reference 0.125 ms: peak |head pitch| %.4f deg, peak |head CG x rel. T1 - start| %.4f mm\n",
           pmax * 180 / M_PI, xmax * 1e3);
    printf("| step | peak abs(head pitch) deg | its difference | head pitch history: max diff / peak | "
           "head CG x rel. T1 history: max diff / peak |\n|---|---|---|---|---|\n");
    for (int i = 0; i < n_steps; i++) {
        if (!history(m, steps[i], every, p, x, N)) return;
        double dp = 0, dx = 0, pk = 0;
        for (int s = 0; s < N; s++) {
            pk = fmax(pk, fabs(p[s]));
            dp = fmax(dp, fabs(p[s] - p_ref[s]));
            dx = fmax(dx, fabs((x[s] - x[0]) - (x_ref[s] - x_ref[0])));
        }
        printf("| %.3g ms | %.4f | %.2f %% | %.2f %% | %.2f %% |\n", steps[i] * 1e3, pk * 180 / M_PI,
               100 * (pk - pmax) / pmax, 100 * dp / pmax, 100 * dx / xmax);
    }
}

int main(int argc, char **argv)
{
    int repeats = 5;
    long steps = 20000;
    const char *sections = "ac";
    double step_list[8];
    int n_step_list = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-r") && i + 1 < argc) repeats = atoi(argv[++i]);
        else if (!strcmp(argv[i], "-n") && i + 1 < argc) steps = atol(argv[++i]);
        else if (!strcmp(argv[i], "-p") && i + 1 < argc) sections = argv[++i];
        else if (!strcmp(argv[i], "-s") && i + 1 < argc && n_step_list < 8) step_list[n_step_list++] = atof(argv[++i]) * 1e-3;
        else {
            fprintf(stderr, "usage: bench_active_neck [-r REPEATS] [-n STEPS] [-p ac] [-s STEP_MS]...\n");
            return 2;
        }
    }
    if (repeats < 1 || repeats > 64 || steps < 1) {
        fprintf(stderr, "bench_active_neck: REPEATS must be 1..64 and STEPS >= 1\n");
        return 2;
    }
    if (n_step_list == 0) {
        step_list[0] = 1e-3;
        step_list[1] = 2e-3;
        step_list[2] = 4e-3;
        n_step_list = 3;
    }
    occ_model *m = occ_model_load(OCC_SOURCE_DIR "/models/neck_m50.urdf", err, sizeof err);
    if (!m) {
        fprintf(stderr, "bench_active_neck: %s\n", err);
        return 1;
    }
    printf("model %s: %d bodies, %d muscles; Happee VCR + CCR (defaults); T1 AP multisine 0.2-4 Hz, 5 mm r.m.s.\n",
           m->name, m->n_bodies, m->n_muscles);
    int status = 0;
    if (strchr(sections, 'a')) {
        printf("%d repeats x %ld timed steps after 1 s untimed; us per step (controller step + occ_step)\n", repeats,
               steps);
        printf("| step | us/step median [min-max] | steps/s | real-time factor | checksums identical |\n"
               "|---|---|---|---|---|\n");
        for (int i = 0; i < n_step_list; i++)
            if (!time_step(m, step_list[i], repeats, steps)) status = 1;
    }
    if (strchr(sections, 'c')) convergence(m, step_list, n_step_list);
    occ_model_free(m);
    return status;
}
