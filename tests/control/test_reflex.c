/* test_reflex.c - per-muscle controllers on a one-muscle fixture whose length is prescribed:
 * a slider body, driven along x, pulls a rigid-tendon muscle (l_opt 80 mm, l_s 20 mm, no
 * pennation, so l_CE = L_MT - l_s exactly).
 *  - Wochner stretch reflex: the strain crosses the threshold at a time known in closed form;
 *    the excitation switches to 1 exactly tau = 25 ms (25 steps) after the first sample above
 *    it, stays on while the strain is positive although below the threshold, and switches
 *    off tau after the strain is no longer positive.
 *  - lambda controller: at rest u = kp / l_opt (l_CE - lambda), to 1e-12.
 *  - Putra MLF: u = KP dL + KD dL/dt delayed 53.21 ms (a fractional delay, linear
 *    interpolation), to 1e-12, with the published gains converted (0.45 %/mm = 4.5 1/m).
 *  - the combination of two controllers adds, then clamps to [a_min, 1]. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "occusim/control.h"
#include "occusim/occusim.h"

static const char *URDF =
    "<?xml version=\"1.0\"?>\n"
    "<robot name=\"one_muscle\" xmlns:occ=\"https://occusim.org/ns/1\">\n"
    "  <link name=\"base\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n"
    "  <link name=\"slider\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n"
    "  <joint name=\"slide\" type=\"prismatic\"><parent link=\"base\"/><child link=\"slider\"/>\n"
    "    <axis xyz=\"1 0 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
    "  <occ:muscle name=\"m\" max_isometric_force=\"100\" optimal_fiber_length=\"0.08\" tendon_slack_length=\"0.02\" pennation_angle=\"0\" tendon=\"rigid\">\n"
    "    <occ:via link=\"base\" xyz=\"0 0 0\"/>\n"
    "    <occ:via link=\"slider\" xyz=\"0.1 0 0\"/>\n"
    "  </occ:muscle>\n"
    "</robot>\n";

static char err[1024];
static const double H = 1e-3;

typedef struct fixture {
    occ_model *m;
    occ_data *d;
    occ_signal *x;
} fixture;

/* The one-muscle model, its data, and the slider driven along x by the signal sd. */
static fixture make(const occ_signal_def *sd)
{
    fixture f = {0};
    f.m = occ_model_load(fixture_write("one_muscle.urdf", URDF), err, sizeof err);
    CHECK(f.m != NULL);
    if (!f.m) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    occ_sim_def def = occ_sim_def_default();
    def.step = H;
    def.gravity[1] = 0;
    f.d = occ_data_create(f.m, &def, err, sizeof err);
    CHECK(f.d != NULL);
    f.x = occ_signal_create(sd, "test", err, sizeof err);
    CHECK(f.x != NULL);
    occ_motion mo;
    memset(&mo, 0, sizeof mo);
    mo.dof[0] = f.x;
    CHECK(occ_data_drive(f.d, occ_model_body(f.m, "slider"), &mo) == 0);
    return f;
}

static void release(fixture *f)
{
    occ_data_free(f->d);
    occ_signal_free(f->x);
    occ_model_free(f->m);
}

static occ_signal_def ramp(double amplitude, double start, double duration)
{
    occ_signal_def s = occ_signal_def_default();
    s.kind = OCC_SIGNAL_RAMP;
    s.amplitude = amplitude;
    s.start = start;
    s.duration = duration;
    return s;
}

/* Stretch 11 mm over 100 ms from t = 50 ms: strain = x / 80 mm passes 5 % at
 * t_c = 50 ms + 4 mm / (0.11 m/s) = 86.36 ms; the first sample above it is k = 87, and the
 * reflex must switch on at k = 87 + 25 = 112. Then the slider returns (a second ramp of
 * -13 mm over 100 ms from 300 ms): the strain falls below 5 % (k > 0 still on: latched) and
 * reaches 0 at t = 300 + 100 * 11/13 = 384.6 ms: first sample at or below 0 is k = 385, off
 * at k = 410. */
