/* test_merge_fixed.c - free bodies joined by fixed joints merged into one ODE body
 * (occ_sim_def.merge_fixed, src/physics/bodies.c) against the same bodies held by ODE fixed
 * joints (merge_fixed = 0):
 * 1. a free pair a-b (b's frame turned 90 degrees, both COMs off their origins) with a pendulum
 *    c hinged on b: the merged ODE body holds the analytic composite mass, COM and inertia; under
 *    gravity and an off-centre force the system's COM follows semi-implicit Euler's closed form
 *    in both modes, and every body's COM and axes agree between the modes; driving the member b
 *    moves a with it exactly, with a's analytic acceleration;
 * 2. the full occupant on the car seat: T1 and head trajectories agree between the modes, and T1
 *    stays exactly where the fixed joint puts it on the trunk;
 * 3. a saved state of merged data reloads exactly (the steps after it are bit-identical), and
 *    states load across the modes (each body's own COM state standing in). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "occusim/occusim.h"
#include "physics/sim_internal.h"
#include "report/rp_run.h"

#define LINK(name, mass, ixx, iyy, izz, com)                                                                   \
    "  <link name='" name "'><inertial><origin xyz='" com "'/><mass value='" mass "'/>"                        \
    "<inertia ixx='" ixx "' ixy='0' ixz='0' iyy='" iyy "' iyz='0' izz='" izz "'/></inertial></link>\n"

/* a (2 kg) - fixed, turned +90 degrees about z - b (1 kg) - hinge about b's x - c (0.5 kg). */
static const char *pair_urdf =
    "<robot name='pair' xmlns:occ='https://occusim.org/ns/1'>\n"
    LINK("a", "2", "0.02", "0.03", "0.04", "0.1 0 0") LINK("b", "1", "0.005", "0.006", "0.007", "0.05 0 0.02")
    LINK("c", "0.5", "0.001", "0.0005", "0.001", "0 -0.1 0")
    "  <joint name='weld' type='fixed'><parent link='a'/><child link='b'/>"
    "<origin xyz='0.3 0.2 0' rpy='0 0 1.5707963267948966'/></joint>\n"
    "  <joint name='swing' type='continuous'><parent link='b'/><child link='c'/><origin xyz='0.1 0 0'/>"
    "<axis xyz='1 0 0'/></joint>\n</robot>\n";

enum { A, B, C, N_BODIES };

static int joint_index(const occ_model *m, const char *name)
{
    for (int j = 0; j < m->n_joints; j++)
        if (strcmp(m->joints[j].name, name) == 0) return j;
    return -1;
}

static occ_data *create(const occ_model *m, int merge, int free_base)
{
    char err[1024];
    occ_sim_def def = occ_sim_def_default();
    def.merge_fixed = merge;
    def.free_base = free_base;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    if (!d) fprintf(stderr, "%s\n", err);
    return d;
}

static occ_signal *constant(double value)
{
    char err[256];
    occ_signal_def sd = occ_signal_def_default();
    sd.amplitude = value;
    return occ_signal_create(&sd, "constant", err, sizeof err);
}

/* The world force F = (3, 1, -2) N at (0.1, 0.05, 0.03) in b's link frame. */
static const double F[3] = {3, 1, -2};
static occ_signal *force_signal[3];

static void add_force(occ_data *d)
{
    occ_load l = {{force_signal[0], force_signal[1], force_signal[2]}, {0}, {0.1, 0.05, 0.03}, 0};
    CHECK(occ_data_add_load(d, B, &l) == 0);
}

static void com_kinematics(const occ_data *d, int b, occ_kinematics *k)
{
    occ_data_point_kinematics(d, b, d->model->bodies[b].com, k);
}

/* The merged ODE body against the composite of a and b at the zero configuration (a's link
 * frame is the world there): b's inertia turned by Rz(90 deg) is diag(0.006, 0.005, 0.007),
 * b's COM is (0.3, 0.2, 0) + Rz (0.05, 0, 0.02) = (0.3, 0.25, 0.02); parallel axes about the
 * composite COM. Tolerance 1e-12: a few roundings of numbers below 1. */
