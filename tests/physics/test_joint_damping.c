/* test_joint_damping.c - the joint-space implicit damping (src/physics/damping.c):
 * one step of a stiff damper is implicit Euler to rounding, with the inertia a tree gives it,
 * and of a soft one (h c / I below occ_sim_def.explicit_damping_limit) explicit Euler;
 * internal damping of a free pair conserves angular momentum; a light link between heavy ones
 * (the vertebra case, h c / I = 25) released under gravity or on a base driven by a 10 g
 * pulse agrees with ODE's damping rows (occ_sim_def.ode_damping_rows), and both converge
 * with the step. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "occusim/occusim.h"

#define LINK(name, mass, ixx, iyy, izz, com)                                                                   \
    "  <link name='" name "'><inertial><origin xyz='" com "'/><mass value='" mass "'/>"                        \
    "<inertia ixx='" ixx "' ixy='0' ixz='0' iyy='" iyy "' iyz='0' izz='" izz "'/></inertial></link>\n"

static occ_model *load(const char *name, const char *text)
{
    char err[1024];
    occ_model *m = occ_model_load(fixture_write(name, text), err, sizeof err);
    if (!m) fprintf(stderr, "%s\n", err);
    return m;
}

static occ_data *create(const occ_model *m, double h, int rows, int free_base, int gravity)
{
    char err[1024];
    occ_sim_def def = occ_sim_def_default();
    def.step = h;
    def.free_base = free_base;
    def.ode_damping_rows = rows;
    if (!gravity) def.gravity[1] = 0;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    if (!d) fprintf(stderr, "%s\n", err);
    return d;
}

static void angvel(const occ_data *d, int b, double w[3])
{
    occ_kinematics k;
    const double o[3] = {0, 0, 0};
    occ_data_point_kinematics(d, b, o, &k);
    for (int i = 0; i < 3; i++) w[i] = k.angvel[i];
}

static occ_signal *constant(double value)
{
    char err[256];
    occ_signal_def sd = occ_signal_def_default();
    sd.kind = OCC_SIGNAL_CONSTANT;
    sd.amplitude = value;
    return occ_signal_create(&sd, "constant", err, sizeof err);
}

/* A disc (I = 2e-5 kg m^2 about its COM, on the joint) with damping c on a fixed base, under
 * a constant torque T = 0.1 N m about z. With c = 0.5 N m s/rad, h c / I = 25 at 1 ms, far past
 * explicit Euler's limit of 2: the joint is stiff, and implicit Euler of I w' = T - c w gives
 * w1 = (I w0 + h T) / (I + h c) at every step. With c = 0.002, h c / I = 0.1 is below
 * explicit_damping_limit (0.5): explicit Euler, w1 = w0 + h (T - c w0) / I. Either recursion
 * holds to rounding (relative 1e-12 allows the few operations of the inertia assembly).
 * Returns the worst relative deviation. */
static double single_damper(const char *joint, double c)
{
    int stiff = c > 0.01;
    char text[2048];
    int hinge = strcmp(joint, "continuous") == 0;
    snprintf(text, sizeof text,
             "<robot name='damper' xmlns:occ='https://occusim.org/ns/1'>\n" LINK("base", "1", "1", "1", "1", "0 0 0")
                 LINK("disc", "1", "2e-5", "2e-5", "2e-5", "0 0 0")
             "  <joint name='j' type='%s'><parent link='base'/><child link='disc'/><axis xyz='0 0 1'/>%s"
             "<occ:passive %s damping='%g'/></joint>\n</robot>\n",
             hinge ? "continuous" : "floating", hinge ? "" : "<occ:spherical/>", hinge ? "" : "axis='z'", c);
    occ_model *m = load("damper.urdf", text);
    occ_data *d = m ? create(m, 1e-3, 0, 0, 0) : NULL;
    occ_signal *T = constant(0.1);
    CHECK(m && d && T);
    if (!d || !T) return INFINITY;
    occ_load l = {{0}, {0, 0, T}, {0, 0, 0}, 0};
    CHECK(occ_data_add_load(d, 1, &l) == 0);
    const double I = 2e-5, h = 1e-3;
    double w = 0, worst = 0, wn[3];
    for (int k = 0; k < 200; k++) {
        CHECK(occ_step(m, d) == 0);
        w = stiff ? (I * w + h * 0.1) / (I + h * c) : w + h * (0.1 - c * w) / I;
        angvel(d, 1, wn);
        worst = fmax(worst, fabs(wn[2] - w) / w);
    }
    /* after 200 steps the disc turns at the steady T / c within (1 + h c / I)^-200 (stiff) or
     * (1 - h c / I)^200 = 7e-10 (explicit) */
    CHECK(fabs(w - 0.1 / c) < 1e-6 * 0.1 / c);
    occ_data_free(d);
    occ_model_free(m);
    occ_signal_free(T);
    return worst;
}

