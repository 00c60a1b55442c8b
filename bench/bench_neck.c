/* bench_neck.c - timing figures for the passive head-neck chain and the NBDL 15 g scenario.
 *
 *   bench_neck [-r REPEATS] [-n STEPS] [-C SOURCE_DIR] [-m URDF] [-o OUT_DIR] [-p SECTIONS]
 *              [REPEATS [STEPS]]
 *
 * Prints figures only (never pass/fail; the exit status is non-zero only when something could
 * not be run). Sections (-p, default "abcde"):
 *   a  passive chain (T1 fixed, gravity (0, -9.81, 0)) at 0.5 ms and 1 ms, the protocol of the
 *      MuJoCo peer benchmark: REPEATS x (fresh occ_data, 1.0 s settling untimed, STEPS timed
 *      steps, CLOCK_MONOTONIC); median us/step, steps/s, real-time factor, FNV-1a checksum of
 *      the final body states (occ_data_point_kinematics of each link origin: pos, rot, vel,
 *      angvel), posture reached;
 *   b  split of the 0.5 ms step (occ_sim_def.profile) and the cost of one recorder sample of
 *      the NBDL scenario's channel set;
 *   c  the NBDL scenario end to end (occ_run_scenario, output to OUT_DIR) at its step, half
 *      and a quarter of it;
 *   d  step convergence of the NBDL peaks (head.rot.z, head_cg.acc.x);
 *   e  peak memory (ru_maxrss) and allocation calls per step in the timed loop.
 * Defaults: REPEATS 7, STEPS 20000, SOURCE_DIR the source tree it was built from, URDF
 * SOURCE_DIR/models/neck_m50.urdf, OUT_DIR /tmp/occ_bench_nbdl_PID.
 *
 * Allocation counting: the bench is linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,
 * so "ours" counts the calls made by liboccusim's C code (a static library) and by this file.
 * When built without sanitizers, malloc/calloc/realloc are also interposed here (forwarding to
 * glibc's __libc_* functions), so "all" counts every call in the process, including those of
 * the shared libraries (ODE, libstdc++, urdfdom, assimp, yaml). */
#define _GNU_SOURCE
#include <malloc.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "occusim/occusim.h"

#include "bench_util.h"

#ifndef OCC_SOURCE_DIR
#define OCC_SOURCE_DIR "."
#endif

/* ------------------------------------------------------------------ allocation counters */
static unsigned long n_ours; /* calls from liboccusim (C) and this file, through --wrap */
static unsigned long n_all;  /* every call in the process (interposer), when available */

void *__real_malloc(size_t n);
void *__real_calloc(size_t a, size_t b);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n) { n_ours++; return __real_malloc(n); }
void *__wrap_calloc(size_t a, size_t b) { n_ours++; return __real_calloc(a, b); }
void *__wrap_realloc(void *p, size_t n) { n_ours++; return __real_realloc(p, n); }

#if defined(OCC_BENCH_INTERPOSE) && defined(__GLIBC__)
#define HAVE_COUNT_ALL 1
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t a, size_t b);
extern void *__libc_realloc(void *p, size_t n);
void *malloc(size_t n) { n_all++; return __libc_malloc(n); }
void *calloc(size_t a, size_t b) { n_all++; return __libc_calloc(a, b); }
void *realloc(void *p, size_t n) { n_all++; return __libc_realloc(p, n); }
#else
#define HAVE_COUNT_ALL 0
#endif

/* FNV-1a over pos, rot, vel, angvel of every link origin. */
static uint64_t state_hash(const occ_model *m, const occ_data *d)
{
    return bench_state_hash(1469598103934665603ull, m, d);
}

/* The current value of one named channel (a throw-away one-row recorder). */
static double channel_now(const occ_model *m, const occ_data *d, const char *name)
{
    char err[512];
    const char *pat[1] = {name};
    occ_recorder *r = occ_recorder_create(m, NULL, 0, pat, NULL, 1, "bench", 1, err, sizeof err);
    if (!r) return NAN;
    occ_recorder_sample(r, d);
    double v = occ_recorder_row(r, 0)[1];
    occ_recorder_free(r);
    return v;
}