static void check_composite(const occ_model *m)
{
    occ_data *d = create(m, 1, 1);
    CHECK(d != NULL);
    if (!d) return;
    CHECK(d->body[A] == d->body[B] && d->body[C] != d->body[A]);
    CHECK(d->constraint[joint_index(m, "weld")] == 0); /* no ODE fixed joint */
    CHECK(d->constraint[joint_index(m, "swing")] != 0);
    const double ma = 2, mb = 1, ca[3] = {0.1, 0, 0}, cb[3] = {0.3, 0.25, 0.02};
    const double Ia[3] = {0.02, 0.03, 0.04}, Ib[3] = {0.006, 0.005, 0.007};
    double M = ma + mb, G[3], I[9] = {0};
    for (int i = 0; i < 3; i++) G[i] = (ma * ca[i] + mb * cb[i]) / M;
    for (int part = 0; part < 2; part++) {
        const double *c = part ? cb : ca, *Id = part ? Ib : Ia, mass = part ? mb : ma;
        double r[3] = {c[0] - G[0], c[1] - G[1], c[2] - G[2]}, rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) I[3 * i + k] += (i == k) * Id[i] + mass * ((i == k) * rr - r[i] * r[k]);
    }
    dMass ms;
    dBodyGetMass(d->body[A], &ms);
    const dReal *x = dBodyGetPosition(d->body[A]);
    CHECK_NEAR(ms.mass, M, 1e-12);
    for (int i = 0; i < 3; i++) CHECK_NEAR(x[i], G[i], 1e-12);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) CHECK_NEAR(ms.I[4 * i + k], I[3 * i + k], 1e-12);
    /* each member's own COM and axes through its offset */
    occ_kinematics k;
    com_kinematics(d, B, &k);
    for (int i = 0; i < 3; i++) CHECK_NEAR(k.pos[i], cb[i], 1e-12);
    CHECK_NEAR(k.rot[1], -1, 1e-12); /* b's x axis along world y: R = Rz(90 deg) */
    CHECK_NEAR(k.rot[3], 1, 1e-12);
    occ_data_free(d);
}

/* A body's COM and axes at the end of a run. */
typedef struct end_state {
    double c[N_BODIES][3], R[N_BODIES][9];
    double worst_com; /* the system COM against the closed form over the run, m */
    double max_w;     /* the largest angular speed, rad/s */
} end_state;

/* Released at rest under gravity and F for 0.5 s at step h. The system COM follows
 * x_n = x_0 + h^2 a n (n + 1) / 2 with a = g + F / M (semi-implicit Euler; the internal forces
 * cancel). */
static void run_free(const occ_model *m, int merge, double h, end_state *es)
{
    char err[1024];
    occ_sim_def def = occ_sim_def_default();
    def.merge_fixed = merge;
    def.free_base = 1;
    def.step = h;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    CHECK(d != NULL);
    es->worst_com = INFINITY;
    if (!d) return;
    add_force(d);
    double M = 0, x0[3] = {0}, a[3];
    occ_kinematics k;
    for (int b = 0; b < N_BODIES; b++) {
        com_kinematics(d, b, &k);
        M += m->bodies[b].mass;
        for (int i = 0; i < 3; i++) x0[i] += m->bodies[b].mass * k.pos[i];
    }
    for (int i = 0; i < 3; i++) x0[i] /= M, a[i] = def.gravity[i] + F[i] / M;
    es->worst_com = es->max_w = 0;
    long n_steps = lround(0.5 / h);
    for (long n = 1; n <= n_steps; n++) {
        CHECK(occ_step(m, d) == 0);
        double x[3] = {0};
        for (int b = 0; b < N_BODIES; b++) {
            com_kinematics(d, b, &k);
            memcpy(es->c[b], k.pos, sizeof k.pos);
            memcpy(es->R[b], k.rot, sizeof k.rot);
            for (int i = 0; i < 3; i++) x[i] += m->bodies[b].mass * k.pos[i] / M;
            es->max_w = fmax(es->max_w, sqrt(occ_dot(k.angvel, k.angvel)));
        }
        for (int i = 0; i < 3; i++)
            es->worst_com = fmax(es->worst_com, fabs(x[i] - (x0[i] + h * h * a[i] * (double)(n * (n + 1)) / 2)));
    }
    occ_data_free(d);
}

/* Largest difference of the COMs (m) and of the axes' entries between two end states. */
static void end_difference(const end_state *a, const end_state *b, double *dc, double *dR)
{
    *dc = *dR = 0;
    for (int body = 0; body < N_BODIES; body++) {
        for (int i = 0; i < 3; i++) *dc = fmax(*dc, fabs(a->c[body][i] - b->c[body][i]));
        for (int i = 0; i < 9; i++) *dR = fmax(*dR, fabs(a->R[body][i] - b->R[body][i]));
    }
}