/* Two discs (I1 = 0.01, I2 = 0.0005 kg m^2), free in space, joined by a ball joint at both
 * COMs with damping c = 0.5 N m s/rad about z, twisted by equal and opposite torques T. The
 * relative rate follows w_rel' = (1/mu)(T - c w_rel), 1/mu = 1/I1 + 1/I2, by implicit Euler:
 * w_rel1 = (w_rel0 + h T / mu) / (1 + h c / mu) (h c / mu = 1.05 at 1 ms); the internal torques
 * keep the angular momentum I1 w1 + I2 w2 at zero. */
static void free_pair(double *worst_rate, double *worst_momentum)
{
    const char *text = "<robot name='pair' xmlns:occ='https://occusim.org/ns/1'>\n"
        LINK("a", "1", "0.01", "0.01", "0.01", "0 0 0") LINK("b", "0.2", "0.0005", "0.0005", "0.0005", "0 0 0")
        "  <joint name='j' type='floating'><parent link='a'/><child link='b'/><occ:spherical/>"
        "<occ:passive axis='z' damping='0.5'/></joint>\n</robot>\n";
    occ_model *m = load("pair.urdf", text);
    occ_data *d = m ? create(m, 1e-3, 0, 1, 0) : NULL;
    occ_signal *Tp = constant(0.02), *Tm = constant(-0.02);
    CHECK(m && d && Tp && Tm);
    *worst_rate = *worst_momentum = INFINITY;
    if (!d || !Tp || !Tm) return;
    occ_load lb = {{0}, {0, 0, Tp}, {0, 0, 0}, 0}, la = {{0}, {0, 0, Tm}, {0, 0, 0}, 0};
    CHECK(occ_data_add_load(d, 1, &lb) == 0 && occ_data_add_load(d, 0, &la) == 0);
    const double I1 = 0.01, I2 = 0.0005, c = 0.5, h = 1e-3, mu = 1 / (1 / I1 + 1 / I2);
    double wr = 0, wa[3], wb[3];
    *worst_rate = *worst_momentum = 0;
    for (int k = 0; k < 100; k++) {
        CHECK(occ_step(m, d) == 0);
        wr = (wr + h * 0.02 / mu) / (1 + h * c / mu);
        angvel(d, 0, wa);
        angvel(d, 1, wb);
        *worst_rate = fmax(*worst_rate, fabs(wb[2] - wa[2] - wr) / wr);
        *worst_momentum = fmax(*worst_momentum, fabs(I1 * wa[2] + I2 * wb[2]) / (I2 * fabs(wb[2])));
    }
    occ_data_free(d);
    occ_model_free(m);
    occ_signal_free(Tp);
    occ_signal_free(Tm);
}

/* Base - light link (0.2 kg, I 1e-4 kg m^2, h c / I = 25 at 1 ms) - heavy head (4 kg) on ball
 * joints with k = 20 N m/rad, c = 2.5 N m s/rad, under gravity, released tilted: the
 * vertebra case. Runs 1 s and records the head joint's flexion every 1 ms. With `driven`
 * the base follows a 10 g half-sine pulse instead. */
