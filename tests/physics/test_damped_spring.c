/* test_damped_spring.c - torsional spring-mass-damper without gravity against the closed form
 * theta(t) = theta0 e^(-zeta w t) (cos wd t + zeta / sqrt(1 - zeta^2) sin wd t),
 * through a revolute joint (hinge motor damping) and a spherical joint (AMotor damping). */
#include <math.h>

#include "check.h"
#include "fixture.h"
#include "occusim/occusim.h"

/* A disc with Izz = 0.01 kg m^2 about its COM, on a joint at its COM: k = 1 N m/rad and
 * c = 0.01 N m s/rad give w = 10 rad/s and zeta = 0.05. */
static const char *disc_urdf(const char *type, const char *ext, const char *axis_attr)
{
    static char text[2048];
    snprintf(text, sizeof text,
             "<robot name='disc' xmlns:occ='https://occusim.org/ns/1'>\n"
             "  <link name='base'><inertial><mass value='1'/>"
             "<inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial></link>\n"
             "  <link name='disc'><inertial><mass value='1'/>"
             "<inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial></link>\n"
             "  <joint name='spring' type='%s'><parent link='base'/><child link='disc'/>"
             "<axis xyz='0 0 1'/>%s<occ:passive %s stiffness='1' damping='0.01'/></joint>\n"
             "</robot>\n",
             type, ext, axis_attr);
    return text;
}

/* Largest deviation from the closed form over 3 s, as a fraction of theta0. */
static double max_error(const char *name, const char *urdf, int dof, double h, int implicit, double explicit_limit)
{
    char err[1024];
    occ_model *m = occ_model_load(fixture_write(name, urdf), err, sizeof err);
    if (!m) {
        fprintf(stderr, "%s\n", err);
        return NAN;
    }
    occ_sim_def def = occ_sim_def_default();
    def.step = h;
    def.gravity[1] = 0;
    def.implicit_stiffness = implicit;
    def.explicit_damping_limit = explicit_limit; /* 0: every damped joint in the joint-space solve */
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    const double th0 = 0.1, w = 10, zeta = 0.05, wd = w * sqrt(1 - zeta * zeta);
    double q[3] = {0, 0, 0};
    q[dof] = th0;
    occ_data_set_joint_position(d, 0, q, m->joints[0].n_dof);
    double worst = 0;
    for (long k = 0; k < (long)(3.0 / h); k++) {
        if (occ_step(m, d)) return NAN;
        double t = occ_data_time(d);
        double exact = th0 * exp(-zeta * w * t) * (cos(wd * t) + zeta / sqrt(1 - zeta * zeta) * sin(wd * t));
        double e = fabs(occ_data_joint_q(d, 0)[dof] - exact) / th0;
        if (e > worst) worst = e;
    }
    occ_data_free(d);
    occ_model_free(m);
    return worst;
}

int main(void)
{
    /* semi-implicit Euler at w h = 0.001: the phase error after 5 periods is ~ w^2 h t / 2,
     * about 0.15 % of theta0; 1 % leaves margin for the constraint stabilisation */
    double lim = occ_sim_def_default().explicit_damping_limit; /* h c / I = 1e-7 here: explicit */
    double e_rev = max_error("rev.urdf", disc_urdf("continuous", "", ""), 0, 1e-4, 0, lim);
    double e_sph = max_error("sph.urdf", disc_urdf("floating", "<occ:spherical/>", "axis='z'"), 2, 1e-4, 0, lim);
    CHECK(e_rev < 0.01);
    CHECK(e_sph < 0.01);
    /* in the joint-space solve the implicit tangent-stiffness term adds the damping k h: the
     * error is first order in h, so it must shrink at least by a factor 1.6 when h is halved */
    double e1 = max_error("imp1.urdf", disc_urdf("continuous", "", ""), 0, 1e-3, 1, 0);
    double e2 = max_error("imp2.urdf", disc_urdf("continuous", "", ""), 0, 5e-4, 1, 0);
    CHECK(e2 < e1 / 1.6);
    CHECK(e1 < 0.05);
    /* a joint damped explicitly does not get k h (it would only dissipate): the same run with
     * and without implicit_stiffness, second order (semi-implicit Euler's phase error ~ w^2 h t / 2
     * = 1.5 % of theta0 at 1 ms over 3 s), well below the implicit run's first-order error */
    double x_on = max_error("exp1.urdf", disc_urdf("continuous", "", ""), 0, 1e-3, 1, lim);
    double x_off = max_error("exp0.urdf", disc_urdf("continuous", "", ""), 0, 1e-3, 0, lim);
    CHECK(x_on == x_off);
    CHECK(x_on < e1 / 2);
    printf("max error / theta0: revolute %.2e, spherical %.2e; joint-space k h at 1 ms %.2e, 0.5 ms %.2e; "
           "explicit at 1 ms %.2e (without implicit_stiffness %.2e)\n",
           e_rev, e_sph, e1, e2, x_on, x_off);
    return check_report("test_damped_spring");
}
