/* test_cli_falling_head.c - `occusim falling-head` through the binary:
 *  1. a synthetic run: a head pendulum (neck_m50's head) on a linear torsional spring k at a
 *     fixed joint in supine gravity, released from rest at phi = 0 at 1 ms (the default
 *     release); S must be k within 1 %, and the peaks, fall, rotation and first
 *     stop must equal their closed forms evaluated on the sampled state. The same run with
 *     the joint from the COM offset, time in ms and the angle in deg gives the same figures;
 *     without head.angvel.z there is no first stop;
 *  2. scenarios/falling_heads_supine_reflex.yaml run by `occusim run`: the command's figures
 *     against docs/results.md's supine reflex row, within the row's printed precision;
 *  3. bad input: a missing column, a unit of another quantity, a missing run folder, bad
 *     options: exit status 2 and a message naming the file, column or option. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "fixture.h"

#define PI 3.14159265358979323846
#define N 401      /* 0 .. 400 ms at 1 kHz */
#define H 1e-3
#define SUB 100    /* RK4 steps of 10 us per sample */
#define I_REL 1    /* the release sample: t = 1 ms */

static char out[65536];

static int run(const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s %s", OCC_BINARY, args);
    return fixture_run(cmd, out, sizeof out);
}

/* The number after "KEY": in a JSON object (NAN for null or a missing key). */
static double json_value(const char *json, const char *key)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(json, pat);
    if (!p || strncmp(p + strlen(pat), "null", 4) == 0) return NAN;
    return strtod(p + strlen(pat), NULL);
}

static char *tmp_path(const char *name)
{
    static char paths[4][256];
    static int next = 0;
    char *p = paths[next++ % 4];
    snprintf(p, 256, "/tmp/occ_test_%ld_%s", (long)getpid(), name);
    return p;
}

/* ------------------------------------------------------------------ 1. the pendulum */

/* The head: mass, inertia about its COM, COM offset c from the joint (head frame), the joint J
 * (world, fixed), gravity g (supine), spring k (restoring: the joint moment is -k phi). */
static const double M = 4.3, I_C = 0.022605, C[2] = {0.0173, 0.063}, J[2] = {0.05, 0.30};
static const double G[2] = {-9.81, 0}, K = 20.0;

/* COM - joint in world axes at angle phi. */
static void lever(double phi, double r[2])
{
    r[0] = cos(phi) * C[0] - sin(phi) * C[1];
    r[1] = sin(phi) * C[0] + cos(phi) * C[1];
}

/* The equation of motion about the joint: (I + m |c|^2) phi'' = -k phi + (r x m g)_z. */
static double pend_acc(double phi)
{
    double r[2];
    lever(phi, r);
    return (-K * phi + M * (r[0] * G[1] - r[1] * G[0])) / (I_C + M * (C[0] * C[0] + C[1] * C[1]));
}

typedef struct pend_record {
    double t[N], phi[N], w[N];
} pend_record;

/* Released from rest at phi = 0 at t = 1 ms and integrated by RK4 (10 us; the error is below
 * 1e-12 rad, far under the analysis's finite-difference error). Before the release the record
 * is the motion mirrored in time, phi(t_r - s) = phi(t_r + s) (a pendulum at rest at t_r has
 * come from where it goes): the differences at the release sample then see a smooth motion.
 * A head held still up to the sample would show them half the initial acceleration (a kink),
 * which the scenarios avoid differently: ODE's semi-implicit Euler moves the head by a h^2 in
 * its first free step, so their second difference at the release is exact. */
static void pendulum(pend_record *p)
{
    double q = 0, w = 0, hs = H / SUB;
    for (int i = I_REL; i < N; i++) {
        p->phi[i] = q;
        p->w[i] = w;
        for (int s = 0; s < SUB; s++) {
            double k1q = w, k1w = pend_acc(q);
            double k2q = w + 0.5 * hs * k1w, k2w = pend_acc(q + 0.5 * hs * k1q);
            double k3q = w + 0.5 * hs * k2w, k3w = pend_acc(q + 0.5 * hs * k2q);
            double k4q = w + hs * k3w, k4w = pend_acc(q + hs * k3q);
            q += hs / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
            w += hs / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
        }
    }
    for (int i = 0; i < I_REL; i++) {
        p->phi[i] = p->phi[2 * I_REL - i];
        p->w[i] = -p->w[2 * I_REL - i];
    }
    for (int i = 0; i < N; i++) p->t[i] = i * H;
}

