/* test_cli.c - the occusim command through its binary: help, version, info, check, run;
 * one check per class of bad input (message naming file and line, exit status 2); a failed
 * run leaves no output file; two runs give identical bytes. */
#include <dirent.h>
#include <stdlib.h>

#include "check.h"
#include "fixture.h"

static char out[65536];

static int run(const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s %s", OCC_BINARY, args);
    return fixture_run(cmd, out, sizeof out);
}

/* A scenario on the neck model with one line replaced or appended, written to /tmp. */
static const char *scenario(const char *name, const char *extra)
{
    static char text[4096];
    snprintf(text, sizeof text,
             "model: %s/models/neck_m50.urdf\n"
             "duration: 0.01\n"
             "step: 0.5 ms\n"
             "%s"
             "output:\n"
             "  rate: 1000\n"
             "  channels: [head.rot.z]\n",
             OCC_SOURCE_DIR, extra);
    return fixture_write(name, text);
}

static void expect_bad_scenario(const char *name, const char *extra, const char *line, const char *msg)
{
    char file[128];
    snprintf(file, sizeof file, "%s.yaml", name);
    const char *path = scenario(file, extra);
    char args[1024], prefix[512];
    snprintf(args, sizeof args, "check %s", path);
    CHECK(run(args) == 2);
    snprintf(prefix, sizeof prefix, "%s:%s", path, line);
    CHECK_CONTAINS(out, prefix);
    CHECK_CONTAINS(out, msg);
    /* run refuses the same input the same way, with nothing written */
    snprintf(args, sizeof args, "run %s -o /tmp/occ_cli_bad_%s", path, name);
    CHECK(run(args) == 2);
    CHECK_CONTAINS(out, msg);
}

