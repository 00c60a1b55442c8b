/* test_hold_lead.c - step convergence of the active neck with and without the controllers'
 * hold lead (occ_controller_def.hold_lead, docs/controllers.md 1).
 *
 * Protocol of bench/bench_active_neck.c, section c: neck_m50, Happee VCR + CCR with its
 * defaults, sitting gravity, T1 driven by an AP multisine (0.2-4 Hz, 5 mm r.m.s., period 5 s),
 * 5 s. The excitation is held over each step, which lags every loop by h / 2; without the lead
 * the loop delay grows with the step and the 4 ms run's peak head pitch is 1.7 % off the
 * 0.25 ms run's. With the default lead of half a step it is within 0.5 %. Bounds: the
 * project's convergence criterion (the peak within 1 % of a finer step) for the lead, and
 * more than 1 % without it, so that the test fails if the lead stops acting; and with the lead
 * the error at most about doubles from 2 to 4 ms (first order: 2.2 x allows for the higher-order
 * terms; 1.6 x measured). */
#include <math.h>
#include <string.h>

#include "check.h"
#include "occusim/control.h"
#include "occusim/occusim.h"

static char err[2048];

/* Peak |head pitch in space| (rad) over 5 s at step h with the given hold lead. */
static double peak_pitch(const occ_model *m, double h, double lead)
{
    occ_sim_def def = occ_sim_def_default();
    def.step = h;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    occ_signal_def sd = occ_signal_def_default();
    sd.kind = OCC_SIGNAL_MULTISINE;
    sd.amplitude = 0.005;
    sd.f_min = 0.2;
    sd.f_max = 4.0;
    sd.period = 5.0;
    sd.n_lines = 25;
    sd.seed = 1;
    occ_signal *x = occ_signal_create(&sd, "T1", err, sizeof err);
    occ_controller_set *cs = NULL;
    double peak = NAN;
    if (d && x) {
        occ_motion mo;
        memset(&mo, 0, sizeof mo);
        mo.dof[0] = x;
        occ_controller_def cd = occ_controller_def_default(OCC_CTRL_HAPPEE);
        cd.hold_lead = lead;
        if (occ_data_drive(d, occ_model_body(m, "T1"), &mo) == 0)
            cs = occ_controller_set_create(m, d, &cd, 1, h, err, sizeof err);
    }
    CHECK(cs != NULL);
    if (cs) {
        int head = occ_model_body(m, "head"), ok = 1;
        long n = lround(5.0 / h);
        peak = 0;
        for (long k = 0; ok && k < n; k++) {
            ok = occ_controller_step(cs, m, d) == 0 && occ_step(m, d) == 0;
            occ_kinematics kh;
            const double o[3] = {0, 0, 0};
            occ_data_point_kinematics(d, head, o, &kh);
            peak = fmax(peak, fabs(atan2(kh.rot[3], kh.rot[0])));
        }
        CHECK(ok);
    } else {
        fprintf(stderr, "%s\n", err);
    }
    occ_controller_set_free(cs);
    occ_signal_free(x);
    occ_data_free(d);
    return peak;
}

int main(void)
{
    occ_model *m = occ_model_load("models/neck_m50.urdf", err, sizeof err);
    CHECK(m != NULL);
    if (!m) {
        fprintf(stderr, "%s\n", err);
        return check_report("test_hold_lead");
    }
    double ref = peak_pitch(m, 2.5e-4, 0.5);
    double lead2 = peak_pitch(m, 2e-3, 0.5), lead4 = peak_pitch(m, 4e-3, 0.5);
    double raw4 = peak_pitch(m, 4e-3, 0.0);
    double e2 = fabs(lead2 - ref) / ref, e4 = fabs(lead4 - ref) / ref, r4 = fabs(raw4 - ref) / ref;
    printf("peak head pitch: 0.25 ms %.4f deg; lead 0.5: 2 ms %+.2f %%, 4 ms %+.2f %%; no lead: 4 ms %+.2f %%\n",
           ref * 180 / M_PI, 100 * (lead2 - ref) / ref, 100 * (lead4 - ref) / ref, 100 * (raw4 - ref) / ref);
    CHECK(e4 < 0.01);
    CHECK(r4 > 0.01);
    CHECK(e4 < 2.2 * e2);
    occ_model_free(m);
    return check_report("test_hold_lead");
}
