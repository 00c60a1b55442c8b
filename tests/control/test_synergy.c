/* test_synergy.c - synergy patterns and the start in balance.
 *  - a mirror-symmetric fixture (a head on a ball joint, four muscle pairs mirrored in z):
 *    every pattern gives its unit moment within 1e-6 relative, recomputed here from the public
 *    moment arms and muscle outputs; activations are >= 0; the flexion and extension patterns
 *    give mirror muscles the same activation, and the bending and twist patterns of opposite
 *    sides are mirror images, within 1e-9 of the largest activation; KKT residuals.
 *  - neck_m50 (72 muscles): the same moment, sign and KKT checks for the six directions, the
 *    cocontraction (zero moment) and postural (gravity) patterns.
 *  - start in balance: neck_m50 sitting, rigid tendons (the model's), every activation set to
 *    the balance activation from t = 0 (occ_data_set_activation): the head's angular
 *    acceleration over the first step is below 1e-3 rad/s^2 (measured 2.5e-4, the constraint
 *    solver's residual); with the muscles' minimum
 *    activation it is above 5 rad/s^2 (the check can fail). The controller set applies the
 *    balance itself at creation: the same bound.
 *  - translation synergies (test_translation, below). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "occusim/control.h"
#include "occusim/occusim.h"

static char err[1024];

/* Muscle pair rows: base point -> head point (head link frame); the left muscle mirrors z. */
static const double pairs[4][6] = {
    {0.05, 0.0, 0.03, 0.05, 0.05, 0.03},    /* anterior: flexor */
    {-0.05, 0.0, 0.03, -0.05, 0.05, 0.03},  /* posterior: extensor */
    {0.04, 0.0, 0.06, 0.06, 0.05, -0.02},   /* anterior oblique: twist */
    {-0.04, 0.0, 0.06, -0.06, 0.05, -0.02}, /* posterior oblique: twist */
};

static const char *symmetric_urdf(void)
{
    static char u[8000];
    size_t k = 0;
    k += (size_t)snprintf(u + k, sizeof u - k,
        "<?xml version=\"1.0\"?>\n<robot name=\"sym\" xmlns:occ=\"https://occusim.org/ns/1\">\n"
        "<link name=\"base\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n"
        "<link name=\"head\"><inertial><origin xyz=\"0.02 0.05 0\"/><mass value=\"4\"/><inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.015\" iyz=\"0\" izz=\"0.02\"/></inertial></link>\n"
        "<joint name=\"neck\" type=\"floating\"><parent link=\"base\"/><child link=\"head\"/><origin xyz=\"0 0.1 0\"/>\n"
        "  <occ:spherical order=\"zxy\"/></joint>\n");
    for (int p = 0; p < 4; p++)
        for (int side = 0; side < 2; side++) {
            double s = side ? -1 : 1;
            const double *r = pairs[p];
            k += (size_t)snprintf(u + k, sizeof u - k,
                "<occ:muscle name=\"m%d_%c\" max_isometric_force=\"%g\" optimal_fiber_length=\"0.08\" tendon_slack_length=\"0.03\" pennation_angle=\"0.1\" tendon=\"rigid\">\n"
                "  <occ:via link=\"base\" xyz=\"%.17g %.17g %.17g\"/>\n  <occ:via link=\"head\" xyz=\"%.17g %.17g %.17g\"/>\n</occ:muscle>\n",
                p, side ? 'L' : 'R', 100.0 + 20 * p, r[0], r[1] - 0.1 * 0, s * r[2], r[3], r[4], s * r[5]);
        }
    snprintf(u + k, sizeof u - k, "</robot>\n");
    return u;
}

/* Chain moment of an activation pattern, from the public API: sum over the chain's joints of
 * moment arm x F_max f_AL cos(alpha) x a. */