static void check_free_motion(const occ_model *m)
{
    static const double steps[3] = {1e-3, 5e-4, 2.5e-5};
    end_state merged[3], joint[3];
    for (int s = 0; s < 3; s++) {
        run_free(m, 1, steps[s], &merged[s]);
        run_free(m, 0, steps[s], &joint[s]);
        /* the system COM: rounding of up to 1.3 m of displacement summed over the steps */
        CHECK(merged[s].worst_com < 1e-11);
        CHECK(joint[s].worst_com < 1e-11);
    }
    printf("system COM vs closed form at 1 ms: merged %.3g m, fixed joint %.3g m; spin up to %.3g rad/s\n",
           merged[0].worst_com, joint[0].worst_com, merged[0].max_w);
    /* The two are different integrators of the same motion: the fixed joint holds b on a to its
     * constraint error (ERP stabilisation of an O(h^2) drift per step) and each body's
     * gyroscopic term is explicit on its own. They differ by O(h): measured at 0.5 s, COMs
     * 5.0e-5 m and axes 4.3e-4 at 1 ms, 2.6e-5 m and 2.2e-4 at 0.5 ms, 1.1e-5 at 25 us; each errs
     * by about 2e-3 against the 25 us run at 1 ms (merged axes 2.2e-3, fixed joint 2.5e-3).
     * Bounds: twice the 1 ms difference, its ratio to the 0.5 ms one within 20 % of 2, and the
     * 25 us difference below 5 % of the 1 ms one. */
    double dc[2], dR[2], ec_m, eR_m, ec_j, eR_j;
    for (int s = 0; s < 2; s++) end_difference(&merged[s], &joint[s], &dc[s], &dR[s]);
    end_difference(&merged[0], &merged[2], &ec_m, &eR_m);
    end_difference(&joint[0], &joint[2], &ec_j, &eR_j);
    printf("merged vs fixed joint at 0.5 s: COM %.3g m, axes %.3g at 1 ms; %.3g m, %.3g at 0.5 ms\n", dc[0],
           dR[0], dc[1], dR[1]);
    printf("against the 25 us reference at 1 ms: merged COM %.3g m, axes %.3g; fixed joint %.3g m, %.3g\n", ec_m,
           eR_m, ec_j, eR_j);
    CHECK(dR[0] < 1e-3 && dc[0] < 1e-4);
    CHECK(dR[0] / dR[1] > 1.6 && dR[0] / dR[1] < 2.4); /* first order in h */
    double rc, rR;
    end_difference(&merged[2], &joint[2], &rc, &rR);
    printf("merged vs fixed joint at 25 us: COM %.3g m, axes %.3g\n", rc, rR);
    CHECK(rR < 0.05 * dR[0]); /* the same limit */
}

/* b driven about z through its link origin by a half sine of 0.5 rad over 0.2 s: a (merged into
 * b's ODE body) must sit rigidly on b and have the prescribed acceleration
 * theta'' ez x r - theta'^2 r (r from the pivot, in the xy-plane: the motion is about z); c
 * stays on its hinge. */