/* Writes the record as a channels.csv: with the joint channels and the angular velocity in SI
 * units, or (alt) time in ms, the angle in deg, no joint channels and (no_w) no angvel. */
static const char *write_record(const char *name, const pend_record *p, int alt, int no_w)
{
    const char *path = tmp_path(name);
    FILE *f = fopen(path, "w");
    if (!f) return NULL;
    if (alt) fprintf(f, "time,head_cg.pos.x,head_cg.pos.y,head.rot.z%s\nms,m,m,deg%s\n", no_w ? "" : ",head.angvel.z",
                     no_w ? "" : ",rad/s");
    else fprintf(f, "time,head.pos.x,head.pos.y,head.rot.z,head_cg.pos.x,head_cg.pos.y,head.angvel.z\ns,m,m,rad,m,m,rad/s\n");
    for (int i = 0; i < N; i++) {
        double r[2];
        lever(p->phi[i], r);
        if (alt) {
            fprintf(f, "%.17g,%.17g,%.17g,%.17g", 1e3 * p->t[i], J[0] + r[0], J[1] + r[1], p->phi[i] * 180 / PI);
            if (!no_w) fprintf(f, ",%.17g", p->w[i]);
            fputc('\n', f);
        } else {
            fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p->t[i], J[0], J[1], p->phi[i], J[0] + r[0],
                    J[1] + r[1], p->w[i]);
        }
    }
    fclose(f);
    return path;
}

/* The metrics' closed forms on the sampled state, from the release on: phi'' from the
 * equation of motion, the COM acceleration alpha x r - w^2 r, the fall along g, phi itself,
 * and the first sample whose angular velocity is negative (the head first swings into
 * extension, w > 0). */
typedef struct pend_expect {
    double lin, t_lin, rot, t_rot, fall, t_fall, dphi, t_dphi, stop, t_stop;
} pend_expect;

static pend_expect expected(const pend_record *p)
{
    pend_expect e = {-1, 0, 0, 0, -1, 0, 0, 0, NAN, NAN};
    double r0[2];
    lever(p->phi[I_REL], r0);
    for (int i = I_REL; i < N; i++) {
        double r[2], al = pend_acc(p->phi[i]), w2 = p->w[i] * p->w[i], tr = p->t[i] - p->t[I_REL];
        lever(p->phi[i], r);
        double a = hypot(-al * r[1] - w2 * r[0], al * r[0] - w2 * r[1]);
        double fall = -(r[0] - r0[0]); /* g along -x */
        if (a > e.lin) e.lin = a, e.t_lin = tr;
        if (fabs(al) > fabs(e.rot)) e.rot = al, e.t_rot = tr;
        if (fall > e.fall) e.fall = fall, e.t_fall = tr;
        if (fabs(p->phi[i]) > fabs(e.dphi)) e.dphi = p->phi[i], e.t_dphi = tr;
        if (isnan(e.stop) && p->w[i] < 0) e.stop = p->phi[i], e.t_stop = tr;
    }
    return e;
}