int main(void)
{
    CHECK(run("--help") == 0);
    CHECK_CONTAINS(out, "usage: occusim");
    CHECK(run("--version") == 0);
    CHECK_CONTAINS(out, "occusim 0.");
    CHECK(run("frobnicate") == 2);
    CHECK(run("") == 2);

    CHECK(run("info models/neck_m50.urdf") == 0);
    CHECK_CONTAINS(out, "\ntotal mass 8.3030 kg");
    CHECK_CONTAINS(out, "C0-C1        spherical");
    CHECK(run("check models/neck_m50.urdf") == 0);
    CHECK(run("check scenarios/nbdl_15g_passive.yaml") == 0);

    /* every shipped scenario passes check (model, names, channels, controllers) */
    DIR *sdir = opendir("scenarios");
    int n_scen = 0;
    for (struct dirent *e; sdir && (e = readdir(sdir));) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".yaml") != 0) continue;
        char args[512];
        snprintf(args, sizeof args, "check scenarios/%s", e->d_name);
        int st = run(args);
        CHECK(st == 0);
        if (st != 0) fprintf(stderr, "  for %s: %s\n", e->d_name, out);
        n_scen++;
    }
    if (sdir) closedir(sdir);
    CHECK(n_scen >= 30);

    /* every bad model fixture: exit 2, message "FILE:LINE: ..." */
    DIR *dir = opendir("tests/data/urdf");
    int n_bad = 0;
    for (struct dirent *e; dir && (e = readdir(dir));) {
        if (strncmp(e->d_name, "bad_", 4) != 0) continue;
        char args[512], prefix[512];
        snprintf(args, sizeof args, "check tests/data/urdf/%s", e->d_name);
        int st = run(args);
        CHECK(st == 2);
        snprintf(prefix, sizeof prefix, "occusim: tests/data/urdf/%s:", e->d_name);
        CHECK_CONTAINS(out, prefix);
        if (st != 2) fprintf(stderr, "  for %s: %s\n", e->d_name, out);
        n_bad++;
    }
    if (dir) closedir(dir);
    CHECK(n_bad >= 20);
    CHECK(run("check /nonexistent/model.urdf") == 2);
    CHECK_CONTAINS(out, "/nonexistent/model.urdf");

    /* bad scenarios: one rule each, with the line it is on (the extra text starts at line 4) */
    expect_bad_scenario("unknown_key", "stepp: 1 ms\n", "4:", "unknown key 'stepp'");
    expect_bad_scenario("yaml_syntax", "inputs: [\n", "", "YAML syntax error");
    expect_bad_scenario("bad_number", "settle: fast\n", "4:", "'fast' is not a number");
    expect_bad_scenario("bad_unit", "settle: 3 furlongs\n", "4:", "unknown unit 'furlongs'");
    expect_bad_scenario("bad_damping_method", "joint_damping: {method: rows}\n", "4:",
                        "joint_damping method must be joint_space or ode_rows");
    expect_bad_scenario("bad_damping_limit", "joint_damping: {explicit_limit: -1}\n", "4:",
                        "joint_damping explicit_limit must be >= 0");
    expect_bad_scenario("no_body", "inputs:\n  - motion: T2\n    x: 0.01\n", "5:", "body 'T2' does not exist");
    expect_bad_scenario("no_joint", "posture:\n  C9-C10: [0, 0, 0.1]\n", "5:", "joint 'C9-C10' does not exist");
    expect_bad_scenario("posture_n", "posture:\n  C4-C5: [0, 0.1]\n", "5:", "list of 3");
    expect_bad_scenario("no_csv", "inputs:\n  - motion: T1\n    x: {csv: missing.csv, column: a}\n", "6:",
                        "missing.csv");
    expect_bad_scenario("bad_column",
                        "inputs:\n  - motion: T1\n    x: {csv: " OCC_SOURCE_DIR
                        "/data/nbdl1972_15g_frontal_t1/T1_XDisp_avg.csv, column: nope, time_units: ms}\n",
                        "6:", "nope");
    expect_bad_scenario("bad_signal", "inputs:\n  - motion: T1\n    x: {signal: wobble}\n", "6:", "signal must be one of");
    expect_bad_scenario("bad_gravity", "gravity: sideways\n", "4:", "gravity must be");
    {
        /* a channel that matches nothing, and an output rate that does not divide the step rate */
        const char *path = fixture_write("bad_channel.yaml",
            "model: " OCC_SOURCE_DIR "/models/neck_m50.urdf\nduration: 0.01\noutput:\n  rate: 1000\n"
            "  channels:\n    - head.rot.z\n    - skull.rot.z\n");
        char args[512];
        snprintf(args, sizeof args, "check %s", path);
        CHECK(run(args) == 2);
        CHECK_CONTAINS(out, ":7: channel 'skull.rot.z': matches no channel");
        path = fixture_write("bad_rate.yaml",
            "model: " OCC_SOURCE_DIR "/models/neck_m50.urdf\nduration: 0.01\nstep: 0.3 ms\noutput:\n"
            "  rate: 1000\n  channels: [head.rot.z]\n");
        snprintf(args, sizeof args, "check %s", path);
        CHECK(run(args) == 2);
        CHECK_CONTAINS(out, "must divide the step rate");
    }

    /* a run that diverges fails with status 1, names the body and time, and writes nothing */
    const char *div = scenario("diverge.yaml", "limits: {max_speed: 1e-6}\n");
    system("rm -rf /tmp/occ_cli_div");
    char args[512];
    snprintf(args, sizeof args, "run %s -o /tmp/occ_cli_div", div);
    CHECK(run(args) == 1);
    CHECK_CONTAINS(out, "diverged: body '");
    CHECK_CONTAINS(out, "at t = ");
    CHECK(fixture_read("/tmp/occ_cli_div/channels.csv", NULL) == NULL);

    /* settling: 50 ms with the input held at its t = 0 value, then recording from t = 0; a
     * 10 mm ramp of T1 over 20 ms from t = 0 is at 5 mm at 10 ms and held after 20 ms */
    const char *settle = fixture_write("settle.yaml",
        "model: " OCC_SOURCE_DIR "/models/neck_m50.urdf\nsettle: 50 ms\nduration: 30 ms\nstep: 0.5 ms\n"
        "inputs:\n  - motion: T1\n    x: {signal: ramp, amplitude: 10, units: mm, start: 0, duration: 20 ms}\n"
        "output:\n  rate: 1000\n  channels: [T1.pos.x]\n");
    snprintf(args, sizeof args, "run %s -o /tmp/occ_cli_settle", settle);
    CHECK(run(args) == 0);
    char *csv = fixture_read("/tmp/occ_cli_settle/channels.csv", NULL);
    CHECK_CONTAINS(csv, "time,T1.pos.x\ns,m\n0,0\n0.001,0.0005\n");
    CHECK_CONTAINS(csv, "\n0.01,0.005\n");
    CHECK_CONTAINS(csv, "\n0.03,0.01\n");
    free(csv);

    /* NBDL: the head channels are written; two runs are byte-identical */
    system("rm -rf /tmp/occ_cli_nbdl1 /tmp/occ_cli_nbdl2");
    CHECK(run("run scenarios/nbdl_15g_passive.yaml -o /tmp/occ_cli_nbdl1") == 0);
    CHECK(run("run scenarios/nbdl_15g_passive.yaml -o /tmp/occ_cli_nbdl2") == 0);
    size_t n1 = 0, n2 = 0;
    char *a = fixture_read("/tmp/occ_cli_nbdl1/channels.csv", &n1);
    char *b = fixture_read("/tmp/occ_cli_nbdl2/channels.csv", &n2);
    CHECK(a && b && n1 == n2 && memcmp(a, b, n1) == 0);
    CHECK_CONTAINS(a, "time,head.pos.x,head.pos.y,head.pos.z,head.rot.z,");
    CHECK_CONTAINS(a, "head_cg.acc.x");
    CHECK_CONTAINS(a, "\ns,m,m,m,rad,");
    free(a);
    free(b);
    return check_report("test_cli");
}
