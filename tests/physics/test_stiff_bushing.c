/* test_stiff_bushing.c - a 1 kg body hanging on a bushing whose translational spring is too
 * stiff for an explicit step (h^2 k / m = 10 at 1 ms, explicit semi-implicit Euler needs < 4):
 * its translations go into the joint-space solve with k h (docs/architecture.md), so that the
 * body settles under gravity at the static deflection m g / k instead of blowing up. */
#include <math.h>

#include "check.h"
#include "fixture.h"
#include "occusim/occusim.h"

static const char *urdf =
    "<robot name='hang' xmlns:occ='https://occusim.org/ns/1'>\n"
    "  <link name='base'><inertial><mass value='1'/>"
    "<inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial></link>\n"
    "  <link name='bob'><inertial><mass value='1'/>"
    "<inertia ixx='0.001' ixy='0' ixz='0' iyy='0.001' iyz='0' izz='0.001'/></inertial></link>\n"
    "  <joint name='mount' type='floating'><parent link='base'/><child link='bob'/><occ:bushing/>\n"
    "    <occ:passive axis='x' stiffness='10' damping='0.1'/>\n"
    "    <occ:passive axis='y' stiffness='10' damping='0.1'/>\n"
    "    <occ:passive axis='z' stiffness='10' damping='0.1'/>\n"
    "    <occ:passive axis='tx' stiffness='1e7' damping='20'/>\n"
    "    <occ:passive axis='ty' stiffness='1e7' damping='20'/>\n"
    "    <occ:passive axis='tz' stiffness='1e7' damping='20'/>\n"
    "  </joint>\n"
    "</robot>\n";

/* Largest |ty| over the last 0.1 s of 1 s at step h, from ty = 0 (released at the unloaded
 * length); NAN when the run fails or diverges. */
static double settled_deflection(const occ_model *m, double h, double *amplitude)
{
    char err[1024];
    occ_sim_def def = occ_sim_def_default();
    def.step = h;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    if (!d) {
        fprintf(stderr, "%s\n", err);
        return NAN;
    }
    double lo = INFINITY, hi = -INFINITY;
    long n = lround(1.0 / h);
    for (long k = 0; k < n; k++) {
        if (occ_step(m, d)) {
            fprintf(stderr, "%s\n", occ_data_error(d));
            occ_data_free(d);
            return NAN;
        }
        double ty = occ_data_joint_q(d, 0)[4];
        if (k >= n - lround(0.1 / h)) lo = fmin(lo, ty), hi = fmax(hi, ty);
    }
    occ_data_free(d);
    *amplitude = hi - lo;
    return 0.5 * (lo + hi);
}

int main(void)
{
    char err[1024];
    occ_model *m = occ_model_load(fixture_write("stiff_bushing.urdf", urdf), err, sizeof err);
    CHECK(m != NULL);
    if (!m) {
        fprintf(stderr, "%s\n", err);
        return check_report("test_stiff_bushing");
    }
    const double exact = -9.81 / 1e7; /* m g / k, down */
    double amp1 = NAN, amp05 = NAN;
    double y1 = settled_deflection(m, 1e-3, &amp1), y05 = settled_deflection(m, 0.5e-3, &amp05);
    printf("static deflection %.4e m (exact %.4e); at 1 ms %.4e, swing %.1e; at 0.5 ms %.4e, swing %.1e\n",
           exact, exact, y1, amp1, y05, amp05);
    /* at rest after 1 s: k h = 1e4 N s/m of numerical damping takes the 500 Hz mode out at
     * once; the mean within 1e-3 of m g / k (its settling is exponential, 1e-9 after 1 s) and
     * no swing left beyond 1e-3 of it */
    CHECK(isfinite(y1) && fabs(y1 / exact - 1) < 1e-3);
    CHECK(isfinite(y05) && fabs(y05 / exact - 1) < 1e-3);
    CHECK(amp1 < 1e-3 * fabs(exact));
    occ_model_free(m);
    return check_report("test_stiff_bushing");
}