/* Every figure of one JSON answer against the closed forms. */
static void check_pendulum_json(const char *json, const pend_expect *e)
{
    /* S: the joint moment is exactly -k phi; the differences' O((w h)^2) error gives S within
       about 1e-4 of k (w ~ 21 rad/s, h 1 ms). Tolerance 1 %, and 1e-3 to see a drift. */
    CHECK_REL(json_value(json, "S"), K, 0.01);
    CHECK_REL(json_value(json, "S"), K, 1e-3);
    CHECK(json_value(json, "S_r2") > 0.9999);
    CHECK(json_value(json, "n_fit") == 151);
    CHECK_REL(json_value(json, "S_delta"), K, 0.01);
    /* peaks: the differences err by (w h)^2 / 12 ~ 4e-5 of the value (w ~ 21 rad/s, h 1 ms);
       tolerance 1e-3. Times: the peaks sit at the turn of the swing where neighbouring samples
       differ by about (w h)^2 / 2 ~ 2e-4, so the difference error could move an argmax by one
       sample: tolerance 1 ms (+ rounding) */
    CHECK_REL(json_value(json, "peak_lin_acc"), e->lin, 1e-3);
    CHECK_NEAR(json_value(json, "t_peak_lin_acc_ms"), 1e3 * e->t_lin, 1.0 + 1e-6);
    CHECK_REL(json_value(json, "peak_rot_acc"), e->rot, 1e-3);
    CHECK_NEAR(json_value(json, "t_peak_rot_acc_ms"), 1e3 * e->t_rot, 1.0 + 1e-6);
    /* fall and rotation are read off the positions, no differences: to the JSON's 10 digits */
    CHECK_REL(json_value(json, "max_fall_mm"), 1e3 * e->fall, 1e-8);
    CHECK_NEAR(json_value(json, "t_max_fall_ms"), 1e3 * e->t_fall, 1e-6);
    CHECK_REL(json_value(json, "max_rotation_deg"), e->dphi * 180 / PI, 1e-8);
    CHECK_NEAR(json_value(json, "t_max_rotation_ms"), 1e3 * e->t_dphi, 1e-6);
    CHECK_NEAR(json_value(json, "release_angle_deg"), 0, 1e-12);
    CHECK_NEAR(json_value(json, "record_end_ms"), 399, 1e-6);
}

static void test_pendulum(void)
{
    static pend_record p;
    pendulum(&p);
    pend_expect e = expected(&p);
    /* the closed forms themselves: supine, the head falls into extension and turns back
       within the record (its first stop is the end of the first swing, ~145 ms) */
    CHECK(e.dphi > 0.2 && e.fall > 0.01);
    CHECK(e.t_stop > 0.12 && e.t_stop < 0.17);
    char args[1024];
    const char *si = write_record("fh_pend.csv", &p, 0, 0);
    snprintf(args, sizeof args, "falling-head %s --posture supine --json", si);
    CHECK(run(args) == 0);
    check_pendulum_json(out, &e);
    CHECK_CONTAINS(out, "\"joint\": {\"x\": \"head.pos.x\", \"y\": \"head.pos.y\"}");
    CHECK_REL(json_value(out, "first_stop_deg"), e.stop * 180 / PI, 1e-8);
    CHECK_NEAR(json_value(out, "t_first_stop_ms"), 1e3 * e.t_stop, 1e-6);
    double S_joint = json_value(out, "S");

    /* the joint from the COM offset (J = COM - R(phi) c, exact here), ms and deg: the same
       figures; S to 1e-6 (the unit conversions round at 1e-16, amplified by 1/h^2) */
    const char *alt = write_record("fh_pend_alt.csv", &p, 1, 0);
    snprintf(args, sizeof args, "falling-head %s --posture supine --json", alt);
    CHECK(run(args) == 0);
    check_pendulum_json(out, &e);
    CHECK_CONTAINS(out, "\"joint\": {\"com_offset_m\": [0.0173, 0.063]}");
    CHECK_REL(json_value(out, "S"), S_joint, 1e-6);
    CHECK_NEAR(json_value(out, "t_first_stop_ms"), 1e3 * e.t_stop, 1e-6);

    /* prone instead of supine: the weight's moment about the joint changes sign in M_net,
       M_prone - M_supine = m (g_sup - g_prone)_x r_y with r = J - COM = -R(phi) c, so S
       changes by minus the least-squares slope of that over the 151 fitted samples (to the
       JSON's 10 digits) */
    snprintf(args, sizeof args, "falling-head %s --posture prone --json", si);
    CHECK(run(args) == 0);
    double sp = 0, sd = 0, spp = 0, spd = 0;
    for (int i = I_REL; i <= I_REL + 150; i++) {
        double r[2];
        lever(p.phi[i], r);
        double dM = M * (G[0] - (-G[0])) * -r[1];
        sp += p.phi[i], sd += dM, spp += p.phi[i] * p.phi[i], spd += p.phi[i] * dM;
    }
    double dS = -(spd - sp * sd / 151) / (spp - sp * sp / 151);
    CHECK(fabs(dS) > 0.01 * K); /* a change the check can see */
    CHECK_NEAR(json_value(out, "S") - S_joint, dS, 1e-6);

    /* without head.angvel.z: no first stop, the rest unchanged; the text says so */
    const char *no_w = write_record("fh_pend_now.csv", &p, 1, 1);
    snprintf(args, sizeof args, "falling-head %s --posture supine --json", no_w);
    CHECK(run(args) == 0);
    CHECK_CONTAINS(out, "\"first_stop_deg\": null, \"t_first_stop_ms\": null");
    CHECK_REL(json_value(out, "S"), S_joint, 1e-6);
    snprintf(args, sizeof args, "falling-head %s --posture supine", no_w);
    CHECK(run(args) == 0);
    CHECK_CONTAINS(out, "n/a  (no channel head.angvel.z)");
    remove(si);
    remove(alt);
    remove(no_w);
}

