/* bench_seat.c - the passive full occupant on the compliant car seat with contact
 * (scenarios/car_seat_vertical_vibration.yaml): microseconds per step and real-time factor of
 * the event, split into the ODE step, collision detection, contact forces and passive joint laws,
 * and the step's convergence (head and pelvis vertical acceleration at 1 ms against 0.5 ms).
 *
 * usage: bench_seat [SECONDS_OF_EVENT] [ode|bullet] [SCENARIO]   (default 5 s, ode, the car seat's
 * vertical vibration; another scenario of the same outputs compares a model or rig variant) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "occusim/occusim.h"
#include "report/rp_run.h"

static const char *scenario_default = OCC_SOURCE_DIR "/scenarios/car_seat_vertical_vibration.yaml";

typedef struct result {
    occ_run_stats st;
    long event_steps;
} result;

static int run_once(const char *scenario, const char *step, const char *duration, const char *backend, const char *dir, result *out)
{
    char err[4096];
    occ_override ov[] = {{"step", step},
                         {"duration", duration},
                         {"output.channels", "[head_cg.acc.y, pelvis.acc.y]"},
                         {"output.rate", "200"}};
    occ_scenario *s = occ_scenario_load_with(scenario, ov, 4, err, sizeof err);
    if (!s) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    s->sim.profile = 1;
    s->seat.contact.backend = strcmp(backend, "bullet") == 0 ? OCC_CONTACT_BULLET : OCC_CONTACT_ODE;
    occ_model *m = occ_scenario_load_model(s, err, sizeof err);
    int rc = m ? occ_run_with_model(s, m, dir, NULL, NULL, &out->st, err, sizeof err) : 2;
    if (rc) fprintf(stderr, "%s\n", err);
    out->event_steps = out->st.event_steps;
    occ_model_free(m);
    occ_scenario_free(s);
    return rc;
}

/* RMS of (a - b) over RMS of b, for a channel of two runs sampled at the same times. */
static double rel_rms_diff(const char *dir_a, const char *dir_b, const char *channel)
{
    rp_run a, b;
    char err[1024];
    if (rp_run_open(dir_a, &a, err, sizeof err) || rp_run_open(dir_b, &b, err, sizeof err)) return NAN;
    int ca = rp_run_column(&a, channel, err, sizeof err), cb = rp_run_column(&b, channel, err, sizeof err);
    double num = 0, den = 0;
    int n = a.n < b.n ? a.n : b.n;
    for (int i = 0; i < n; i++) {
        double x = a.table->cols[ca][i], y = b.table->cols[cb][i];
        num += (x - y) * (x - y);
        den += y * y;
    }
    rp_run_close(&a);
    rp_run_close(&b);
    return sqrt(num / den);
}

static void print_split(const char *label, const result *r, double h)
{
    const occ_run_stats *st = &r->st;
    long steps = st->settle_steps + st->event_steps;
    double us = 1e6 * st->step_seconds / (double)steps;
    const occ_step_profile *p = &st->profile;
    printf("%-22s %8.1f us/step  %6.1fx real time (steps only)\n", label, us, h / (us * 1e-6));
    printf("  split per step [us]: ODE %.1f, joint damping %.1f, collision %.1f, contact forces %.1f, "
           "other producers %.1f, passive laws %.1f, drivers %.1f, outputs %.1f, controllers %.1f\n",
           1e6 * p->ode / steps, 1e6 * p->damping / steps, 1e6 * st->contact_collision / steps, 1e6 * st->contact_forces / steps,
           1e6 * (p->producers - st->contact_collision - st->contact_forces) / steps, 1e6 * p->passive / steps,
           1e6 * p->drivers / steps, 1e6 * p->outputs / steps, 1e6 * st->controller_seconds / steps);
}

int main(int argc, char **argv)
{
    const char *seconds = argc > 1 ? argv[1] : "5";
    const char *backend = argc > 2 ? argv[2] : "ode";
    const char *scenario = argc > 3 ? argv[3] : scenario_default;
    result r1, r05;
    printf("bench_seat: %s, %s s of event after settling, contact back end %s\n", scenario, seconds, backend);
    if (run_once(scenario, "1 ms", seconds, backend, "build_bench_seat_1ms", &r1)) return 1;
    print_split("step 1 ms", &r1, 1e-3);
    if (run_once(scenario, "0.5 ms", seconds, backend, "build_bench_seat_05ms", &r05)) return 1;
    print_split("step 0.5 ms", &r05, 0.5e-3);
    printf("settling: %ld steps at 1 ms, %ld at 0.5 ms\n", r1.st.settle_steps, r05.st.settle_steps);
    printf("convergence (RMS difference / RMS, 1 ms vs 0.5 ms): head_cg.acc.y %.3f %%, pelvis.acc.y %.3f %%\n",
           100 * rel_rms_diff("build_bench_seat_1ms", "build_bench_seat_05ms", "head_cg.acc.y"),
           100 * rel_rms_diff("build_bench_seat_1ms", "build_bench_seat_05ms", "pelvis.acc.y"));
    return 0;
}