static int chain_history(int rows, double h, int driven, double *out, int n_out)
{
    const char *text = "<robot name='chain' xmlns:occ='https://occusim.org/ns/1'>\n"
        LINK("base", "5", "0.1", "0.1", "0.1", "0 0 0") LINK("link", "0.2", "0.0001", "0.0001", "0.0001", "0 0.01 0")
        LINK("head", "4", "0.02", "0.015", "0.02", "0 0.1 0")
        "  <joint name='lower' type='floating'><parent link='base'/><child link='link'/><origin xyz='0 0.1 0'/>"
        "<occ:spherical/><occ:passive axis='x' stiffness='20' damping='2.5'/>"
        "<occ:passive axis='y' stiffness='20' damping='2.5'/><occ:passive axis='z' stiffness='20' damping='2.5'/></joint>\n"
        "  <joint name='upper' type='floating'><parent link='link'/><child link='head'/><origin xyz='0 0.02 0'/>"
        "<occ:spherical/><occ:passive axis='x' stiffness='20' damping='2.5'/>"
        "<occ:passive axis='y' stiffness='20' damping='2.5'/><occ:passive axis='z' stiffness='20' damping='2.5'/></joint>\n"
        "</robot>\n";
    occ_model *m = load("chain.urdf", text);
    occ_data *d = m ? create(m, h, rows, 0, 1) : NULL;
    CHECK(m && d);
    if (!d) return 0;
    occ_signal *pulse = NULL;
    if (driven) {
        char err[256];
        occ_signal_def ax = occ_signal_def_default();
        ax.kind = OCC_SIGNAL_HALF_SINE;
        ax.quantity = OCC_QUANTITY_ACCELERATION;
        ax.amplitude = -98.1;
        ax.start = 0.02;
        ax.duration = 0.1;
        pulse = occ_signal_create(&ax, "pulse", err, sizeof err);
        occ_motion mo = {{pulse, NULL, NULL, NULL, NULL, NULL}, {0, 0, 0}};
        CHECK(pulse && occ_data_drive(d, 0, &mo) == 0);
    } else {
        const double q[3] = {0.1, 0.05, 0.3};
        CHECK(occ_data_set_joint_position(d, 1, q, 3) == 0);
    }
    int every = (int)lround(1e-3 / h), n = 0, ok = 1;
    for (long k = 1; n < n_out && ok; k++) {
        ok = occ_step(m, d) == 0;
        if (k % every == 0) out[n++] = occ_data_joint_q(d, 1)[2];
    }
    CHECK(ok);
    occ_data_free(d);
    occ_model_free(m);
    occ_signal_free(pulse);
    return ok;
}

/* Largest difference between two histories relative to the largest value of the first. */
static double history_difference(const double *a, const double *b, int n)
{
    double peak = 0, diff = 0;
    for (int i = 0; i < n; i++) {
        peak = fmax(peak, fabs(a[i]));
        diff = fmax(diff, fabs(a[i] - b[i]));
    }
    return diff / peak;
}

enum { N_HIST = 1000 };

int main(void)
{
    double e_hinge = single_damper("continuous", 0.5), e_ball = single_damper("ball", 0.5);
    double e_hinge_x = single_damper("continuous", 0.002), e_ball_x = single_damper("ball", 0.002);
    CHECK(e_hinge < 1e-12);
    CHECK(e_ball < 1e-12);
    CHECK(e_hinge_x < 1e-12);
    CHECK(e_ball_x < 1e-12);
    double e_rate, e_mom;
    free_pair(&e_rate, &e_mom);
    CHECK(e_rate < 1e-10);
    CHECK(e_mom < 1e-12);
    printf("implicit Euler recursion, worst relative error: hinge %.1e, ball %.1e; explicit (h c / I = 0.1): "
           "hinge %.1e, ball %.1e; free pair rate %.1e, momentum %.1e\n",
           e_hinge, e_ball, e_hinge_x, e_ball_x, e_rate, e_mom);

    static double tree1[N_HIST], rows1[N_HIST], tree_q[N_HIST], rows_q[N_HIST], tree_e[N_HIST];
    for (int driven = 0; driven < 2; driven++) {
        const char *what = driven ? "driven base, 10 g pulse" : "released under gravity";
        if (!chain_history(0, 1e-3, driven, tree1, N_HIST) || !chain_history(1, 1e-3, driven, rows1, N_HIST) ||
            !chain_history(0, 2.5e-4, driven, tree_q, N_HIST) || !chain_history(1, 2.5e-4, driven, rows_q, N_HIST) ||
            !chain_history(0, 1.25e-4, driven, tree_e, N_HIST))
            return check_report("test_joint_damping");
        double d1 = history_difference(rows1, tree1, N_HIST), dq = history_difference(rows_q, tree_q, N_HIST);
        double c1 = history_difference(tree_e, tree1, N_HIST), cq = history_difference(tree_e, tree_q, N_HIST);
        printf("%s: joint-space vs ODE rows %.2e (1 ms), %.2e (0.25 ms); joint-space vs 0.125 ms "
               "%.2e (1 ms), %.2e (0.25 ms)\n", what, d1, dq, c1, cq);
        /* both are implicit Euler in the damping; the joint-space one linearises the
         * correction of its prediction, an O(h^2) difference per step: 0.04 % measured at 1 ms
         * in the pulse, bound 0.2 %, and a quarter of the step must at least halve it */
        CHECK(d1 < 2e-3);
        CHECK(dq < d1 / 2);
        /* first-order convergence to the 0.125 ms run: 0.5 % at 1 ms measured, bound 2 %; a
         * quarter of the step must at least halve the difference */
        CHECK(c1 < 0.02);
        CHECK(cq < c1 / 2);
    }
    return check_report("test_joint_damping");
}
