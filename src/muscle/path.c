/* path.c - muscle path geometry; see path.h. */
#include "muscle/path.h"

#include <math.h>
#include <string.h>

#include "math/rot.h"

double occ_path_segment(const double a[3], const double b[3], double e[3])
{
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double n = sqrt(occ_dot(d, d));
    for (int i = 0; i < 3; i++) e[i] = n > 0 ? d[i] / n : 0;
    return n;
}

void occ_path_eval_vias(const occ_data *d, const occ_via *via, int n_via, double *length, double *velocity,
                        double *via_pos, double *seg_dir)
{
    double L = 0, v = 0, e[3], pa[3], va[3], pb[3], vb[3];
    occ_data_point_velocity(d, via[0].body, via[0].pos, pa, va);
    if (via_pos) memcpy(via_pos, pa, sizeof pa);
    for (int k = 1; k < n_via; k++) {
        occ_data_point_velocity(d, via[k].body, via[k].pos, pb, vb);
        if (via_pos) memcpy(via_pos + 3 * k, pb, sizeof pb);
        L += occ_path_segment(pa, pb, e);
        if (seg_dir) memcpy(seg_dir + 3 * k, e, sizeof e);
        double dv[3] = {vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]};
        v += occ_dot(e, dv);
        memcpy(pa, pb, sizeof pa);
        memcpy(va, vb, sizeof va);
    }
    *length = L;
    *velocity = v;
}

void occ_path_apply_dirs(occ_data *d, const occ_via *via, int n_via, double tension, const double *via_pos,
                         const double *seg_dir)
{
    double e[3];
    for (int k = 1; k < n_via; k++) {
        if (via[k].body == via[k - 1].body) continue; /* internal to one body */
        const double *pa = via_pos + 3 * (k - 1), *pb = via_pos + 3 * k;
        if (seg_dir) memcpy(e, seg_dir + 3 * k, sizeof e);
        else occ_path_segment(pa, pb, e);
        double f[3] = {tension * e[0], tension * e[1], tension * e[2]};
        double g[3] = {-f[0], -f[1], -f[2]};
        occ_data_apply_force(d, via[k - 1].body, pa, f);
        occ_data_apply_force(d, via[k].body, pb, g);
    }
}

void occ_path_apply_vias(occ_data *d, const occ_via *via, int n_via, double tension, const double *via_pos)
{
    occ_path_apply_dirs(d, via, n_via, tension, via_pos, NULL);
}

void occ_path_eval(const occ_data *d, const occ_model_muscle *m, double *length, double *velocity,
                   double *via_pos, double *seg_dir)
{
    occ_path_eval_vias(d, m->via, m->n_via, length, velocity, via_pos, seg_dir);
}

void occ_path_apply(occ_data *d, const occ_model_muscle *m, double tension, const double *via_pos,
                    const double *seg_dir)
{
    occ_path_apply_dirs(d, m->via, m->n_via, tension, via_pos, seg_dir);
}

/* Whether body b is the joint's child or one of its descendants. */
static int in_subtree(const occ_model *model, int b, int joint)
{
    for (int j = model->bodies[b].parent_joint; j >= 0; j = model->bodies[model->joints[j].parent].parent_joint)
        if (j == joint) return 1;
    return 0;
}

double occ_path_moment_arm(const occ_model *model, const occ_data *d, const occ_model_muscle *m,
                           int joint, const double axis[3])
{
    /* joint centre: the child link origin */
    static const double origin[3] = {0, 0, 0};
    occ_kinematics c, a, b;
    occ_data_point_kinematics(d, model->joints[joint].child, origin, &c);
    double dL = 0, e[3], ra[3], rb[3], va[3] = {0, 0, 0}, vb[3] = {0, 0, 0};
    occ_data_point_kinematics(d, m->via[0].body, m->via[0].pos, &a);
    int sa = in_subtree(model, m->via[0].body, joint);
    if (sa) {
        for (int i = 0; i < 3; i++) ra[i] = a.pos[i] - c.pos[i];
        occ_cross(axis, ra, va);
    }
    for (int k = 1; k < m->n_via; k++) {
        occ_data_point_kinematics(d, m->via[k].body, m->via[k].pos, &b);
        int sb = in_subtree(model, m->via[k].body, joint);
        vb[0] = vb[1] = vb[2] = 0;
        if (sb) {
            for (int i = 0; i < 3; i++) rb[i] = b.pos[i] - c.pos[i];
            occ_cross(axis, rb, vb); /* dP/dtheta of a point that turns with the subtree */
        }
        occ_path_segment(a.pos, b.pos, e);
        double dv[3] = {vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]};
        dL += occ_dot(e, dv);
        a = b;
        va[0] = vb[0], va[1] = vb[1], va[2] = vb[2];
    }
    return -dL;
}