static void test_reflex_timing(void)
{
    fixture f;
    /* ramp up, hold, ramp down, as a CSV history sampled every millisecond: the spline
     * through the samples reproduces them exactly at the samples, which are the step times */
    char csv[200000];
    size_t k = 0;
    k += (size_t)snprintf(csv + k, sizeof csv - k, "t,x\n");
    for (int i = 0; i <= 600; i++) {
        double t = i * 1e-3, x;
        if (t <= 0.05) x = 0;
        else if (t <= 0.15) x = 0.011 * (t - 0.05) / 0.1;
        else if (t <= 0.3) x = 0.011;
        else if (t <= 0.4) x = 0.011 - 0.013 * (t - 0.3) / 0.1;
        else x = -0.002;
        k += (size_t)snprintf(csv + k, sizeof csv - k, "%.17g,%.17g\n", t, x);
    }
    occ_signal_def cs = occ_signal_def_default();
    cs.kind = OCC_SIGNAL_CSV;
    cs.csv_path = fixture_write("ramp.csv", csv);
    cs.column = "x";
    f = make(&cs);
    occ_controller_def cd = occ_controller_def_default(OCC_CTRL_REFLEX);
    cd.hold_lead = 0; /* the delay as given: whole steps (the lead: tests/control/test_head.c) */
    occ_controller_set *s = occ_controller_set_create(f.m, f.d, &cd, 1, H, err, sizeof err);
    CHECK(s != NULL);
    if (!s) {
        fprintf(stderr, "%s\n", err);
        release(&f);
        return;
    }
    int first_above = -1, first_nonpos = -1, on_at = -1, off_at = -1, latched_below = 0;
    double prev_u = 0;
    for (int i = 0; i <= 500; i++) {
        double l = occ_data_muscle(f.d, 0)->fiber_length, e = (l - 0.08) / 0.08;
        if (first_above < 0 && e > 0.05) first_above = i;
        if (first_above >= 0 && first_nonpos < 0 && e <= 0) first_nonpos = i;
        CHECK(occ_controller_step(s, f.m, f.d) == 0);
        double u = occ_data_muscle(f.d, 0)->excitation;
        if (u == 1.0 && prev_u < 1.0 && on_at < 0) on_at = i;
        if (u < 1.0 && prev_u == 1.0 && off_at < 0) off_at = i;
        if (u == 1.0 && e < 0.05 && e > 0 && i > 200) latched_below = 1;
        prev_u = u;
        CHECK(occ_step(f.m, f.d) == 0);
    }
    /* closed-form crossing: the first millisecond sample after 86.36 ms */
    CHECK(first_above == 87);
    CHECK(first_nonpos == 385);
    CHECK(on_at == first_above + 25);
    CHECK(off_at == first_nonpos + 25);
    CHECK(latched_below);
    CHECK(occ_controller_set_n_channels(s) == 2);
    CHECK_CONTAINS(occ_controller_set_channel_name(s, 0), "ctrl.reflex.max_strain");
    occ_controller_set_free(s);
    release(&f);
}

/* Lambda at rest: the slider held 3 mm out; lambda = 0.99 l_ref (the reference at
 * creation): u = kp / l_opt (l_CE - lambda) = 2 / 0.08 (0.083 - 0.0792) = 0.095. */
static void test_lambda_steady(void)
{
    occ_signal_def sd = ramp(0.003, 0.0, 1e-3);
    sd.kind = OCC_SIGNAL_STEP;
    fixture f = make(&sd);
    occ_controller_def cd = occ_controller_def_default(OCC_CTRL_LAMBDA);
    cd.lambda.lambda_scale = 0.99;
    cd.lambda.reference_at_creation = 1;
    occ_controller_set *s = occ_controller_set_create(f.m, f.d, &cd, 1, H, err, sizeof err);
    CHECK(s != NULL);
    for (int i = 0; i < 100; i++) {
        CHECK(occ_controller_step(s, f.m, f.d) == 0);
        CHECK(occ_step(f.m, f.d) == 0);
    }
    CHECK(occ_controller_step(s, f.m, f.d) == 0);
    double l = occ_data_muscle(f.d, 0)->fiber_length;
    CHECK_NEAR(l, 0.083, 1e-12);
    CHECK_NEAR(occ_data_muscle(f.d, 0)->excitation, 2.0 / 0.08 * (0.083 - 0.99 * 0.08), 1e-12);
    /* clamp: kp 100 gives 4.75, clamped to 1 */
    occ_controller_set_free(s);
    cd.lambda.kp = 100;
    s = occ_controller_set_create(f.m, f.d, &cd, 1, H, err, sizeof err);
    for (int i = 0; i < 30; i++) CHECK(occ_controller_step(s, f.m, f.d) == 0);
    CHECK(occ_data_muscle(f.d, 0)->excitation == 1.0);
    occ_controller_set_free(s);
    release(&f);
}

/* Putra MLF on a ramp of 20 mm/s from t = 10 ms: u(t) = KP dL(t - tau) + KD v(t - tau) with
 * tau = 53.21 ms = 53 steps + 0.21 (linear interpolation between the two samples). */