/* ------------------------------------------------------------------ 2. the supine reflex run */

/* |value - printed| within half a unit of the printed row's last digit */
static void check_printed(const char *json, const char *key, double printed, double unit)
{
    double v = json_value(json, key);
    CHECK_NEAR(v, printed, 0.5 * unit + 1e-9);
    if (!(fabs(v - printed) <= 0.5 * unit + 1e-9)) fprintf(stderr, "  %s: %.10g, docs %g\n", key, v, printed);
}

static void test_supine_reflex(void)
{
    char *dir = tmp_path("fh_supine_reflex"), args[1024];
    snprintf(args, sizeof args, "run scenarios/falling_heads_supine_reflex.yaml -o %s", dir);
    CHECK(run(args) == 0);
    snprintf(args, sizeof args, "falling-head %s --posture supine --json", dir);
    CHECK(run(args) == 0);
    /* docs/results.md, Falling heads, Supine, reflex (measured 2026-12-13, settled to rest):
       | reflex | 12.3 (162) | -263 (145) | 52.4 (171) | +24.4 (156) | +24.4 (157) | 20.2 (0.85) | 24.1 | */
    check_printed(out, "peak_lin_acc", 12.3, 0.1);
    check_printed(out, "t_peak_lin_acc_ms", 162, 1);
    check_printed(out, "peak_rot_acc", -263, 1);
    check_printed(out, "t_peak_rot_acc_ms", 145, 1);
    check_printed(out, "max_fall_mm", 52.4, 0.1);
    check_printed(out, "t_max_fall_ms", 171, 1);
    check_printed(out, "max_rotation_deg", 24.4, 0.1);
    check_printed(out, "t_max_rotation_ms", 156, 1);
    check_printed(out, "first_stop_deg", 24.4, 0.1);
    check_printed(out, "t_first_stop_ms", 157, 1);
    check_printed(out, "S", 20.2, 0.1);
    check_printed(out, "S_r2", 0.85, 0.01);
    check_printed(out, "S_delta", 24.1, 0.1);
    /* docs: "at release the head is already at +15.8 deg (extension) supine" */
    check_printed(out, "release_angle_deg", 15.8, 0.1);
    /* the text form of the same */
    snprintf(args, sizeof args, "falling-head %s --posture supine", dir);
    CHECK(run(args) == 0);
    CHECK_CONTAINS(out, "supine gravity (-9.81, 0) m/s^2, release at 1 ms");
    CHECK_CONTAINS(out, "joint: head.pos.x, head.pos.y");
    CHECK_CONTAINS(out, "first stop [deg]");
    CHECK_CONTAINS(out, "stiffness S [N m/rad]");
    snprintf(args, sizeof args, "rm -rf %s", dir);
    CHECK(system(args) == 0);
}