static long maxrss_kb(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

static const double RAD2DEG = 57.29577951308232;

/* ------------------------------------------------------------------ options */
typedef struct opts {
    int repeats;
    long steps;
    const char *src;
    const char *urdf;
    const char *out;
    const char *sections;
} opts;

static char urdf_buf[2048], nbdl_buf[2048], out_buf[512];

/* ------------------------------------------------------------------ (a) passive chain */
typedef struct chain_result {
    double us_med, us_min, us_max;
    uint64_t hash;
    int identical, ok;
    double head_rot_z, head_pitch_peer, max_level_z;
    double allocs_ours, allocs_all; /* per timed step, max over the repeats */
    double prof[5], prof_total;     /* (b): us/step per phase, median over repeats */
} chain_result;

/* Runs the peer protocol on one step; profile = 1 also collects the per-phase split. */
static int run_chain(const occ_model *m, double dt, const opts *o, int profile, chain_result *res)
{
    char err[1024];
    int R = o->repeats;
    long N = o->steps, ns = lround(1.0 / dt);
    double *us = calloc((size_t)R, sizeof *us), *ph[5];
    for (int i = 0; i < 5; i++) ph[i] = calloc((size_t)R, sizeof(double));
    memset(res, 0, sizeof *res);
    res->identical = 1;
    int status = 0;
    for (int k = 0; k < R; k++) {
        occ_sim_def def = occ_sim_def_default();
        def.muscles_off = 1; /* the passive (ligamentous) chain, as the peer's bare skeleton */
        def.step = dt;
        def.profile = profile;
        occ_data *d = occ_data_create(m, &def, err, sizeof err);
        if (!d) {
            printf("occ_data_create failed: %s\n", err);
            status = 1;
            break;
        }
        int failed = 0;
        for (long i = 0; i < ns && !failed; i++) failed = occ_step(m, d);
        occ_step_profile p0 = occ_data_profile(d);
        unsigned long a0 = n_ours, b0 = n_all;
        double t0 = now_s();
        for (long i = 0; i < N && !failed; i++) failed = occ_step(m, d);
        double t1 = now_s();
        unsigned long a1 = n_ours, b1 = n_all;
        if (failed) {
            printf("step %g s, repeat %d: occ_step failed: %s\n", dt, k + 1, occ_data_error(d));
            occ_data_free(d);
            status = 1;
            break;
        }
        us[k] = 1e6 * (t1 - t0) / (double)N;
        occ_step_profile p1 = occ_data_profile(d);
        ph[0][k] = 1e6 * (p1.drivers - p0.drivers) / (double)N;
        ph[1][k] = 1e6 * (p1.passive - p0.passive) / (double)N;
        ph[2][k] = 1e6 * (p1.ode - p0.ode) / (double)N;
        ph[3][k] = 1e6 * (p1.outputs - p0.outputs) / (double)N;
        ph[4][k] = 1e6 * (p1.damping - p0.damping) / (double)N;
        double ao = (double)(a1 - a0) / (double)N, aa = (double)(b1 - b0) / (double)N;
        if (ao > res->allocs_ours) res->allocs_ours = ao;
        if (aa > res->allocs_all) res->allocs_all = aa;
        uint64_t h = state_hash(m, d);
        if (k == 0) {
            res->hash = h;
            res->head_rot_z = channel_now(m, d, "head.rot.z");
            int head = occ_model_body(m, "head");
            static const double origin[3] = {0, 0, 0};
            occ_kinematics kh;
            occ_data_point_kinematics(d, head, origin, &kh);
            res->head_pitch_peer = atan2(kh.rot[3], kh.rot[0]);
            for (int j = 0; j < m->n_joints; j++)
                if (m->joints[j].n_dof >= 3) {
                    double z = fabs(occ_data_joint_q(d, j)[2]);
                    if (z > res->max_level_z) res->max_level_z = z;
                }
        } else if (h != res->hash) {
            res->identical = 0;
        }
        occ_data_free(d);
    }
    if (!status) {
        res->ok = 1;
        res->us_min = res->us_max = us[0];
        for (int k = 0; k < R; k++) {
            if (us[k] < res->us_min) res->us_min = us[k];
            if (us[k] > res->us_max) res->us_max = us[k];
        }
        res->us_med = median(us, R);
        res->prof_total = 0;
        for (int i = 0; i < 5; i++) {
            res->prof[i] = median(ph[i], R);
            res->prof_total += res->prof[i];
        }
    }
    free(us);
    for (int i = 0; i < 5; i++) free(ph[i]);
    return status;
}

static void print_level_angles(const occ_model *m, double dt)
{
    char err[1024];
    occ_sim_def def = occ_sim_def_default();
    def.muscles_off = 1; /* the passive (ligamentous) chain */
    def.step = dt;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    if (!d) return;
    long n = lround(1.0 / dt);
    for (long i = 0; i < n; i++)
        if (occ_step(m, d)) break;
    printf("  joint z rotations after 1.0 s at %g ms (deg):", dt * 1e3);
    for (int j = 0; j < m->n_joints; j++)
        if (m->joints[j].n_dof >= 3) printf(" %s %.2f", m->joints[j].name, occ_data_joint_q(d, j)[2] * RAD2DEG);
    printf("\n");
    occ_data_free(d);
}

static int section_a(const occ_model *m, const opts *o, chain_result res[2])
{
    static const double dts[2] = {5e-4, 1e-3};
    printf("\n## (a) passive chain: %s, T1 fixed, gravity (0, -9.81, 0); %d repeats x (fresh occ_data, "
           "1.0 s settle untimed, %ld timed steps)\n\n", o->urdf, o->repeats, o->steps);
    printf("| step (ms) | us/step median [min-max] | steps/s | real-time factor | checksum (pos,rot,vel,angvel) "
           "| repeats identical | head.rot.z end (deg) | head pitch atan2(R10,R00) (deg) | max level |rot.z| (deg) |\n");
    printf("|---|---|---|---|---|---|---|---|---|\n");
    int status = 0;
    for (int t = 0; t < 2; t++) {
        if (run_chain(m, dts[t], o, 0, &res[t])) {
            status = 1;
            continue;
        }
        const chain_result *r = &res[t];
        printf("| %g | %.3f [%.3f-%.3f] | %.0f | %.1f | %016llx | %s | %.3f | %.3f | %.2f |\n", dts[t] * 1e3,
               r->us_med, r->us_min, r->us_max, 1e6 / r->us_med, dts[t] / (r->us_med * 1e-6),
               (unsigned long long)r->hash, r->identical ? "yes" : "NO", r->head_rot_z * RAD2DEG,
               r->head_pitch_peer * RAD2DEG, r->max_level_z * RAD2DEG);
        fflush(stdout);
    }
    printf("\n");
    print_level_angles(m, 5e-4);
    return status;
}

/* ------------------------------------------------------------------ scenario binding */
/* What occ_run_with_model does before stepping (posture, drivers, loads), through the public
 * API, so that the bench can read every step's state. */
static occ_data *bind_scenario(const occ_scenario *s, const occ_model *m, const occ_sim_def *def, char *err,
                               size_t errlen)
{
    occ_data *d = occ_data_create(m, def, err, errlen);
    if (!d) return NULL;
    for (int i = 0; i < s->n_posture; i++) {
        int j = occ_model_joint(m, s->posture[i].joint);
        if (j < 0 || occ_data_set_joint_position(d, j, s->posture[i].q, s->posture[i].n)) {
            snprintf(err, errlen, "posture of joint '%s' failed", s->posture[i].joint);
            occ_data_free(d);
            return NULL;
        }
    }
    for (int i = 0; i < s->n_inputs; i++) {
        const occ_scenario_input *in = &s->inputs[i];
        int b = occ_model_body(m, in->body), rc = 1;
        if (b >= 0 && in->kind == OCC_INPUT_MOTION) {
            occ_motion mo;
            memcpy(mo.dof, in->signal, sizeof mo.dof);
            memcpy(mo.pivot, in->point, sizeof mo.pivot);
            rc = occ_data_drive(d, b, &mo);
        } else if (b >= 0) {
            occ_load lo;
            memcpy(lo.force, in->signal, sizeof lo.force);
            memcpy(lo.torque, in->signal + 3, sizeof lo.torque);
            memcpy(lo.point, in->point, sizeof lo.point);
            lo.body_axes = in->body_axes;
            rc = occ_data_add_load(d, b, &lo);
        }
        if (rc) {
            snprintf(err, errlen, "input on body '%s' failed", in->body);
            occ_data_free(d);
            return NULL;
        }
    }
    long settle = lround(s->settle / def->step);
    occ_data_set_time(d, -(double)settle * def->step);
    for (long k = 0; k < settle; k++)
        if (occ_step(m, d)) {
            snprintf(err, errlen, "settling failed: %s", occ_data_error(d));
            occ_data_free(d);
            return NULL;
        }
    return d;
}

static occ_recorder *scenario_recorder(const occ_scenario *s, const occ_model *m, long n, char *err, size_t errlen)
{
    occ_record_point pts[64];
    int np = s->n_points < 64 ? s->n_points : 64;
    for (int i = 0; i < np; i++) {
        pts[i].name = s->points[i].name;
        pts[i].body = occ_model_body(m, s->points[i].body);
        memcpy(pts[i].pos, s->points[i].xyz, sizeof pts[i].pos);
    }
    return occ_recorder_create(m, pts, np, (const char *const *)s->channels, s->channel_lines, s->n_channels,
                               s->file, n, err, errlen);
}

/* ------------------------------------------------------------------ (b) step split, recording */
static int section_b(const occ_model *m, const occ_scenario *s, const opts *o, const chain_result *a05)
{
    char err[1024];
    chain_result r;
    printf("\n## (b) split of the 0.5 ms step (profile = 1), passive chain, median of %d repeats of %ld steps\n\n",
           o->repeats, o->steps);
    if (run_chain(m, 5e-4, o, 1, &r)) return 1;
    printf("| phase | us/step | share |\n|---|---|---|\n");
    static const char *names[5] = {"drivers and loads", "passive laws (joint coordinates, laws)",
                                   "ODE dWorldStep", "outputs (accelerations, divergence, joint outputs)",
                                   "joint damping (joint-space solve and its correction)"};
    for (int i = 0; i < 5; i++)
        printf("| %s | %.3f | %.1f %% |\n", names[i], r.prof[i], 100 * r.prof[i] / r.prof_total);
    printf("| sum of the phases | %.3f | 100 %% |\n", r.prof_total);
    printf("| whole loop with profile = 1 (median) | %.3f | |\n", r.us_med);
    if (a05 && a05->ok) printf("| whole loop with profile = 0, from (a) | %.3f | |\n", a05->us_med);
    printf("\n");

    /* recording: one sample of the NBDL channel set, on a state 0.1 s into the NBDL run */
    long M = o->steps;
    occ_sim_def def = s->sim;
    occ_data *d = bind_scenario(s, m, &def, err, sizeof err);
    if (!d) {
        printf("NBDL binding failed: %s\n", err);
        return 1;
    }
    long nrun = lround(0.1 / def.step);
    for (long k = 0; k < nrun; k++)
        if (occ_step(m, d)) {
            printf("NBDL run failed: %s\n", occ_data_error(d));
            occ_data_free(d);
            return 1;
        }
    int R = o->repeats, nch = 0;
    double *us = calloc((size_t)R, sizeof *us);
    unsigned long a_ours = 0, a_all = 0;
    for (int k = 0; k < R; k++) {
        occ_recorder *rec = scenario_recorder(s, m, M, err, sizeof err);
        if (!rec) {
            printf("recorder: %s\n", err);
            free(us);
            occ_data_free(d);
            return 1;
        }
        nch = occ_recorder_n_channels(rec);
        unsigned long a0 = n_ours, b0 = n_all;
        double t0 = now_s();
        for (long i = 0; i < M; i++) occ_recorder_sample(rec, d);
        us[k] = 1e6 * (now_s() - t0) / (double)M;
        a_ours += n_ours - a0;
        a_all += n_all - b0;
        occ_recorder_free(rec);
    }
    double us_rec = median(us, R);
    long stride = lround(1.0 / (s->output_rate * s->sim.step));

    /* CSV output of a table the size of the NBDL run's (occ_recorder_write_csv: %.9g, fsync, rename) */
    long rows = (long)ceil(s->duration / s->sim.step - 1e-9) / stride + 1;
    char path[1100];
    mkdir(o->out, 0777);
    snprintf(path, sizeof path, "%s/bench_write.csv", o->out);
    occ_recorder *rec = scenario_recorder(s, m, rows, err, sizeof err);
    double ms_csv = NAN;
    if (rec) {
        for (long i = 0; i < rows; i++) occ_recorder_sample(rec, d);
        for (int k = 0; k < R; k++) {
            double t0 = now_s();
            int rc = occ_recorder_write_csv(rec, path, err, sizeof err);
            us[k] = 1e3 * (now_s() - t0);
            if (rc) {
                printf("CSV write failed: %s\n", err);
                us[k] = NAN;
            }
        }
        ms_csv = median(us, R);
        occ_recorder_free(rec);
        unlink(path);
    }
    free(us);
    occ_data_free(d);
    printf("recording: NBDL channel set (%d patterns -> %d channels), %ld samples per repeat, median of %d: "
           "%.3f us/sample (%.1f ns/channel); allocation calls while sampling: ours %lu, all ",
           s->n_channels, nch, M, R, us_rec, 1e3 * us_rec / nch, a_ours);
    if (HAVE_COUNT_ALL) printf("%lu\n", a_all);
    else printf("not counted\n");
    printf("at the NBDL output rate (%g Hz, one sample every %ld step(s) of %g ms) that is %.3f us per step",
           s->output_rate, stride, s->sim.step * 1e3, us_rec / (double)stride);
    if (a05 && a05->ok) printf(", %.1f %% of the passive-chain step of (a)", 100 * us_rec / (double)stride / a05->us_med);
    printf("\n");
    printf("CSV output: occ_recorder_write_csv of %ld rows x %d channels (the NBDL table) to %s: %.2f ms "
           "(median of %d)\n", rows, nch, o->out, ms_csv, R);
    return 0;
}

/* ------------------------------------------------------------------ (c) NBDL end to end */
static int section_c(const occ_scenario *s0, const opts *o)
{
    char err[1024];
    static const double div[3] = {1, 2, 4};
    int R = o->repeats < 5 ? o->repeats : 5;
    if (R < 1) R = 1;
    printf("\n## (c) NBDL 15 g end to end: occ_run_scenario (model load + run + CSV to %s), median of %d runs\n\n",
           o->out, R);
    printf("| step (ms) | steps | rows x channels | wall occ_run_scenario (ms) | real-time factor (%.3f s simulated) "
           "| of which model load (ms) | stepping (ms) | us/step | sampling (ms) | rest: setup + CSV write (ms) |\n",
           s0->duration);
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
    int status = 0;
    for (int t = 0; t < 3; t++) {
        occ_scenario *s = occ_scenario_load(nbdl_buf, err, sizeof err);
        if (!s) {
            printf("scenario: %s\n", err);
            return 1;
        }
        s->sim.step = s0->sim.step / div[t];
        double w[8], st_[8], rec[8], inner[8], load[8];
        occ_run_stats st = {0};
        int ok = 1;
        for (int k = 0; k < R && ok; k++) {
            double t0 = now_s();
            int rc = occ_run_scenario(s, o->out, NULL, NULL, &st, err, sizeof err);
            w[k] = now_s() - t0;
            if (rc) {
                printf("| %g | run failed (status %d): %s |\n", s->sim.step * 1e3, rc, err);
                ok = 0;
                status = 1;
                break;
            }
            st_[k] = st.step_seconds;
            rec[k] = st.record_seconds;
            inner[k] = st.wall_seconds;
            load[k] = w[k] - st.wall_seconds;
        }
        if (ok) {
            double wm = median(w, R), sm = median(st_, R), rm = median(rec, R), im = median(inner, R),
                   lm = median(load, R);
            long steps = st.settle_steps + st.event_steps;
            printf("| %g | %ld | %ld x %d | %.2f | %.1f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", s->sim.step * 1e3, steps,
                   st.rows, st.channels, 1e3 * wm, s->duration / wm, 1e3 * lm, 1e3 * sm, 1e6 * sm / (double)steps,
                   1e3 * rm, 1e3 * (im - sm - rm));
        }
        fflush(stdout);
        occ_scenario_free(s);
    }
    return status;
}

/* ------------------------------------------------------------------ (d) convergence */
typedef struct peaks {
    int ok;
    double rotz, t_rotz;  /* peak |head.rot.z| (world) and its time */
    double relz, t_relz;  /* peak |head.rot@T1.z| (relative to T1) and its time */
    double accx, t_accx;  /* head_cg.acc.x of largest magnitude (signed; mean over each step) */
    double acc1, t_acc1;  /* the same from head_cg.vel.x differenced over a common 1 ms grid */
    double *grid;         /* head.rot.z at every 1 ms */
    long n_grid;
    double wall;
} peaks;

static void run_peaks(const occ_model *m, const occ_scenario *s, double h, peaks *p)
{
    char err[1024];
    memset(p, 0, sizeof *p);
    occ_sim_def def = s->sim;
    def.step = h;
    long n = (long)ceil(s->duration / h - 1e-9);
    long per_ms = lround(1e-3 / h);
    double t0 = now_s();
    occ_data *d = bind_scenario(s, m, &def, err, sizeof err);
    if (!d) {
        printf("step %g ms: %s\n", h * 1e3, err);
        return;
    }
    const char *pat[4] = {"head.rot.z", "head_cg.acc.x", "head.rot@T1.z", "head_cg.vel.x"};
    occ_recorder *r = occ_recorder_create(m, NULL, 0, pat, NULL, 4, "bench", n + 1, err, sizeof err);
    if (!r) {
        printf("recorder: %s\n", err);
        occ_data_free(d);
        return;
    }
    occ_recorder_sample(r, d);
    int failed = 0;
    for (long k = 0; k < n && !failed; k++) {
        failed = occ_step(m, d);
        if (!failed) occ_recorder_sample(r, d);
    }
    p->wall = now_s() - t0;
    if (failed) {
        printf("step %g ms: the run failed: %s\n", h * 1e3, occ_data_error(d));
    } else {
        p->ok = 1;
        p->n_grid = n / per_ms + 1;
        p->grid = calloc((size_t)p->n_grid, sizeof(double));
        double v_prev = 0;
        for (long i = 0; i < occ_recorder_n_rows(r); i++) {
            const double *row = occ_recorder_row(r, i);
            if (fabs(row[1]) > fabs(p->rotz)) { p->rotz = row[1]; p->t_rotz = row[0]; }
            if (fabs(row[3]) > fabs(p->relz)) { p->relz = row[3]; p->t_relz = row[0]; }
            /* the acceleration at t = 0 is not defined by a step yet: skip the first row */
            if (i > 0 && fabs(row[2]) > fabs(p->accx)) { p->accx = row[2]; p->t_accx = row[0]; }
            if (i % per_ms == 0 && i / per_ms < p->n_grid) {
                p->grid[i / per_ms] = row[1];
                if (i > 0) {
                    double a = (row[4] - v_prev) / 1e-3;
                    if (fabs(a) > fabs(p->acc1)) { p->acc1 = a; p->t_acc1 = row[0] - 0.5e-3; }
                }
                v_prev = row[4];
            }
        }
    }
    occ_recorder_free(r);
    occ_data_free(d);
}

static double rel(double a, double b) { return 100 * fabs(fabs(a) - fabs(b)) / fabs(b); }

static void compare(const char *what, const peaks *a, double ha, const peaks *b, double hb)
{
    if (!a->ok || !b->ok) {
        printf("| %s | %g vs %g | (a run failed) |\n", what, ha * 1e3, hb * 1e3);
        return;
    }
    double maxd = 0;
    long n = a->n_grid < b->n_grid ? a->n_grid : b->n_grid;
    for (long i = 0; i < n; i++) {
        double e = fabs(a->grid[i] - b->grid[i]);
        if (e > maxd) maxd = e;
    }
    printf("| %s | %g vs %g | %.3f %% | %.3f %% | %.3f %% | %.3f %% | %.3f %% |\n", what, ha * 1e3, hb * 1e3,
           rel(a->rotz, b->rotz), rel(a->relz, b->relz), 100 * maxd / fabs(b->rotz), rel(a->accx, b->accx),
           rel(a->acc1, b->acc1));
}

static int section_d(const occ_model *m, const occ_scenario *s)
{
    double h0 = s->sim.step;
    const double hs[4] = {1e-3, h0, 2.5e-4, h0 / 4};
    peaks p[4];
    printf("\n## (d) step convergence, NBDL 15 g (every step sampled)\n\n");
    printf("| step (ms) | peak |head.rot.z| (deg) | at t (ms) | peak |head.rot@T1.z| (deg) | at t (ms) "
           "| peak head_cg.acc.x, step mean (m/s^2) | at t (ms) | peak head_cg x acc., 1 ms mean (m/s^2) | at t (ms) "
           "| run wall (ms) |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < 4; i++) {
        run_peaks(m, s, hs[i], &p[i]);
        if (p[i].ok)
            printf("| %g | %.4f | %.2f | %.4f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f |\n", hs[i] * 1e3,
                   fabs(p[i].rotz) * RAD2DEG, p[i].t_rotz * 1e3, fabs(p[i].relz) * RAD2DEG, p[i].t_relz * 1e3,
                   p[i].accx, p[i].t_accx * 1e3, p[i].acc1, p[i].t_acc1 * 1e3, p[i].wall * 1e3);
        else
            printf("| %g | failed | | | | | | | | |\n", hs[i] * 1e3);
    }
    printf("\nrelative differences (of the peak magnitudes; the history difference is the largest |difference| of "
           "head.rot.z on the common 1 ms grid over the finer run's peak):\n\n");
    printf("| comparison | steps (ms) | peak |head.rot.z| | peak |head.rot@T1.z| | head.rot.z history "
           "| peak acc.x, step mean | peak x acc., 1 ms mean |\n|---|---|---|---|---|---|---|\n");
    compare("default vs quarter", &p[1], hs[1], &p[3], hs[3]);
    compare("1 ms vs 0.25 ms", &p[0], hs[0], &p[2], hs[2]);
    compare("1 ms vs quarter of default", &p[0], hs[0], &p[3], hs[3]);
    compare("default vs 0.25 ms", &p[1], hs[1], &p[2], hs[2]);
    for (int i = 0; i < 4; i++) free(p[i].grid);
    return (p[1].ok && p[3].ok) ? 0 : 1;
}

/* ------------------------------------------------------------------ (e) memory */
static void section_e(const chain_result a[2], const opts *o, long rss_after_a)
{
    printf("\n## (e) memory\n\n");
    printf("peak resident set (ru_maxrss): %ld kB after (a), %ld kB at the end of the bench\n", rss_after_a,
           maxrss_kb());
    printf("allocation calls (malloc + calloc + realloc) per step in the timed loop of (a), max over %d repeats of %ld "
           "steps:\n", o->repeats, o->steps);
    printf("| step (ms) | ours (liboccusim C code, via --wrap) | all (whole process: + ODE and other shared libraries) |\n");
    printf("|---|---|---|\n");
    static const double dts[2] = {5e-4, 1e-3};
    for (int t = 0; t < 2; t++) {
        if (!a[t].ok) continue;
        if (HAVE_COUNT_ALL)
            printf("| %g | %.6f | %.6f |\n", dts[t] * 1e3, a[t].allocs_ours, a[t].allocs_all);
        else
            printf("| %g | %.6f | not counted (built without the interposer) |\n", dts[t] * 1e3, a[t].allocs_ours);
    }
#ifdef __GLIBC__
    struct mallinfo2 mi = mallinfo2();
    printf("heap now: %zu bytes in use (mallinfo2 uordblks), %zu bytes obtained (arena + hblkhd)\n", mi.uordblks,
           mi.arena + mi.hblkhd);
#endif
}

/* Allocation calls of one whole NBDL run and of one occ_data_create, for scale. */
static void alloc_scale(const occ_model *m, const occ_scenario *s, const opts *o)
{
    char err[1024];
    unsigned long a0 = n_ours, b0 = n_all;
    occ_data *d = occ_data_create(m, NULL, err, sizeof err);
    unsigned long a1 = n_ours, b1 = n_all;
    occ_data_free(d);
    occ_run_stats st;
    unsigned long a2 = n_ours, b2 = n_all;
    int rc = occ_run_scenario(s, o->out, NULL, NULL, &st, err, sizeof err);
    unsigned long a3 = n_ours, b3 = n_all;
    char all1[32] = "not counted", all2[32] = "not counted";
    if (HAVE_COUNT_ALL) {
        snprintf(all1, sizeof all1, "%lu", b1 - b0);
        snprintf(all2, sizeof all2, "%lu", b3 - b2);
    }
    printf("for scale: occ_data_create of the neck: ours %lu, all %s calls; one NBDL occ_run_scenario (status %d, "
           "model load + %ld steps + CSV): ours %lu, all %s calls\n",
           a1 - a0, all1, rc, st.settle_steps + st.event_steps, a3 - a2, all2);
}

/* ------------------------------------------------------------------ main */
static void usage(const char *argv0)
{
    fprintf(stderr,
            "usage: %s [-r REPEATS] [-n STEPS] [-C SOURCE_DIR] [-m URDF] [-o OUT_DIR] [-p SECTIONS] [REPEATS [STEPS]]\n"
            "  sections: any of abcde (default all)\n",
            argv0);
}

int main(int argc, char **argv)
{
    opts o = {7, 20000, OCC_SOURCE_DIR, NULL, NULL, "abcde"};
    int pos = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] == '-' && a[1] && !a[2] && strchr("rnCmop", a[1])) {
            if (i + 1 >= argc) { usage(argv[0]); return 2; }
            const char *v = argv[++i];
            switch (a[1]) {
            case 'r': o.repeats = atoi(v); break;
            case 'n': o.steps = atol(v); break;
            case 'C': o.src = v; break;
            case 'm': o.urdf = v; break;
            case 'o': o.out = v; break;
            case 'p': o.sections = v; break;
            }
        } else if (a[0] == '-') {
            usage(argv[0]);
            return 2;
        } else if (pos == 0) {
            o.repeats = atoi(a), pos++;
        } else if (pos == 1) {
            o.steps = atol(a), pos++;
        } else {
            usage(argv[0]);
            return 2;
        }
    }
    if (o.repeats < 1 || o.steps < 1) { usage(argv[0]); return 2; }
    if (!o.urdf) {
        snprintf(urdf_buf, sizeof urdf_buf, "%s/models/neck_m50.urdf", o.src);
        o.urdf = urdf_buf;
    }
    snprintf(nbdl_buf, sizeof nbdl_buf, "%s/scenarios/nbdl_15g_passive.yaml", o.src);
    if (!o.out) {
        snprintf(out_buf, sizeof out_buf, "/tmp/occ_bench_nbdl_%ld", (long)getpid());
        o.out = out_buf;
    }