static void check_driven_member(const occ_model *m, int merge)
{
    char err[256];
    occ_signal_def sd = occ_signal_def_default();
    sd.kind = OCC_SIGNAL_HALF_SINE;
    sd.amplitude = 0.5;
    sd.duration = 0.2;
    occ_signal *theta = occ_signal_create(&sd, "theta", err, sizeof err);
    occ_data *d = create(m, merge, 1);
    CHECK(theta && d);
    if (!theta || !d) {
        occ_data_free(d);
        occ_signal_free(theta);
        return;
    }
    occ_motion mo = {{NULL, NULL, NULL, NULL, NULL, theta}, {0, 0, 0}};
    occ_kinematics k0, ka, kb;
    com_kinematics(d, A, &k0);
    double p0[3];
    memcpy(p0, m->bodies[B].link_pos0, sizeof p0);
    CHECK(occ_data_drive(d, B, &mo) == 0);
    if (merge) {
        /* a second member of the cluster cannot get a motion of its own */
        occ_data *d2 = create(m, merge, 1);
        CHECK(d2 && occ_data_drive(d2, B, &mo) == 0 && occ_data_drive(d2, A, &mo) != 0);
        if (d2) CHECK(strstr(occ_data_error(d2), "fixed to the driven body 'b'") != NULL);
        occ_data_free(d2);
    }
    double worst_pos = 0, worst_acc = 0, worst_hinge = 0, hinge_b[3] = {0.1, 0, 0}, zero[3] = {0, 0, 0};
    for (int n = 1; n <= 150; n++) {
        CHECK(occ_step(m, d) == 0);
        double s[3], t = occ_data_time(d);
        occ_signal_eval(theta, t, s);
        com_kinematics(d, A, &ka);
        com_kinematics(d, B, &kb);
        double R[9], r0[3], r[3];
        occ_mat_axis(2, s[0], R);
        for (int i = 0; i < 3; i++) r0[i] = k0.pos[i] - p0[i];
        occ_mat_vec(R, r0, r);
        double acc[3] = {-s[2] * r[1] - s[1] * s[1] * r[0], s[2] * r[0] - s[1] * s[1] * r[1], 0};
        /* c's hinge on the cluster's ODE body: c's origin on b's point (0.1, 0, 0) */
        occ_kinematics kh, kc;
        occ_data_point_kinematics(d, B, hinge_b, &kh);
        occ_data_point_kinematics(d, C, zero, &kc);
        for (int i = 0; i < 3; i++) {
            worst_pos = fmax(worst_pos, fabs(ka.pos[i] - (p0[i] + r[i])));
            worst_acc = fmax(worst_acc, fabs(ka.acc[i] - acc[i]));
            worst_hinge = fmax(worst_hinge, fabs(kh.pos[i] - kc.pos[i]));
        }
    }
    /* exact motion: rounding of the offsets and rotations */
    printf("driven member (merge %d): a's COM %.3g m, acceleration %.3g m/s^2 from the prescribed motion; c's hinge "
           "%.3g m\n", merge, worst_pos, worst_acc, worst_hinge);
    /* merged: exact, to rounding of the offsets and rotations; with the fixed joint a is a free
     * body pulled along (measured 3.9e-5 m, and acceleration spikes where the motion's rate jumps
     * at t = 0) */
    CHECK(worst_pos < (merge ? 1e-12 : 1e-4));
    if (merge) CHECK(worst_acc < 1e-9);
    /* ODE's hinge error on a kinematic body starting at 7.9 rad/s; the drive's mean velocity is
     * exact at the ODE body's origin, and the merged origin (the a-b COM) is further from the
     * hinge: measured 3.5e-5 m merged, 1.4e-5 m with the fixed joint */
    CHECK(worst_hinge < 1e-4);
    occ_data_free(d);
    occ_signal_free(theta);
}

/* Steps n times, keeping every body's COM state per step (position, velocity, acceleration,
 * axes). */
static int steps_state(const occ_model *m, occ_data *d, int n, double *out)
{
    int ok = 1;
    for (int s = 0; s < n && ok; s++) {
        ok = occ_step(m, d) == 0;
        for (int b = 0; b < N_BODIES; b++, out += 18) {
            occ_kinematics k;
            com_kinematics(d, b, &k);
            memcpy(out, k.pos, 3 * sizeof(double));
            memcpy(out + 3, k.vel, 3 * sizeof(double));
            memcpy(out + 6, k.acc, 3 * sizeof(double));
            memcpy(out + 9, k.rot, 9 * sizeof(double));
        }
    }
    return ok;
}

/* Largest difference between the current COM states of bodies [from, to) of two data. */
static double state_difference(const occ_data *a, const occ_data *b, int from, int to)
{
    double worst = 0;
    for (int body = from; body < to; body++) {
        occ_kinematics ka, kb;
        com_kinematics(a, body, &ka);
        com_kinematics(b, body, &kb);
        for (int i = 0; i < 3; i++) {
            worst = fmax(worst, fabs(ka.pos[i] - kb.pos[i]));
            worst = fmax(worst, fabs(ka.vel[i] - kb.vel[i]));
            worst = fmax(worst, fabs(ka.angvel[i] - kb.angvel[i]));
        }
        for (int i = 0; i < 9; i++) worst = fmax(worst, fabs(ka.rot[i] - kb.rot[i]));
    }
    return worst;
}

enum { AFTER = 100 };

