/* test_driven_body.c - a kinematically driven base follows its prescribed motion exactly
 * (position, velocity, acceleration, rotation, angular velocity) and drags a jointed chain
 * with it, the joint anchors staying together; a constant tilt of the root is applied before
 * the first step, with the chain placed after it. */
#include <math.h>

#include "check.h"
#include "fixture.h"
#include "occusim/occusim.h"

static const char *model =
    "<robot name='driven' xmlns:occ='https://occusim.org/ns/1'>\n"
    "  <link name='sled'><inertial><mass value='5'/>"
    "<inertia ixx='0.1' ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/></inertial></link>\n"
    "  <link name='head'><inertial><origin xyz='0 0.1 0'/><mass value='4'/>"
    "<inertia ixx='0.02' ixy='0' ixz='0' iyy='0.015' iyz='0' izz='0.02'/></inertial></link>\n"
    "  <joint name='neck' type='floating'><parent link='sled'/><child link='head'/>"
    "<origin xyz='0 0.3 0'/><occ:spherical/>"
    "<occ:passive axis='z' stiffness='30' damping='1'/><occ:passive axis='x' stiffness='30' damping='1'/>"
    "<occ:passive axis='y' stiffness='30' damping='1'/></joint>\n"
    "</robot>\n";

int main(void)
{
    char err[1024];
    occ_model *m = occ_model_load(fixture_write("driven.urdf", model), err, sizeof err);
    CHECK(m != NULL);
    if (!m) return check_report("test_driven_body");
    /* half-sine acceleration pulse in x (integrated twice), half-sine pitch rotation */
    occ_signal_def ax = occ_signal_def_default();
    ax.kind = OCC_SIGNAL_HALF_SINE;
    ax.quantity = OCC_QUANTITY_ACCELERATION;
    ax.amplitude = -100;
    ax.start = 0.01;
    ax.duration = 0.1;
    occ_signal_def rz = occ_signal_def_default();
    rz.kind = OCC_SIGNAL_HALF_SINE;
    rz.amplitude = -0.3;
    rz.start = 0.02;
    rz.duration = 0.15;
    occ_signal *sx = occ_signal_create(&ax, "ax", err, sizeof err);
    occ_signal *sr = occ_signal_create(&rz, "rz", err, sizeof err);
    CHECK(sx && sr);
    occ_sim_def def = occ_sim_def_default();
    def.step = 2.5e-4;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    occ_motion mo = {{sx, NULL, NULL, NULL, NULL, sr}, {0, 0, 0}};
    CHECK(occ_data_drive(d, 0, &mo) == 0);
    double worst_pos = 0, worst_vel = 0, worst_acc = 0, worst_rot = 0, worst_w = 0, worst_gap = 0;
    const double origin[3] = {0, 0, 0}, anchor_sled[3] = {0, 0.3, 0};
    occ_kinematics ka;
    for (int k = 0; k < 1000; k++) {
        CHECK(occ_step(m, d) == 0);
        double t = occ_data_time(d), x[3], r[3];
        occ_signal_eval(sx, t, x);
        occ_signal_eval(sr, t, r);
        occ_kinematics ks, kh;
        occ_data_point_kinematics(d, 0, origin, &ks);
        /* the pivot is the sled origin: it translates by x(t) only */
        worst_pos = fmax(worst_pos, fabs(ks.pos[0] - x[0]) + fabs(ks.pos[1]));
        worst_vel = fmax(worst_vel, fabs(ks.vel[0] - x[1]));
        worst_acc = fmax(worst_acc, fabs(ks.acc[0] - x[2]));
        worst_rot = fmax(worst_rot, fabs(atan2(ks.rot[3], ks.rot[0]) - r[0]));
        worst_w = fmax(worst_w, fabs(ks.angvel[2] - r[1]));
        /* the neck joint: the head's joint point and the sled's stay together */
        occ_data_point_kinematics(d, 0, anchor_sled, &ka);
        occ_data_point_kinematics(d, 1, origin, &kh);
        double gap = 0;
        for (int i = 0; i < 3; i++) gap += (ka.pos[i] - kh.pos[i]) * (ka.pos[i] - kh.pos[i]);
        worst_gap = fmax(worst_gap, sqrt(gap));
    }
    /* exact to rounding: the driven body is placed from the signal every step */
    CHECK(worst_pos < 1e-12);
    CHECK(worst_vel < 1e-12);
    CHECK(worst_acc < 1e-9);
    CHECK(worst_rot < 1e-12);
    CHECK(worst_w < 1e-12);
    /* constraint drift of the ball joint under a 10 g pulse: ODE's error reduction keeps it
     * below 0.1 mm at this step */
    CHECK(worst_gap < 1e-4);
    /* delta-v of the half-sine acceleration pulse: 2 A T / pi */
    double x[3];
    occ_signal_eval(sx, 0.25, x);
    CHECK_REL(x[1], 2 * -100 * 0.1 / M_PI, 1e-3);
    printf("driven errors: pos %.1e vel %.1e acc %.1e rot %.1e angvel %.1e, joint gap %.2e m\n",
           worst_pos, worst_vel, worst_acc, worst_rot, worst_w, worst_gap);
    occ_data_free(d);

    /* a constant tilt of the root is there before the first step: the sled at 0.3 rad about z
     * at once, the head after it with its joint coordinates kept (to rounding, 1e-12) */
    occ_signal_def tilt = occ_signal_def_default();
    tilt.kind = OCC_SIGNAL_CONSTANT;
    tilt.amplitude = 0.3;
    occ_signal *st = occ_signal_create(&tilt, "tilt", err, sizeof err);
    d = occ_data_create(m, &def, err, sizeof err);
    const double q[3] = {0.1, 0.05, 0.2};
    CHECK(st && d && occ_data_set_joint_position(d, 0, q, 3) == 0);
    occ_motion tm = {{NULL, NULL, NULL, NULL, NULL, st}, {0, 0, 0}};
    CHECK(occ_data_drive(d, 0, &tm) == 0);
    occ_kinematics ks, kh;
    occ_data_point_kinematics(d, 0, origin, &ks);
    occ_data_point_kinematics(d, 1, origin, &kh);
    CHECK(fabs(atan2(ks.rot[3], ks.rot[0]) - 0.3) < 1e-12 && fabs(ks.rot[8] - 1) < 1e-12);
    for (int i = 0; i < 3; i++) CHECK(fabs(occ_data_joint_q(d, 0)[i] - q[i]) < 1e-12);
    /* the head's origin sits on the tilted sled's joint point (0, 0.3, 0) */
    occ_data_point_kinematics(d, 0, anchor_sled, &ka);
    double gap = 0;
    for (int i = 0; i < 3; i++) gap += (ka.pos[i] - kh.pos[i]) * (ka.pos[i] - kh.pos[i]);
    CHECK(sqrt(gap) < 1e-12);
    occ_data_free(d);
    occ_signal_free(st);
    occ_signal_free(sx);
    occ_signal_free(sr);
    occ_model_free(m);
    return check_report("test_driven_body");
}