static void moment_of(const occ_model *m, const occ_data *d, const double *a, double M[3])
{
    static const double axes[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    M[0] = M[1] = M[2] = 0;
    for (int i = 0; i < m->n_muscles; i++) {
        const occ_muscle_state *s = occ_data_muscle(d, i);
        double g = m->muscles[i].mech.p.max_isometric_force * s->out.f_al * s->out.cos_pennation;
        for (int j = 0; j < m->n_joints; j++)
            for (int k = 0; k < 3; k++) M[k] += occ_data_moment_arm(d, i, j, axes[k]) * g * a[i];
    }
}

static const double dir_moment[OCC_DIR_COUNT][3] = {
    {0, 0, -1}, {0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};

/* The checks every synergy set must pass. */
static void check_patterns(const occ_model *m, const occ_data *d, const occ_synergy_info *s)
{
    for (int k = 0; k < OCC_DIR_COUNT + 2; k++) {
        const double *a = k < OCC_DIR_COUNT ? s->pattern[k] : k == OCC_DIR_COUNT ? s->cocontraction : s->postural;
        double want[3] = {0, 0, 0}, M[3], scale = 1;
        if (k < OCC_DIR_COUNT) memcpy(want, dir_moment[k], sizeof want);
        if (k == OCC_DIR_COUNT + 1) {
            for (int i = 0; i < 3; i++) want[i] = -s->gravity[i];
            scale = fabs(s->gravity[2]);
        }
        if (k == OCC_DIR_COUNT) { /* zero moment: relative to the moment of a uniform pattern */
            double *one = malloc(sizeof(double) * (size_t)m->n_muscles), M1[3];
            for (int i = 0; i < m->n_muscles; i++) one[i] = 1;
            moment_of(m, d, one, M1);
            scale = fmax(fabs(M1[0]), fmax(fabs(M1[1]), fabs(M1[2])));
            free(one);
        }
        moment_of(m, d, a, M);
        for (int i = 0; i < 3; i++) CHECK_NEAR(M[i], want[i], 1e-6 * scale);
        double amin = 0;
        for (int i = 0; i < m->n_muscles; i++) amin = fmin(amin, a[i]);
        CHECK(amin >= 0);
        CHECK(s->report[k].stationarity < 1e-6);
        CHECK(s->report[k].dual > -1e-6);
        CHECK(s->report[k].bound <= 0);
    }
}

static double mirror_error(const occ_model *m, const double *a, const double *b)
{
    double worst = 0, amax = 1e-300;
    for (int i = 0; i < m->n_muscles; i++) amax = fmax(amax, fmax(a[i], b[i]));
    for (int i = 0; i < m->n_muscles; i++) {
        char name[80];
        snprintf(name, sizeof name, "%s", m->muscles[i].name);
        size_t n = strlen(name);
        if (n < 2 || name[n - 2] != '_' || name[n - 1] != 'R') continue;
        name[n - 1] = 'L';
        int j = occ_model_muscle_index(m, name);
        if (j >= 0) worst = fmax(worst, fabs(a[i] - b[j]) / amax);
    }
    return worst;
}

static void test_symmetric(void)
{
    occ_model *m = occ_model_load(fixture_write("sym.urdf", symmetric_urdf()), err, sizeof err);
    CHECK(m != NULL);
    if (!m) {
        fprintf(stderr, "%s\n", err);
        return;
    }
    occ_sim_def def = occ_sim_def_default();
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    occ_chain_def ch = {"head", ""};
    occ_synergy_info s;
    CHECK(occ_synergy_compute(m, d, &ch, &s, err, sizeof err) == 0);
    check_patterns(m, d, &s);
    double e_fl = mirror_error(m, s.pattern[OCC_DIR_FLEXION], s.pattern[OCC_DIR_FLEXION]);
    double e_ex = mirror_error(m, s.pattern[OCC_DIR_EXTENSION], s.pattern[OCC_DIR_EXTENSION]);
    double e_bend = mirror_error(m, s.pattern[OCC_DIR_RIGHT_BEND], s.pattern[OCC_DIR_LEFT_BEND]);
    double e_twist = mirror_error(m, s.pattern[OCC_DIR_LEFT_TWIST], s.pattern[OCC_DIR_RIGHT_TWIST]);
    printf("symmetric fixture: mirror errors flexion %.2e extension %.2e bending %.2e twist %.2e\n", e_fl, e_ex,
           e_bend, e_twist);
    CHECK(e_fl <= 1e-9);
    CHECK(e_ex <= 1e-9);
    CHECK(e_bend <= 1e-9);
    CHECK(e_twist <= 1e-9);
    CHECK(s.report[OCC_DIR_FLEXION].polished == 1);
    occ_synergy_info_free(&s);
    occ_data_free(d);
    occ_model_free(m);
}

static void test_neck(void)
{
    occ_model *m = occ_model_load("models/neck_m50.urdf", err, sizeof err);
    CHECK(m != NULL);
    if (!m) return;
    occ_sim_def def = occ_sim_def_default();
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    occ_chain_def ch = {"head", ""};
    occ_synergy_info s;
    CHECK(occ_synergy_compute(m, d, &ch, &s, err, sizeof err) == 0);
    check_patterns(m, d, &s);
    /* the neck is nearly, not exactly, mirror-symmetric (e.g. Geniohyoid's C1 points differ by
     * 1.2 mm between sides): report the asymmetry, bound it loosely */
    double e_fl = mirror_error(m, s.pattern[OCC_DIR_FLEXION], s.pattern[OCC_DIR_FLEXION]);
    double e_ex = mirror_error(m, s.pattern[OCC_DIR_EXTENSION], s.pattern[OCC_DIR_EXTENSION]);
    printf("neck_m50: mirror errors flexion %.2e extension %.2e; chain gravity moment %.4f N m\n", e_fl, e_ex,
           s.gravity[2]);
    CHECK(e_fl < 0.1);
    CHECK(e_ex < 0.1);
    occ_synergy_info_free(&s);
    occ_data_free(d);
    occ_model_free(m);
}

/* Translation synergies (occ_synergy_info.translation).
 *  - the one-joint fixture has none (has_translation 0), and a Happee controller asking for
 *    them (G_trans) is refused with a message;
 *  - neck_m50: the modes are rebuilt here from the joint centres and the head CG (J, then
 *    v_e = J^T (J J^T)^-1 [0; e]). Posing the chain at eps v_e moves the head CG by eps e
 *    within 1 % of eps and turns the head by less than 1 % of eps (both first-order terms are
 *    exact, the error is O(eps); eps such that the largest joint rotation is 1e-4 rad). The
 *    library's mode forces equal the virtual
 *    work -g_i dL_i/d(eps), by central differences of the path lengths, within 1e-5 of the
 *    largest (the difference error is O(eps^2)). Each pattern is >= 0, gives the unit force
 *    along its mode within 1e-6 N, zero along the other two and zero chain moment (within
 *    1e-6 of a uniform pattern's), with its KKT residuals; right and left are mirror images
 *    within 0.1 of the largest activation (the neck is nearly symmetric, as above). */
static void translation_modes_here(const occ_model *m, const occ_data *d, double V[3][24])
{
    int head = occ_model_body(m, "head"), pt = occ_model_point(m, "head_cg");
    occ_kinematics k;
    occ_data_point_kinematics(d, head, m->points[pt].pos, &k);
    double J[24][6], A[6][6] = {{0}};
    for (int j = 0; j < 8; j++) {
        occ_kinematics kc;
        const double o[3] = {0, 0, 0};
        occ_data_point_kinematics(d, m->joints[j].child, o, &kc);
        double r[3] = {k.pos[0] - kc.pos[0], k.pos[1] - kc.pos[1], k.pos[2] - kc.pos[2]};
        for (int a = 0; a < 3; a++) {
            double e[3] = {a == 0, a == 1, a == 2}, *c = J[3 * j + a];
            c[0] = e[0], c[1] = e[1], c[2] = e[2];
            c[3] = e[1] * r[2] - e[2] * r[1], c[4] = e[2] * r[0] - e[0] * r[2], c[5] = e[0] * r[1] - e[1] * r[0];
        }
    }
    for (int q = 0; q < 24; q++)
        for (int r = 0; r < 6; r++)
            for (int t = 0; t < 6; t++) A[r][t] += J[q][r] * J[q][t];
    for (int e = 0; e < 3; e++) {
        /* A y = [0; e] by Gauss-Jordan (A is symmetric positive definite, 6 x 6) */
        double M[6][7];
        for (int r = 0; r < 6; r++) {
            for (int t = 0; t < 6; t++) M[r][t] = A[r][t];
            M[r][6] = r == 3 + e;
        }
        for (int c = 0; c < 6; c++)
            for (int r = 0; r < 6; r++) {
                if (r == c) continue;
                double f = M[r][c] / M[c][c];
                for (int t = c; t < 7; t++) M[r][t] -= f * M[c][t];
            }
        for (int q = 0; q < 24; q++) {
            V[e][q] = 0;
            for (int r = 0; r < 6; r++) V[e][q] += J[q][r] * M[r][6] / M[r][r];
        }
    }
}

static void test_translation(void)
{
    /* one joint: no translation synergies, and G_trans is refused */
    occ_model *f = occ_model_load(fixture_write("sym.urdf", symmetric_urdf()), err, sizeof err);
    occ_sim_def def = occ_sim_def_default();
    occ_data *fd = f ? occ_data_create(f, &def, err, sizeof err) : NULL;
    occ_chain_def ch = {"head", ""};
    occ_synergy_info s;
    CHECK(fd && occ_synergy_compute(f, fd, &ch, &s, err, sizeof err) == 0);
    if (fd) {
        CHECK(s.has_translation == 0);
        occ_synergy_info_free(&s);
        occ_controller_def h = occ_controller_def_default(OCC_CTRL_HAPPEE);
        h.happee.G_trans[0] = 1;
        CHECK(occ_controller_set_create(f, fd, &h, 1, def.step, err, sizeof err) == NULL);
        CHECK_CONTAINS(err, "G_trans");
        occ_data_free(fd);
    }
    occ_model_free(f);

    occ_model *m = occ_model_load("models/neck_m50.urdf", err, sizeof err);
    if (!m) return;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    CHECK(occ_synergy_compute(m, d, &ch, &s, err, sizeof err) == 0);
    CHECK(s.has_translation == 1);
    CHECK(m->n_joints == 8);
    if (!s.has_translation || m->n_joints != 8) return;
    int n = m->n_muscles, head = occ_model_body(m, "head"), pt = occ_model_point(m, "head_cg");
    double V[3][24];
    translation_modes_here(m, d, V);
    for (int e = 0; e < 3; e++) {
        double L[2][72], pos[2][3], R[2][9], vmax = 0;
        for (int q = 0; q < 24; q++) vmax = fmax(vmax, fabs(V[e][q]));
        double eps = 1e-4 / vmax; /* m: the largest joint rotation is 1e-4 rad */
        for (int side = 0; side < 2; side++) {
            occ_data *p = occ_data_create(m, &def, err, sizeof err);
            double sg = side ? -eps : eps;
            for (int j = 0; j < 8; j++) {
                double q[3] = {sg * V[e][3 * j], sg * V[e][3 * j + 1], sg * V[e][3 * j + 2]};
                CHECK(occ_data_set_joint_position(p, j, q, 3) == 0);
            }
            occ_kinematics k;
            occ_data_point_kinematics(p, head, m->points[pt].pos, &k);
            memcpy(pos[side], k.pos, sizeof k.pos);
            memcpy(R[side], k.rot, sizeof k.rot);
            for (int i = 0; i < n && i < 72; i++) L[side][i] = occ_data_muscle(p, i)->length;
            occ_data_free(p);
        }
        occ_kinematics k0;
        occ_data_point_kinematics(d, head, m->points[pt].pos, &k0);
        for (int a = 0; a < 3; a++) CHECK_NEAR((pos[0][a] - k0.pos[a]) / eps, a == e, 0.01);
        /* rotation: the skew part of R, first order in eps */
        CHECK(fabs(R[0][7] - R[0][5]) / 2 < 0.01 * eps && fabs(R[0][2] - R[0][6]) / 2 < 0.01 * eps &&
              fabs(R[0][3] - R[0][1]) / 2 < 0.01 * eps);
        double fmx = 0, worst = 0;
        for (int i = 0; i < n; i++) fmx = fmax(fmx, fabs(s.translation_force[e * n + i]));
        for (int i = 0; i < n && i < 72; i++) {
            const occ_muscle_state *ms = occ_data_muscle(d, i);
            double g = m->muscles[i].mech.p.max_isometric_force * ms->out.f_al * ms->out.cos_pennation;
            double vw = -g * (L[0][i] - L[1][i]) / (2 * eps);
            worst = fmax(worst, fabs(vw - s.translation_force[e * n + i]));
        }
        printf("translation mode %c: %.3g rad/m at most; virtual work vs mode force, largest difference %.2e of "
               "%.3g N\n", "xyz"[e], vmax, worst, fmx);
        CHECK(worst < 1e-5 * fmx);
    }
    static const double want[OCC_TDIR_COUNT][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}};
    double *one = malloc(sizeof(double) * (size_t)n), M1[3];
    for (int i = 0; i < n; i++) one[i] = 1;
    moment_of(m, d, one, M1);
    double mscale = fmax(fabs(M1[0]), fmax(fabs(M1[1]), fabs(M1[2])));
    for (int k = 0; k < OCC_TDIR_COUNT; k++) {
        const double *a = s.translation[k];
        double M[3], amin = 0, amax = 0;
        moment_of(m, d, a, M);
        for (int i = 0; i < 3; i++) CHECK_NEAR(M[i], 0, 1e-6 * mscale);
        for (int e = 0; e < 3; e++) {
            double F = 0;
            for (int i = 0; i < n; i++) F += s.translation_force[e * n + i] * a[i];
            CHECK_NEAR(F, want[k][e], 1e-6);
        }
        for (int i = 0; i < n; i++) amin = fmin(amin, a[i]), amax = fmax(amax, a[i]);
        CHECK(amin >= 0);
        CHECK(s.translation_report[k].stationarity < 1e-6);
        CHECK(s.translation_report[k].dual > -1e-6);
        printf("translation pattern %d: largest activation %.4g per N\n", k, amax);
    }
    double e_lr = mirror_error(m, s.translation[OCC_TDIR_RIGHT], s.translation[OCC_TDIR_LEFT]);
    double e_fw = mirror_error(m, s.translation[OCC_TDIR_FORWARD], s.translation[OCC_TDIR_FORWARD]);
    printf("translation patterns: mirror errors right/left %.2e forward %.2e\n", e_lr, e_fw);
    CHECK(e_lr < 0.1);
    CHECK(e_fw < 0.1);
    /* a Happee controller with G_trans registers the force channels */
    occ_controller_def h = occ_controller_def_default(OCC_CTRL_HAPPEE);
    h.happee.G_trans[0] = h.happee.G_trans[1] = 1;
    occ_controller_set *cs = occ_controller_set_create(m, d, &h, 1, def.step, err, sizeof err);
    CHECK(cs != NULL);
    int found = 0;
    for (int i = 0; cs && i < occ_controller_set_n_channels(cs); i++)
        found += strcmp(occ_controller_set_channel_name(cs, i), "ctrl.happee.vcr_force_ap") == 0;
    CHECK(found == 1);
    occ_controller_set_free(cs);
    free(one);
    occ_synergy_info_free(&s);
    occ_data_free(d);
    occ_model_free(m);
}

/* The head's angular acceleration over the first step, starting with every activation at a
 * (occ_data_set_activation; NULL: the muscles' initial, minimum activation) and the
 * excitation held at it. */
static double first_step_head_acc(const occ_model *m, const double *a)
{
    occ_sim_def def = occ_sim_def_default();
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    for (int i = 0; a && i < m->n_muscles; i++) CHECK(occ_data_set_activation(d, i, a[i]) == 0);
    CHECK(occ_step(m, d) == 0);
    occ_kinematics k;
    const double o[3] = {0, 0, 0};
    occ_data_point_kinematics(d, occ_model_body(m, "head"), o, &k);
    double acc = sqrt(k.angacc[0] * k.angacc[0] + k.angacc[1] * k.angacc[1] + k.angacc[2] * k.angacc[2]);
    occ_data_free(d);
    return acc;
}

static void test_start_in_balance(void)
{
    occ_model *m = occ_model_load("models/neck_m50.urdf", err, sizeof err);
    if (!m) return;
    occ_sim_def def = occ_sim_def_default();
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    double *a = malloc(sizeof(double) * (size_t)m->n_muscles), residual;
    occ_chain_def ch = {"head", ""};
    occ_qp_report rep;
    CHECK(occ_balance_activation(m, d, &ch, a, &residual, &rep, err, sizeof err) == 0);
    CHECK(residual < 1e-9);
    for (int i = 0; i < m->n_muscles; i++) CHECK(a[i] >= m->muscles[i].mech.p.minimum_activation && a[i] <= 1);
    double balanced = first_step_head_acc(m, a), unbalanced = first_step_head_acc(m, NULL);
    printf("start in balance: residual %.2e N m; head angular acceleration over the first step %.3e rad/s^2 "
           "(default activation: %.3e)\n", residual, balanced, unbalanced);
    CHECK(balanced < 1e-3);
    CHECK(unbalanced > 5);
    /* the set reports the same baseline as its initial excitation */
    occ_controller_def cd = occ_controller_def_default(OCC_CTRL_POSTURAL);
    occ_controller_set *s = occ_controller_set_create(m, d, &cd, 1, def.step, err, sizeof err);
    double *b = malloc(sizeof(double) * (size_t)m->n_muscles);
    CHECK(occ_controller_set_initial_excitation(s, b, m->n_muscles) == 0);
    double worst = 0;
    for (int i = 0; i < m->n_muscles; i++) worst = fmax(worst, fabs(a[i] - b[i]));
    CHECK_NEAR(worst, 0, 1e-12);
    CHECK(occ_step(m, d) == 0);
    occ_kinematics k;
    const double o[3] = {0, 0, 0};
    occ_data_point_kinematics(d, occ_model_body(m, "head"), o, &k);
    double acc = sqrt(k.angacc[0] * k.angacc[0] + k.angacc[1] * k.angacc[1] + k.angacc[2] * k.angacc[2]);
    printf("controller set at creation: head angular acceleration over the first step %.3e rad/s^2\n", acc);
    CHECK(acc < 1e-3);
    occ_controller_set_free(s);
    free(b);
    free(a);
    occ_data_free(d);
    occ_model_free(m);
}

/* The set-up memo (src/control/setup_memo.c): computing again at the same state gives the same
 * bits; at another posture the answer is computed anew (it differs); back at the first state,
 * the first answer again. Balance activation alike. */
static int same_synergy(const occ_synergy_info *a, const occ_synergy_info *b)
{
    size_t sz = sizeof(double) * (size_t)a->n_muscles;
    int same = a->n_muscles == b->n_muscles && memcmp(a->moment, b->moment, 3 * sz) == 0 &&
               memcmp(a->postural, b->postural, sz) == 0 && memcmp(a->cocontraction, b->cocontraction, sz) == 0;
    for (int k = 0; k < OCC_DIR_COUNT; k++) same &= memcmp(a->pattern[k], b->pattern[k], sz) == 0;
    return same;
}

static void test_memo(void)
{
    occ_model *m = occ_model_load("models/neck_m50.urdf", err, sizeof err);
    CHECK(m != NULL);
    if (!m) return;
    occ_sim_def def = occ_sim_def_default();
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    occ_chain_def ch = {"head", ""};
    int n = m->n_muscles, j = occ_model_joint(m, "C4-C5");
    occ_synergy_info a, b, c;
    double *ba = calloc((size_t)n, sizeof(double)), *bb = calloc((size_t)n, sizeof(double));
    double *bc = calloc((size_t)n, sizeof(double)), ra, rb, rc;
    CHECK(ba && bb && bc && j >= 0);
    CHECK(occ_synergy_compute(m, d, &ch, &a, err, sizeof err) == 0);
    CHECK(occ_balance_activation(m, d, &ch, ba, &ra, NULL, err, sizeof err) == 0);
    const double q1[3] = {0, 0, 0.05}, q0[3] = {0, 0, 0};
    CHECK(occ_data_set_joint_position(d, j, q1, 3) == 0);
    CHECK(occ_synergy_compute(m, d, &ch, &b, err, sizeof err) == 0);
    CHECK(occ_balance_activation(m, d, &ch, bb, &rb, NULL, err, sizeof err) == 0);
    CHECK(!same_synergy(&a, &b));
    CHECK(memcmp(ba, bb, sizeof(double) * (size_t)n) != 0);
    CHECK(occ_data_set_joint_position(d, j, q0, 3) == 0);
    CHECK(occ_synergy_compute(m, d, &ch, &c, err, sizeof err) == 0);
    CHECK(occ_balance_activation(m, d, &ch, bc, &rc, NULL, err, sizeof err) == 0);
    CHECK(same_synergy(&a, &c));
    CHECK(memcmp(ba, bc, sizeof(double) * (size_t)n) == 0 && ra == rc);
    occ_synergy_info_free(&a);
    occ_synergy_info_free(&b);
    occ_synergy_info_free(&c);
    free(ba);
    free(bb);
    free(bc);
    occ_data_free(d);
    occ_model_free(m);
}

int main(void)
{
    test_memo();
    test_symmetric();
    test_neck();
    test_start_in_balance();
    test_translation();
    return check_report("test_synergy");
}