/* ------------------------------------------------------------------ 3. bad input */

/* `falling-head FILE OPTIONS` (FILE may be empty) exits with 2 and a message containing msg. */
static void expect_bad(const char *file, const char *options, const char *msg)
{
    char args[1024];
    snprintf(args, sizeof args, "falling-head %s %s", file, options);
    int st = run(args);
    CHECK(st == 2);
    CHECK_CONTAINS(out, msg);
    if (st != 2) fprintf(stderr, "  for %s: status %d: %s\n", args, st, out);
}

static void test_bad_input(void)
{
    char msg[512];
    /* a run without head.rot.z, or without a channel named by an option */
    const char *no_phi = fixture_write("fh_no_phi.csv", "time,head_cg.pos.x,head_cg.pos.y\ns,m,m\n0,0,0\n0.001,0,0\n"
                                                       "0.002,0,0\n0.003,0,0\n0.004,0,0\n");
    snprintf(msg, sizeof msg, "%s:1: no channel 'head.rot.z'", no_phi);
    expect_bad(no_phi, "--posture supine", msg);
    snprintf(msg, sizeof msg, "%s:1: no channel 'skull.pos.x'", no_phi);
    expect_bad(no_phi, "--posture supine --com-x skull.pos.x", msg);
    /* a position in rad */
    const char *bad_unit = fixture_write("fh_bad_unit.csv", "time,head_cg.pos.x,head_cg.pos.y,head.rot.z\ns,rad,m,rad\n"
                                                           "0,0,0,0\n0.001,0,0,0\n0.002,0,0,0\n0.003,0,0,0\n");
    snprintf(msg, sizeof msg, "%s:1: channel 'head_cg.pos.x' is in 'rad' (expected m)", bad_unit);
    expect_bad(bad_unit, "--posture supine", msg);
    /* the analysis's own refusals, with the file: a head that does not rotate */
    const char *still = fixture_write("fh_still.csv", "time,head_cg.pos.x,head_cg.pos.y,head.rot.z\ns,m,m,rad\n"
                                                     "0,0,0,0\n0.001,0,0,0\n0.002,0,0,0\n0.003,0,0,0\n");
    snprintf(msg, sizeof msg, "%s: falling head: phi does not change", still);
    expect_bad(still, "--posture supine", msg);
    /* a missing run folder */
    expect_bad("/nonexistent/fh_run", "--posture supine", "/nonexistent/fh_run");
    /* options, on a readable file */
    static const char *const bad_options[][2] = {
        {"--posture supine --frobnicate", "unknown option '--frobnicate'"},
        {"", "--posture supine|prone|sitting is needed"},
        {"--posture upside-down", "unknown posture 'upside-down'"},
        {"--posture supine --release soon", "--release needs a number, got 'soon'"},
        {"--posture supine --release 5", "t_release 5 is outside the record"},
        {"--posture supine --mass -1", "mass must be > 0"},
        {"--posture supine --com-offset 0.02", "--com-offset needs X,Y in m, got '0.02'"},
        {"--posture supine --mass", "--mass needs a value"},
        {"--posture supine --com-offset 0,0.06 --joint-x head.pos.x", "give one"},
    };
    for (size_t i = 0; i < sizeof bad_options / sizeof bad_options[0]; i++)
        expect_bad(still, bad_options[i][0], bad_options[i][1]);
    expect_bad("", "--posture supine", "a run folder is needed");
    remove(no_phi);
    remove(bad_unit);
    remove(still);
    CHECK(run("falling-head --help") == 0);
    CHECK_CONTAINS(out, "usage: occusim falling-head RUN_DIR");
    CHECK(run("--help") == 0);
    CHECK_CONTAINS(out, "falling-head RUN_DIR");
}

int main(void)
{
    test_pendulum();
    test_supine_reflex();
    test_bad_input();
    return check_report("test_cli_falling_head");
}