#define WANT(c) (strchr(o.sections, c) != NULL)

    char err[1024];
    printf("occusim %s bench_neck: repeats %d, timed steps %ld; sections %s\n", occ_version(), o.repeats, o.steps,
           o.sections);
    double tl0 = now_s();
    occ_model *m = occ_model_load(o.urdf, err, sizeof err);
    double tl = now_s() - tl0;
    if (!m) {
        printf("model: %s\n", err);
        return 2;
    }
    printf("model %s: %d bodies, %d joints, %d DOF; load + compile %.1f ms\n", m->name, m->n_bodies, m->n_joints,
           m->n_dof, 1e3 * tl);
    occ_scenario *s = occ_scenario_load(nbdl_buf, err, sizeof err);
    if (!s) {
        printf("scenario: %s\n", err);
        occ_model_free(m);
        return 2;
    }
    occ_model *mn = occ_scenario_load_model(s, err, sizeof err); /* the NBDL scenario's own model */
    if (!mn) {
        printf("NBDL model: %s\n", err);
        occ_scenario_free(s);
        occ_model_free(m);
        return 2;
    }

    int status = 0;
    chain_result a[2];
    memset(a, 0, sizeof a);
    double t_start = now_s();
    if (WANT('a') || WANT('e')) status |= section_a(m, &o, a);
    long rss_a = maxrss_kb();
    if (WANT('b')) status |= section_b(mn, s, &o, &a[0]);
    if (WANT('c')) status |= section_c(s, &o);
    if (WANT('d')) status |= section_d(mn, s);
    if (WANT('e')) {
        section_e(a, &o, rss_a);
        alloc_scale(mn, s, &o);
    }
    printf("\nbench wall time %.1f s\n", now_s() - t_start);
    if (o.out == out_buf) { /* our own temporary folder: remove what the runs wrote */
        char path[600];
        snprintf(path, sizeof path, "%s/channels.csv", out_buf);
        unlink(path);
        rmdir(out_buf);
    }
    occ_model_free(mn);
    occ_scenario_free(s);
    occ_model_free(m);
    return status ? 1 : 0;
}
