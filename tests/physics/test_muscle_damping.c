/* test_muscle_damping.c - the rigid-tendon muscles' velocity terms made implicit in the
 * joint-space damping solve (src/physics/muscle_damping.c) remove the period-two limit cycle
 * of the active neck (docs/controllers.md 6.3), and the step still converges.
 *
 * posture_sitting_happee (72 active muscles, Happee VCR + CCR, 13 ms CCR delay) runs 1 s at
 * 1 ms. The period-two component of C1's lateral angular velocity is measured over the last
 * 0.5 s as the mean of |w[k] - 2 w[k-1] + w[k-2]| / 4, which is the amplitude of an
 * alternating signal and nearly 0 for smooth motion (a 10 Hz wave of 0.1 rad/s gives 1e-3).
 * With the muscles' velocity terms explicit (joint_damping method ode_rows) it was 1.59 rad/s;
 * the bound for the implicit terms is 0.01 rad/s. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "occusim/occusim.h"
#include "report/rp_run.h"

/* Period-two amplitude of `channel` over the second half of a run, and its r.m.s. */
static double period_two(const char *dir, const char *channel, double *rms)
{
    rp_run run;
    char err[1024];
    *rms = NAN;
    if (rp_run_open(dir, &run, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return NAN;
    }
    int c = rp_run_column(&run, channel, err, sizeof err);
    double sum = 0, sq = 0;
    int n = run.table->n_rows, k0 = n / 2, count = 0;
    for (int k = k0 + 2; c >= 0 && k < n; k++, count++) {
        const double *w = run.table->cols[c];
        sum += fabs(w[k] - 2 * w[k - 1] + w[k - 2]) / 4;
        sq += w[k] * w[k];
    }
    rp_run_close(&run);
    *rms = count ? sqrt(sq / count) : NAN;
    return count ? sum / count : NAN;
}

static double run_posture(const char *method, const char *step, const char *dir, double *rms)
{
    char err[4096], rate[32];
    snprintf(rate, sizeof rate, "%s", step[0] == '1' ? "1000" : "4000");
    occ_override ov[] = {{"duration", "1"},
                         {"step", step},
                         {"joint_damping", method},
                         {"output.rate", rate},
                         {"output.channels", "['C1.angvel.x', 'head.rot.z']"}};
    occ_scenario *s = occ_scenario_load_with("scenarios/posture_sitting_happee.yaml", ov, 5, err, sizeof err);
    int status = s ? occ_run_scenario(s, dir, NULL, NULL, NULL, err, sizeof err) : 2;
    occ_scenario_free(s);
    CHECK(status == 0);
    if (status) {
        fprintf(stderr, "%s\n", err);
        return NAN;
    }
    return period_two(dir, "C1.angvel.x", rms);
}

int main(void)
{
    double rms_implicit, rms_explicit, rms_fine;
    double implicit = run_posture("{method: joint_space}", "1 ms", "build_test_muscle_damping_implicit", &rms_implicit);
    double explicit_ = run_posture("{method: ode_rows}", "1 ms", "build_test_muscle_damping_rows", &rms_explicit);
    double fine = run_posture("{method: joint_space}", "0.25 ms", "build_test_muscle_damping_fine", &rms_fine);
    printf("C1 lateral angular velocity, period-two amplitude / r.m.s. (rad/s): implicit 1 ms %.2e / %.2e, "
           "explicit 1 ms %.2e / %.2e, implicit 0.25 ms %.2e / %.2e\n",
           implicit, rms_implicit, explicit_, rms_explicit, fine, rms_fine);
    CHECK(implicit < 0.01);
    /* the explicit terms still cycle (0.35 rad/s; 1.6 before the controllers' hold lead shortened
     * the loop delay by half a step): the mechanism is still there, and this test can fail */
    CHECK(explicit_ > 0.1);
    /* the motion left is smooth and matches the quarter step's r.m.s. within a factor 2 (a
     * few mrad/s of slow sway either way) */
    CHECK(rms_implicit < 2 * rms_fine + 1e-3);
    return check_report("test_muscle_damping");
}