static void check_saved_state(const occ_model *m)
{
    char err[1024];
    const char *merged_file = fixture_write("merged.state", ""), *joint_file = fixture_write("joint.state", "");
    occ_data *d = create(m, 1, 1), *e = create(m, 1, 1), *u = create(m, 0, 1), *v = create(m, 0, 1);
    static double first[AFTER * N_BODIES * 18], again[AFTER * N_BODIES * 18];
    CHECK(d && e && u && v);
    if (!d || !e || !u || !v) goto done;
    add_force(d), add_force(e), add_force(u), add_force(v);
    for (int s = 0; s < 300; s++) CHECK(occ_step(m, d) == 0 && occ_step(m, u) == 0);
    CHECK(occ_data_state_save(d, merged_file, NULL, 0, err, sizeof err) == 0);
    CHECK(occ_data_state_save(u, joint_file, NULL, 0, err, sizeof err) == 0);
    char *text = fixture_read(merged_file, NULL);
    CHECK(text && strstr(text, "occusim-state 2") && strstr(text, "section clusters 13\n"));
    free(text);
    /* exact: the merged body's own state, so the steps after it are bit for bit the saving run's
     * (which continues from the state as read back, like run.c, since ODE renormalises the
     * quaternion it is given) */
    CHECK(occ_data_state_load(d, merged_file, NULL, 0, err, sizeof err) == 0);
    CHECK(occ_data_state_load(e, merged_file, NULL, 0, err, sizeof err) == 0);
    CHECK(state_difference(d, e, 0, N_BODIES) == 0);
    CHECK(steps_state(m, d, AFTER, first) && steps_state(m, e, AFTER, again));
    CHECK(memcmp(first, again, sizeof first) == 0);
    /* across modes each body's own COM state stands in: merged into fixed joints, every body to
     * rounding of the offsets (1e-12 on values up to a few m and m/s); fixed joints into merged,
     * the cluster's top a and the hinged c to rounding, b moved onto a rigidly, which leaves the
     * saved fixed joint's own error (compared with the kinematics of b's COM on a, 1e-2) */
    CHECK(occ_data_state_load(v, merged_file, NULL, 0, err, sizeof err) == 0);
    CHECK(occ_data_state_load(e, merged_file, NULL, 0, err, sizeof err) == 0);
    double into_joint = state_difference(e, v, 0, N_BODIES);
    CHECK(occ_data_state_load(e, joint_file, NULL, 0, err, sizeof err) == 0);
    CHECK(occ_data_state_load(v, joint_file, NULL, 0, err, sizeof err) == 0);
    double into_merged = fmax(state_difference(e, v, A, A + 1), state_difference(e, v, C, C + 1));
    double b_off = state_difference(e, v, B, B + 1);
    printf("state across modes: merged into fixed joint %.3g, fixed joint into merged %.3g (b: %.3g)\n", into_joint,
           into_merged, b_off);
    CHECK(into_joint < 1e-12);
    CHECK(into_merged < 1e-12);
    CHECK(b_off < 1e-2);
done:
    occ_data_free(d), occ_data_free(e), occ_data_free(u), occ_data_free(v);
    remove(merged_file);
    remove(joint_file);
}

/* The occupant on the car seat, 0.5 s of settling and 0.5 s of the vertical multisine, merged or
 * not; the channels into dir. */
static int run_seat(int merge, const char *dir)
{
    char err[4096];
    occ_override ov[] = {{"duration", "0.5"},
                         {"settle", "0.5"},
                         {"output.rate", "1000"},
                         {"output.channels", "[T1.pos.*, T1.acc.*, T1.pos@trunk.*, head_cg.pos.*, head_cg.acc.*, head.rot.*]"},
                         {"merge_fixed", merge ? "true" : "false"}};
    occ_scenario *s = occ_scenario_load_with("scenarios/car_seat_vertical_vibration.yaml", ov, 5, err, sizeof err);
    occ_model *model = s ? occ_scenario_load_model(s, err, sizeof err) : NULL;
    int rc = model ? occ_run_with_model(s, model, dir, NULL, NULL, NULL, err, sizeof err) : 2;
    if (rc) fprintf(stderr, "%s\n", err);
    occ_model_free(model);
    occ_scenario_free(s);
    return rc;
}

/* Largest difference of the channels matching `pattern` between two runs, and their largest
 * magnitude in the second. */
