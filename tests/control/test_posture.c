/* test_posture.c - posture holding (SCIENCE.md 6.4): neck_m50, T1 fixed, 10 s in sitting, prone
 * and supine gravity, from the neutral posture, each strategy with its default gains and the
 * start in balance. Bounds (measured values in docs/controllers.md, section "Posture holding"):
 * the head's pitch stays within 3.5 deg of its start and every joint's flexion-extension
 * within 5 deg, over the whole 10 s (largest measured: 2.07 deg head, 2.91 deg joint, zheng supine).
 * Putra's published gains on the balance activation hold all three within the same bounds
 * (supine they drifted 12.7 deg on the period-two limit cycle that implicit muscle velocity
 * terms removed, docs/controllers.md 6.3).
 * Two identical runs end with bit-identical head pitch (determinism).
 * Negative control: the balance activation alone (no feedback) does not hold: after a small
 * push (0.05 N m for 50 ms) the chain buckles by more than 10 deg within 4 s (SCIENCE.md 5a:
 * without the CCR no static equilibrium is stable), where the Happee neck holds the same push
 * within the bounds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "occusim/control.h"
#include "occusim/occusim.h"

static char err[1024];

typedef struct hold_result {
    double head_max;  /* deg */
    double joint_max; /* deg, over every joint's z coordinate */
    double head_end;  /* rad: the last head pitch (determinism check) */
    int failed;
} hold_result;

/* Holds for T s; `push` (N m, 0: none) is a half-sine head pitch torque of 50 ms at 0.1 s. */
static hold_result hold_pushed(const occ_model *m, const double g[3], const occ_controller_def *cd, int n, double T,
                               double push)
{
    hold_result r = {0, 0, 0, 0};
    occ_sim_def def = occ_sim_def_default();
    memcpy(def.gravity, g, sizeof def.gravity);
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    occ_signal *pulse = NULL;
    if (push != 0) {
        occ_signal_def sd = occ_signal_def_default();
        sd.kind = OCC_SIGNAL_HALF_SINE;
        sd.amplitude = push;
        sd.start = 0.1;
        sd.duration = 0.05;
        pulse = occ_signal_create(&sd, "push", err, sizeof err);
        occ_load load = {{0}, {0, 0, pulse}, {0, 0, 0}, 0};
        CHECK(pulse && occ_data_add_load(d, occ_model_body(m, "head"), &load) == 0);
    }
    occ_controller_set *s = occ_controller_set_create(m, d, cd, n, def.step, err, sizeof err);
    CHECK(s != NULL);
    if (!s) {
        fprintf(stderr, "%s\n", err);
        occ_data_free(d);
        r.failed = 1;
        return r;
    }
    int head = occ_model_body(m, "head");
    long steps = lround(T / def.step);
    for (long k = 0; k < steps; k++) {
        if (occ_controller_step(s, m, d) || occ_step(m, d)) {
            r.failed = 1;
            break;
        }
        occ_kinematics kh;
        const double o[3] = {0, 0, 0};
        occ_data_point_kinematics(d, head, o, &kh);
        r.head_end = atan2(kh.rot[3], kh.rot[0]);
        r.head_max = fmax(r.head_max, fabs(r.head_end) * 180 / M_PI);
        for (int j = 0; j < m->n_joints; j++)
            r.joint_max = fmax(r.joint_max, fabs(occ_data_joint_q(d, j)[2]) * 180 / M_PI);
    }
    occ_controller_set_free(s);
    occ_data_free(d);
    occ_signal_free(pulse);
    return r;
}

static hold_result hold(const occ_model *m, const double g[3], const occ_controller_def *cd, int n, double T)
{
    return hold_pushed(m, g, cd, n, T, 0);
}

int main(void)
{
    occ_model *m = occ_model_load("models/neck_m50.urdf", err, sizeof err);
    CHECK(m != NULL);
    if (!m) return check_report("test_posture");
    const double gravity[3][3] = {{0, -9.81, 0}, {9.81, 0, 0}, {-9.81, 0, 0}};
    const char *posture[3] = {"sitting", "prone", "supine"};
    /* Zheng's published sensitivities per posture (SCIENCE.md 5b) */
    const double zheng_G[3] = {0.65, 0.98, 1.1};
    for (int p = 0; p < 3; p++) {
        occ_controller_def cd[2];
        int n;
        for (int strategy = 0; strategy < 4; strategy++) {
            const char *name;
            if (strategy == 0) {
                cd[0] = occ_controller_def_default(OCC_CTRL_HAPPEE);
                n = 1;
                name = "happee";
            } else if (strategy == 1) {
                cd[0] = occ_controller_def_default(OCC_CTRL_ZHENG);
                cd[0].zheng.G_s = cd[0].zheng.G_o = zheng_G[p];
                n = 1;
                name = "zheng";
            } else if (strategy == 2) {
                cd[0] = occ_controller_def_default(OCC_CTRL_POSTURAL);
                cd[1] = occ_controller_def_default(OCC_CTRL_LAMBDA);
                n = 2;
                name = "postural+lambda";
            } else {
                cd[0] = occ_controller_def_default(OCC_CTRL_POSTURAL);
                cd[1] = occ_controller_def_default(OCC_CTRL_PUTRA);
                n = 2;
                name = "postural+putra";
            }
            hold_result r = hold(m, gravity[p], cd, n, 10.0);
            printf("%-8s %-16s max |head pitch| %.3f deg, max |joint rot z| %.3f deg%s\n", posture[p], name,
                   r.head_max, r.joint_max, r.failed ? " (FAILED)" : "");
            CHECK(!r.failed);
            CHECK(r.head_max < 3.5);
            CHECK(r.joint_max < 5.0);
        }
    }
    /* the negative control needs a disturbance: the balance activation is an exact (unstable)
     * equilibrium, and the integrator, with the muscles' velocity terms implicit, adds none.
     * A 0.05 N m, 50 ms head pitch push (6 % of the head's gravity moment) */
    occ_controller_def only = occ_controller_def_default(OCC_CTRL_POSTURAL);
    hold_result r = hold_pushed(m, gravity[0], &only, 1, 4.0, 0.05);
    printf("sitting  balance only     max |head pitch| %.3f deg, max |joint rot z| %.3f deg (pushed)\n", r.head_max,
           r.joint_max);
    CHECK(r.head_max > 10);
    /* the same push on the Happee neck: held within the bounds above */
    occ_controller_def happee = occ_controller_def_default(OCC_CTRL_HAPPEE);
    r = hold_pushed(m, gravity[0], &happee, 1, 4.0, 0.05);
    printf("sitting  happee           max |head pitch| %.3f deg, max |joint rot z| %.3f deg (pushed)\n", r.head_max,
           r.joint_max);
    CHECK(r.head_max < 3.5);
    CHECK(r.joint_max < 5.0);
    /* determinism: two identical runs give the same bits */
    occ_controller_def h = occ_controller_def_default(OCC_CTRL_HAPPEE);
    hold_result a = hold(m, gravity[2], &h, 1, 1.0), b = hold(m, gravity[2], &h, 1, 1.0);
    CHECK(memcmp(&a.head_end, &b.head_end, sizeof a.head_end) == 0);
    occ_model_free(m);
    return check_report("test_posture");
}
