/* test_seat_balance.c - on every rig, after settling, the contact and belt forces on the occupant
 * balance its weight (issue 3 item 7).
 *
 * Each scenario below is run to the end of its settling (the event shortened to one step) and
 * the t = 0 sample is read: the contact forces on the occupant (side a of every pair) plus the
 * belt forces on it (minus the forces on the belt ends anchored on the rig: a belt is massless)
 * must equal -m g within 0.5 % of m |g|. Tolerance: the occupant is at rest to the settling
 * tolerance (5 mm/s), so the inertial forces left are of the order of m * 5 mm/s over the settling
 * time constant, far below 0.5 %. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "occusim/occusim.h"
#include "report/rp_run.h"

/* Every rig: the kneeling ones (motion platform, thorax pusher) with their lumbar and Happee
 * neck controllers active, the muscles' velocity terms implicit (src/physics/muscle_damping.c).
 * The thorax pusher settles to its scenario's own tolerance (5 mm/s, 0.05 rad/s): its hanging
 * feet keep chattering against the shin pads at up to 0.05 rad/s for 20 s (stick and slip of
 * the pads' friction); the looser rest leaves 0.43 % (measured) of the weight unbalanced,
 * inside the 0.5 % bound but with little margin (NOTES.md). */
static const char *own_settle = "scenarios/thorax_push_kneeling_clamped.yaml";
static const char *scenarios[] = {
    "scenarios/car_seat_vertical_vibration.yaml",  /* car seat: compliant cushion, backrest, head restraint */
    "scenarios/sled_pulse_harness_full_body.yaml", /* rigid sled seat with the harness */
    "scenarios/rear_impact_4g3_dv5k8.yaml",        /* rigid rear-impact seat */
    "scenarios/falling_heads_supine_trapdoor.yaml",
    "scenarios/falling_heads_prone_trapdoor.yaml",
    "scenarios/platform_ap_translation_clamped.yaml", /* motion platform: kneeling support, pelvis clamp */
    "scenarios/thorax_push_kneeling_clamped.yaml",    /* thorax pusher: kneeling support, pelvis clamp, rod */
};

/* Sum of the columns whose names match `pattern` in row 0. */
static double column_sum(const rp_run *run, const char *pattern)
{
    int cols[512];
    int n = rp_run_match(run, pattern, cols, 512);
    double sum = 0;
    for (int i = 0; i < n; i++) sum += run->table->cols[cols[i]][0];
    return sum;
}

static void check_scenario(const char *path)
{
    char err[4096];
    occ_scenario *plain = occ_scenario_load(path, err, sizeof err);
    int belts = plain && plain->seat.n_belts > 0;
    occ_scenario_free(plain);
    occ_override ov[] = {{"duration", "1 ms"},
                         {"output.rate", "1000"},
                         {"output.channels", belts ? "['contact.*.force.*', 'belt.*.anchor0.*', 'belt.*.anchor1.*']"
                                                   : "['contact.*.force.*']"},
                         {"settle", "{max: 8 s, min: 0.5 s, speed: 1 mm/s, angular_speed: 0.01, damping: 1}"}};
    occ_scenario *s = occ_scenario_load_with(path, ov, strcmp(path, own_settle) == 0 ? 3 : 4, err, sizeof err);
    CHECK(s != NULL);
    if (!s) {
        fprintf(stderr, "%s\n", err);
        return;
    }
    occ_model *seated = occ_scenario_load_model(s, err, sizeof err);
    occ_model *occupant = occ_model_load(s->model_path, err, sizeof err);
    char dir[256];
    snprintf(dir, sizeof dir, "build_test_seat_balance_%s", s->name);
    int status = seated && occupant ? occ_run_with_model(s, seated, dir, NULL, NULL, NULL, err, sizeof err) : 2;
    CHECK(status == 0);
    rp_run run;
    if (status == 0 && rp_run_open(dir, &run, err, sizeof err) == 0) {
        double F[3];
        const char *axis = "xyz";
        for (int k = 0; k < 3; k++) {
            char pat[160];
            snprintf(pat, sizeof pat, "contact.*.force.%c", axis[k]);
            F[k] = column_sum(&run, pat);
            /* a belt end on the rig: the belt pulls the occupant by minus that end's force */
            for (int b = 0; b < s->seat.n_belts; b++) {
                const occ_belt_def *bd = &s->seat.belts[b];
                for (int end = 0; end < 2; end++) {
                    const char *body = bd->route[end ? bd->n_route - 1 : 0].body;
                    if (!body[0] || occ_model_body(occupant, body) >= 0) continue;
                    snprintf(pat, sizeof pat, "belt.%s.anchor%d.%c", bd->name, end, axis[k]);
                    F[k] -= column_sum(&run, pat);
                }
            }
        }
        const double *g = s->sim.gravity;
        double m = occupant->total_mass, gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        double r[3] = {F[0] + m * g[0], F[1] + m * g[1], F[2] + m * g[2]};
        double rel = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) / (m * gn);
        printf("%-32s m g %.2f N, support (%.2f, %.2f, %.2f) N, residual %.3f %%\n", s->name, m * gn, F[0], F[1],
               F[2], 100 * rel);
        CHECK(rel < 0.005);
        rp_run_close(&run);
    } else {
        fprintf(stderr, "%s: %s\n", path, err);
    }
    occ_model_free(seated);
    occ_model_free(occupant);
    occ_scenario_free(s);
}

int main(void)
{
    for (size_t i = 0; i < sizeof scenarios / sizeof scenarios[0]; i++) check_scenario(scenarios[i]);
    return check_report("test_seat_balance");
}