static void test_putra_mlf(void)
{
    occ_signal_def sd = ramp(0.004, 0.01, 0.2);
    fixture f = make(&sd);
    occ_controller_def cd = occ_controller_def_default(OCC_CTRL_PUTRA);
    cd.putra.apf = 0;
    CHECK_NEAR(cd.putra.mlf_kp, 4.5, 1e-12);    /* 0.45 %/mm */
    CHECK_NEAR(cd.putra.mlf_kd, 0.0671, 1e-12); /* 6.71 %/(mm/ms) */
    CHECK_NEAR(cd.putra.apf_kp, 0.006, 1e-15);  /* 0.60 %/rad */
    CHECK_NEAR(cd.putra.apf_kd, 4.1262e-3, 1e-15); /* 412.62 %/(rad/ms) */
    occ_controller_set *s = occ_controller_set_create(f.m, f.d, &cd, 1, H, err, sizeof err);
    CHECK(s != NULL);
    if (!s) {
        fprintf(stderr, "%s\n", err);
        release(&f);
        return;
    }
    double worst = 0;
    for (int i = 0; i <= 150; i++) {
        CHECK(occ_controller_step(s, f.m, f.d) == 0);
        double t = i * H;
        /* the delayed input, interpolated linearly between the samples 53 and 54 steps back */
        double x_at[2], v_at[2];
        for (int j = 0; j < 2; j++) {
            double tj = t - (53 + j) * H;
            x_at[j] = tj <= 0.01 ? 0 : 0.02 * (tj - 0.01);
            v_at[j] = tj < 0.01 - 1e-12 ? 0 : 0.02;
        }
        double mu = 0.05321 / H - 53;
        double x = (1 - mu) * x_at[0] + mu * x_at[1], v = (1 - mu) * v_at[0] + mu * v_at[1];
        double expect = fmax(0.01, 4.5 * x + 0.0671 * v); /* a_min 0.01 */
        /* the sampled velocity is the driver's analytic one; at the ramp's corner (t = 10 ms)
         * the sample is the mean velocity of the step, so skip the two samples there */
        double tk = t - 53 * H;
        if (fabs(tk - 0.01) > 1.5e-3 && fabs(tk - H - 0.01) > 1.5e-3)
            worst = fmax(worst, fabs(occ_data_muscle(f.d, 0)->excitation - expect));
        CHECK(occ_step(f.m, f.d) == 0);
    }
    CHECK_NEAR(worst, 0, 1e-12);
    occ_controller_set_free(s);
    release(&f);
}

/* Two lambda controllers of 0.3 each add to 0.6; three of 0.5 clamp to 1. */
static void test_combination(void)
{
    occ_signal_def sd = ramp(0.003, 0.0, 1e-3);
    sd.kind = OCC_SIGNAL_STEP;
    fixture f = make(&sd);
    for (int i = 0; i < 10; i++) CHECK(occ_step(f.m, f.d) == 0);
    occ_controller_def cd[3];
    for (int k = 0; k < 3; k++) {
        cd[k] = occ_controller_def_default(OCC_CTRL_LAMBDA);
        cd[k].lambda.delay = 0;
        cd[k].lambda.reference_at_creation = 1;
        cd[k].lambda.lambda_scale = 0.5; /* lambda = 41.5 mm: kp chosen for u = 0.3 */
        cd[k].lambda.kp = 0.3 * 0.08 / (0.083 - 0.5 * 0.083);
        snprintf(cd[k].name, sizeof cd[k].name, "l%d", k);
    }
    occ_controller_set *s = occ_controller_set_create(f.m, f.d, cd, 2, H, err, sizeof err);
    CHECK(occ_controller_step(s, f.m, f.d) == 0);
    CHECK_NEAR(occ_data_muscle(f.d, 0)->excitation, 0.6, 1e-12);
    CHECK(occ_controller_set_n_channels(s) == 2);
    CHECK_CONTAINS(occ_controller_set_channel_name(s, 1), "ctrl.l1.max_u");
    CHECK_NEAR(occ_controller_set_channel_value(s, 1), 0.3, 1e-12);
    occ_controller_set_free(s);
    for (int k = 0; k < 3; k++) cd[k].lambda.kp *= 5.0 / 3.0;
    s = occ_controller_set_create(f.m, f.d, cd, 3, H, err, sizeof err);
    CHECK(occ_controller_step(s, f.m, f.d) == 0);
    CHECK_NEAR(occ_controller_set_excitation(s, 0), 1.0, 0);
    CHECK(occ_data_muscle(f.d, 0)->excitation == 1.0);
    occ_controller_set_free(s);
    /* errors are values: a bad threshold names the controller */
    occ_controller_def bad = occ_controller_def_default(OCC_CTRL_REFLEX);
    bad.reflex.threshold = -1;
    CHECK(occ_controller_set_create(f.m, f.d, &bad, 1, H, err, sizeof err) == NULL);
    CHECK_CONTAINS(err, "controller 'reflex': reflex: threshold");
    release(&f);
}

int main(void)
{
    test_reflex_timing();
    test_lambda_steady();
    test_putra_mlf();
    test_combination();
    return check_report("test_reflex");
}
