/* contact_util.h - helpers of the contact tests: the fixture model, placing its free bodies,
 * and a contact set of one law and one pair. */
#ifndef OCC_TEST_CONTACT_UTIL_H
#define OCC_TEST_CONTACT_UTIL_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "math/rot.h"
#include "occusim/contact.h"
#include "occusim/occusim.h"

#define CU_BODIES "tests/data/contact/bodies.urdf"

static inline occ_model *cu_model(const char *path)
{
    char err[1024];
    occ_model *m = occ_model_load(path, err, sizeof err);
    if (!m) fprintf(stderr, "%s\n", err);
    return m;
}

static inline occ_data *cu_data(const occ_model *m, double step, const double gravity[3])
{
    char err[1024];
    occ_sim_def def = occ_sim_def_default();
    def.step = step;
    if (gravity)
        for (int k = 0; k < 3; k++) def.gravity[k] = gravity[k];
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    if (!d) fprintf(stderr, "%s\n", err);
    return d;
}

/* A free joint's coordinates: rotations rx ry rz (rad), then the link origin x y z (m). */
static inline void cu_place(occ_data *d, const occ_model *m, const char *joint, double x, double y, double z,
                            double rx, double ry, double rz)
{
    double q[6] = {rx, ry, rz, x, y, z};
    occ_data_set_joint_position(d, occ_model_joint(m, joint), q, 6);
}

/* A law whose loading curve is the straight line through (0, 0) and (x1, y1). */
static inline occ_contact_law_def cu_linear_law(occ_contact_model model, double x1, double y1)
{
    occ_contact_law_def l = occ_contact_law_def_default();
    snprintf(l.name, sizeof l.name, "law");
    l.model = model;
    l.loading.n = 2;
    l.loading.x[1] = x1;
    l.loading.y[1] = y1;
    return l;
}

static inline occ_contact_set *cu_contact(const occ_model *m, occ_data *d, occ_contact_backend backend,
                                          const occ_contact_law_def *law, const char *a, const char *b)
{
    char err[1024];
    occ_contact_law_def l = *law;
    occ_contact_pair_def p = occ_contact_pair_def_default();
    snprintf(p.a, sizeof p.a, "%s", a);
    snprintf(p.b, sizeof p.b, "%s", b);
    snprintf(p.law, sizeof p.law, "%s", l.name);
    occ_contact_def def = occ_contact_def_default();
    def.backend = backend;
    def.n_laws = 1;
    def.laws = &l;
    def.n_pairs = 1;
    def.pairs = &p;
    occ_contact_set *s = occ_contact_create(m, d, &def, "test", err, sizeof err);
    if (!s) fprintf(stderr, "%s\n", err);
    return s;
}

/* A geom of the given type and sizes on its body's origin (for the area functions). */
static inline occ_geom cu_geom(occ_geom_type type, double s0, double s1, double s2)
{
    occ_geom g;
    memset(&g, 0, sizeof g);
    g.type = type;
    g.size[0] = s0, g.size[1] = s1, g.size[2] = s2;
    occ_mat_identity(g.rot);
    return g;
}

/* World position of a body's link origin. */
static inline void cu_origin(const occ_data *d, const occ_model *m, const char *body, double pos[3])
{
    occ_kinematics k;
    const double zero[3] = {0, 0, 0};
    occ_data_point_kinematics(d, occ_model_body(m, body), zero, &k);
    for (int i = 0; i < 3; i++) pos[i] = k.pos[i];
}

static inline void cu_velocity(const occ_data *d, const occ_model *m, const char *body, double vel[3])
{
    occ_kinematics k;
    const double zero[3] = {0, 0, 0};
    occ_data_point_kinematics(d, occ_model_body(m, body), zero, &k);
    for (int i = 0; i < 3; i++) vel[i] = k.vel[i];
}

#endif