static double channel_difference(const rp_run *a, const rp_run *b, const char *pattern, double *peak)
{
    int ca[16], cb[16];
    int n = rp_run_match(a, pattern, ca, 16);
    CHECK(n > 0 && n == rp_run_match(b, pattern, cb, 16) && a->n == b->n);
    double worst = 0;
    *peak = 0;
    for (int c = 0; c < n; c++)
        for (int r = 0; r < a->n && a->n == b->n; r++) {
            worst = fmax(worst, fabs(a->table->cols[ca[c]][r] - b->table->cols[cb[c]][r]));
            *peak = fmax(*peak, fabs(b->table->cols[cb[c]][r]));
        }
    return worst;
}

static void check_occupant(void)
{
    const char *dir_m = "build_test_merge_fixed_merged", *dir_j = "build_test_merge_fixed_joint";
    CHECK(run_seat(1, dir_m) == 0);
    CHECK(run_seat(0, dir_j) == 0);
    char err[1024];
    rp_run a, b;
    if (rp_run_open(dir_m, &a, err, sizeof err) || rp_run_open(dir_j, &b, err, sizeof err)) {
        CHECK(0);
        fprintf(stderr, "%s\n", err);
        return;
    }
    double peak, d_pos = channel_difference(&a, &b, "T1.pos.?", &peak);
    double peak_acc, d_acc = channel_difference(&a, &b, "T1.acc.?", &peak_acc);
    double peak_head, d_head = channel_difference(&a, &b, "head_cg.pos.?", &peak_head);
    double peak_hacc, d_hacc = channel_difference(&a, &b, "head_cg.acc.?", &peak_hacc);
    double peak_rot, d_rot = channel_difference(&a, &b, "head.rot.?", &peak_rot);
    printf("occupant merged vs fixed joint: T1 pos %.3g m (of %.3g), acc %.3g of %.3g m/s^2; head_cg pos %.3g m "
           "(of %.3g), acc %.3g of %.3g m/s^2, head rot %.3g rad (of %.3g)\n",
           d_pos, peak, d_acc, peak_acc, d_head, peak_head, d_hacc, peak_hacc, d_rot, peak_rot);
    /* The modes differ by O(h) (the fixed joint's constraint error and its split gyroscopic
     * terms, check_free_motion), here over 0.5 s of settling and 0.5 s of vibration at slow
     * rotation; measured: positions 2e-8 m, head rotation 7e-7 rad, accelerations 3e-5 of their
     * 2.7 m/s^2 peaks. Bounds 30 to 50 times that: 1e-6 m, 2e-5 rad, 1e-3 of the peak. */
    CHECK(d_pos < 1e-6 && d_head < 1e-6);
    CHECK(d_rot < 2e-5);
    CHECK(d_acc < 1e-3 * peak_acc && d_hacc < 1e-3 * peak_hacc);
    /* T1's origin in the trunk's frame is the fixed joint's origin: exact with the merge (the
     * CSV's 9 digits), to the constraint error without */
    double off[3] = {-0.037801246873, 0.435724314029, 0}, worst_m = 0, worst_j = 0;
    const char *axis = "xyz";
    for (int k = 0; k < 3; k++) {
        char name[64];
        snprintf(name, sizeof name, "T1.pos@trunk.%c", axis[k]);
        int ca = rp_run_column(&a, name, err, sizeof err), cb = rp_run_column(&b, name, err, sizeof err);
        CHECK(ca > 0 && cb > 0);
        for (int r = 0; ca > 0 && cb > 0 && r < a.n; r++) {
            worst_m = fmax(worst_m, fabs(a.table->cols[ca][r] - off[k]));
            worst_j = fmax(worst_j, fabs(b.table->cols[cb][r] - off[k]));
        }
    }
    printf("T1 origin on the trunk: merged %.3g m, fixed joint %.3g m from the joint origin\n", worst_m, worst_j);
    CHECK(worst_m < 1e-9);
    rp_run_close(&a);
    rp_run_close(&b);
}

int main(void)
{
    char err[1024];
    occ_model *m = occ_model_load(fixture_write("pair.urdf", pair_urdf), err, sizeof err);
    for (int i = 0; i < 3; i++) force_signal[i] = constant(F[i]);
    CHECK(m && force_signal[0] && force_signal[1] && force_signal[2]);
    if (!m) {
        fprintf(stderr, "%s\n", err);
        return check_report("test_merge_fixed");
    }
    check_composite(m);
    check_free_motion(m);
    check_driven_member(m, 1);
    check_driven_member(m, 0);
    check_saved_state(m);
    check_occupant();
    occ_model_free(m);
    for (int i = 0; i < 3; i++) occ_signal_free(force_signal[i]);
    return check_report("test_merge_fixed");
}
