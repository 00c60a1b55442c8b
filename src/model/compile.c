/* compile.c - turns a model description (model_desc.h) into an immutable occ_model. */
#include "occusim/model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "math/rot.h"
#include "model/compile.h"
#include "model/model_desc.h"

/* Everything a model owns beyond its struct, released together. */
typedef struct model_storage {
    occ_model model;
    occ_passive_law *laws;
    double *curve_data;
    double *mesh_vertices;
    int *mesh_triangles;
    occ_via *vias;
} model_storage;

static occ_joint_kind_public public_kind(occ_joint_kind k)
{
    switch (k) {
    case OCC_JOINT_FIXED: return OCC_JOINTKIND_FIXED;
    case OCC_JOINT_REVOLUTE: return OCC_JOINTKIND_REVOLUTE;
    case OCC_JOINT_CONTINUOUS: return OCC_JOINTKIND_CONTINUOUS;
    case OCC_JOINT_PRISMATIC: return OCC_JOINTKIND_PRISMATIC;
    case OCC_JOINT_SPHERICAL: return OCC_JOINTKIND_SPHERICAL;
    case OCC_JOINT_BUSHING: return OCC_JOINTKIND_BUSHING;
    case OCC_JOINT_FLOATING: return OCC_JOINTKIND_FLOATING;
    }
    return OCC_JOINTKIND_FIXED;
}

static int joint_dof(occ_joint_kind_public k)
{
    switch (k) {
    case OCC_JOINTKIND_FIXED: return 0;
    case OCC_JOINTKIND_REVOLUTE:
    case OCC_JOINTKIND_CONTINUOUS:
    case OCC_JOINTKIND_PRISMATIC: return 1;
    case OCC_JOINTKIND_SPHERICAL: return 3;
    case OCC_JOINTKIND_BUSHING:
    case OCC_JOINTKIND_FLOATING: return 6;
    }
    return 0;
}

int occ_desc_link(const occ_model_desc *d, const char *name)
{
    for (int i = 0; i < d->n_links; i++)
        if (strcmp(d->links[i].name, name) == 0) return i;
    return -1;
}

/* Fritsch-Carlson monotone tangents (as in MATLAB's pchip) for points x[0..n-1], y[0..n-1].
 * `odd`: the curve continues mirrored through the origin, so the tangent at x[0] = 0 sees
 * equal secants on both sides. */
static void pchip_slopes(int n, const double *x, const double *y, int odd, double *m)
{
    if (n == 2) {
        m[0] = m[1] = (y[1] - y[0]) / (x[1] - x[0]);
        return;
    }
    double h[n - 1], del[n - 1];
    for (int k = 0; k < n - 1; k++) {
        h[k] = x[k + 1] - x[k];
        del[k] = (y[k + 1] - y[k]) / h[k];
    }
    for (int k = 1; k < n - 1; k++) {
        if (del[k - 1] * del[k] <= 0) {
            m[k] = 0;
        } else {
            double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
            m[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
        }
    }
    /* one-sided shape-preserving end tangents */
    for (int e = 0; e < 2; e++) {
        int i0 = e == 0 ? 0 : n - 2, i1 = e == 0 ? 1 : n - 3;
        double d0 = del[i0], d1 = del[i1], h0 = h[i0], h1 = h[i1];
        double t = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if (t * d0 <= 0)
            t = 0;
        else if (d0 * d1 <= 0 && fabs(t) > fabs(3 * d0))
            t = 3 * d0;
        m[e == 0 ? 0 : n - 1] = t;
    }
    if (odd) m[0] = del[0];
}

double occ_passive_moment(const occ_passive_law *law, double q, double qd, double *tangent)
{
    double d = q - law->neutral, M, k;
    if (law->n_points == 0) {
        M = law->stiffness * d;
        k = law->stiffness;
    } else {
        double sgn = 1, u = d;
        if (law->odd && d < 0) {
            sgn = -1;
            u = -d;
        }
        const double *x = law->x, *y = law->y, *m = law->slope;
        int n = law->n_points;
        if (u <= x[0]) {
            M = y[0] + m[0] * (u - x[0]);
            k = m[0];
        } else if (u >= x[n - 1]) {
            M = y[n - 1] + m[n - 1] * (u - x[n - 1]);
            k = m[n - 1];
        } else {
            /* the interval x[i] < u <= x[i + 1], by bisection (up to 70 points a curve) */
            int i = 0, hi = n - 1;
            while (hi - i > 1) {
                int mid = (i + hi) / 2;
                if (u > x[mid]) i = mid;
                else hi = mid;
            }
            double h = x[i + 1] - x[i], s = (u - x[i]) / h;
            double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
            double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
            M = h00 * y[i] + h10 * h * m[i] + h01 * y[i + 1] + h11 * h * m[i + 1];
            double dh00 = 6 * s * s - 6 * s, dh10 = 3 * s * s - 4 * s + 1;
            double dh01 = -6 * s * s + 6 * s, dh11 = 3 * s * s - 2 * s;
            k = (dh00 * y[i] + dh01 * y[i + 1]) / h + dh10 * m[i] + dh11 * m[i + 1];
        }
        M *= sgn;
    }
    if (law->has_range) {
        if (q > law->range_upper) {
            double e = q - law->range_upper;
            M += law->stiffening * e * e;
            k += 2 * law->stiffening * e;
        } else if (q < law->range_lower) {
            double e = law->range_lower - q;
            M -= law->stiffening * e * e;
            k += 2 * law->stiffening * e;
        }
    }
    if (tangent) *tangent = k;
    return -(M + law->damping * qd);
}

static int law_dof(int axis)
{
    return axis == OCC_AXIS_SINGLE ? 0 : axis;
}

/* Largest tangent stiffness of a law over its curve (sampled finely), infinite when a
 * range stiffening makes it unbounded. */
static double law_max_stiffness(const occ_passive_law *law)
{
    if (law->has_range && law->stiffening > 0) return INFINITY;
    if (law->n_points == 0) return fabs(law->stiffness);
    double kmax = 0, k;
    for (int i = 0; i + 1 < law->n_points; i++)
        for (int s = 0; s <= 16; s++) {
            double u = law->x[i] + (law->x[i + 1] - law->x[i]) * s / 16.0;
            occ_passive_moment(law, law->neutral + u, 0, &k);
            kmax = fmax(kmax, fabs(k));
            occ_passive_moment(law, law->neutral - u, 0, &k);
            kmax = fmax(kmax, fabs(k));
        }
    return kmax;
}

/* Copies passive laws and their curves into model storage. Returns 0 on allocation failure. */
static int compile_laws(const occ_model_desc *d, model_storage *s)
{
    int n_laws = 0, n_values = 0;
    for (int j = 0; j < d->n_joints; j++) {
        n_laws += d->joints[j].n_passive;
        for (int p = 0; p < d->joints[j].n_passive; p++) n_values += 3 * d->joints[j].passive[p].n_points;
    }
    s->laws = calloc(n_laws ? n_laws : 1, sizeof *s->laws);
    s->curve_data = calloc(n_values ? n_values : 1, sizeof(double));
    if (!s->laws || !s->curve_data) return 0;
    int li = 0, vi = 0;
    for (int j = 0; j < d->n_joints; j++) {
        occ_joint *jt = &s->model.joints[j];
        jt->laws = s->laws + li;
        jt->n_laws = d->joints[j].n_passive;
        for (int p = 0; p < d->joints[j].n_passive; p++, li++) {
            const occ_passive_desc *pd = &d->joints[j].passive[p];
            occ_passive_law *law = &s->laws[li];
            law->dof = law_dof(pd->axis);
            law->stiffness = pd->stiffness;
            law->damping = pd->damping;
            law->neutral = pd->neutral;
            law->has_range = pd->has_range;
            law->range_lower = pd->range_lower;
            law->range_upper = pd->range_upper;
            law->stiffening = pd->range_stiffening;
            law->odd = pd->curve == OCC_CURVE_ODD;
            law->n_points = pd->curve == OCC_CURVE_NONE ? 0 : pd->n_points;
            if (law->n_points) {
                double *x = s->curve_data + vi, *y = x + law->n_points, *m = y + law->n_points;
                vi += 3 * law->n_points;
                for (int k = 0; k < law->n_points; k++) {
                    x[k] = pd->points[2 * k];
                    y[k] = pd->points[2 * k + 1];
                }
                pchip_slopes(law->n_points, x, y, law->odd, m);
                law->x = x;
                law->y = y;
                law->slope = m;
            }
            law->max_stiffness = law_max_stiffness(law);
        }
    }
    return 1;
}

static int compile_geoms(const occ_model_desc *d, const int *body_of_link, model_storage *s)
{
    int ng = 0, nv = 0, nt = 0;
    for (int l = 0; l < d->n_links; l++)
        for (int g = 0; g < d->links[l].n_geoms; g++) {
            ng++;
            nv += d->links[l].geoms[g].n_vertices;
            nt += d->links[l].geoms[g].n_triangles;
        }
    occ_model *m = &s->model;
    m->geoms = calloc(ng ? ng : 1, sizeof *m->geoms);
    s->mesh_vertices = calloc(nv ? 3 * nv : 1, sizeof(double));
    s->mesh_triangles = calloc(nt ? 3 * nt : 1, sizeof(int));
    if (!m->geoms || !s->mesh_vertices || !s->mesh_triangles) return 0;
    int gi = 0, vi = 0, ti = 0;
    for (int b = 0; b < m->n_bodies; b++) {
        int l = -1;
        for (int k = 0; k < d->n_links; k++)
            if (body_of_link[k] == b) l = k;
        const occ_link_desc *ld = &d->links[l];
        m->bodies[b].first_geom = gi;
        m->bodies[b].n_geoms = ld->n_geoms;
        for (int g = 0; g < ld->n_geoms; g++, gi++) {
            const occ_geom_desc *gd = &ld->geoms[g];
            occ_geom *geom = &m->geoms[gi];
            snprintf(geom->name, sizeof geom->name, "%s", gd->name);
            geom->body = b;
            memcpy(geom->pos, gd->origin.xyz, sizeof geom->pos);
            occ_mat_from_rpy(gd->origin.rpy, geom->rot);
            switch (gd->kind) {
            case OCC_GEOM_BOX:
                geom->type = OCC_GEOMTYPE_BOX;
                memcpy(geom->size, gd->size, sizeof geom->size);
                break;
            case OCC_GEOM_SPHERE:
                geom->type = OCC_GEOMTYPE_SPHERE;
                geom->size[0] = gd->radius;
                break;
            case OCC_GEOM_CYLINDER:
            case OCC_GEOM_CAPSULE:
                geom->type = gd->kind == OCC_GEOM_CYLINDER ? OCC_GEOMTYPE_CYLINDER : OCC_GEOMTYPE_CAPSULE;
                geom->size[0] = gd->radius;
                geom->size[1] = gd->length;
                break;
            case OCC_GEOM_MESH:
                geom->type = OCC_GEOMTYPE_MESH;
                geom->n_vertices = gd->n_vertices;
                geom->n_triangles = gd->n_triangles;
                memcpy(s->mesh_vertices + 3 * vi, gd->vertices, 3 * sizeof(double) * gd->n_vertices);
                memcpy(s->mesh_triangles + 3 * ti, gd->triangles, 3 * sizeof(int) * gd->n_triangles);
                geom->vertices = s->mesh_vertices + 3 * vi;
                geom->triangles = s->mesh_triangles + 3 * ti;
                vi += gd->n_vertices;
                ti += gd->n_triangles;
                break;
            }
        }
    }
    m->n_geoms = ng;
    return 1;
}

/* Orders links parents-first from the root and fills bodies and joints. */
static int compile_tree(const occ_model_desc *d, model_storage *s, int *body_of_link,
                        char *err, size_t errlen)
{
    occ_model *m = &s->model;
    int n = d->n_links;
    int *parent_joint = malloc(sizeof(int) * (n ? n : 1));
    int *order = malloc(sizeof(int) * (n ? n : 1));
    if (!parent_joint || !order) {
        free(parent_joint);
        free(order);
        snprintf(err, errlen, "%s: out of memory", d->file);
        return 0;
    }
    for (int i = 0; i < n; i++) {
        parent_joint[i] = -1;
        body_of_link[i] = -1;
    }
    for (int j = 0; j < d->n_joints; j++) parent_joint[occ_desc_link(d, d->joints[j].child)] = j;
    int root = -1;
    for (int i = 0; i < n; i++)
        if (parent_joint[i] < 0) root = i;
    /* breadth-first from the root: parents always precede children */
    int head = 0, tail = 0;
    order[tail++] = root;
    body_of_link[root] = 0;
    while (head < tail) {
        int l = order[head++];
        for (int j = 0; j < d->n_joints; j++) {
            if (strcmp(d->joints[j].parent, d->links[l].name) != 0) continue;
            int c = occ_desc_link(d, d->joints[j].child);
            if (body_of_link[c] >= 0) continue;
            body_of_link[c] = tail;
            order[tail++] = c;
        }
    }
    if (tail != n) {
        snprintf(err, errlen, "%s: %d links are not connected to the root link '%s'", d->file,
                 n - tail, d->links[root].name);
        free(parent_joint);
        free(order);
        return 0;
    }
    m->root = 0;
    for (int b = 0; b < n; b++) {
        const occ_link_desc *ld = &d->links[order[b]];
        occ_body *body = &m->bodies[b];
        snprintf(body->name, sizeof body->name, "%s", ld->name);
        body->mass = ld->mass;
        memcpy(body->com, ld->inertial_origin.xyz, sizeof body->com);
        /* inertia from the inertial frame to link axes: I_link = R I R^T */
        double R[9], I[9], T[9];
        occ_mat_from_rpy(ld->inertial_origin.rpy, R);
        const double *v = ld->inertia;
        double Iin[9] = {v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]};
        occ_mat_mul(R, Iin, T);
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++)
                I[3 * i + k] = T[3 * i] * R[3 * k] + T[3 * i + 1] * R[3 * k + 1] + T[3 * i + 2] * R[3 * k + 2];
        memcpy(body->inertia, I, sizeof I);
        m->total_mass += body->mass;
        int pj = parent_joint[order[b]];
        body->parent_joint = pj;
        if (pj < 0) {
            occ_mat_identity(body->link_rot0);
            memset(body->link_pos0, 0, sizeof body->link_pos0);
            continue;
        }
        const occ_joint_desc *jd = &d->joints[pj];
        occ_joint *jt = &m->joints[pj];
        snprintf(jt->name, sizeof jt->name, "%s", jd->name);
        jt->kind = public_kind(jd->kind);
        jt->n_dof = joint_dof(jt->kind);
        m->n_dof += jt->n_dof;
        jt->parent = body_of_link[occ_desc_link(d, jd->parent)];
        jt->child = b;
        memcpy(jt->origin_pos, jd->origin.xyz, sizeof jt->origin_pos);
        occ_mat_from_rpy(jd->origin.rpy, jt->origin_rot);
        memcpy(jt->axis, jd->axis, sizeof jt->axis);
        jt->has_limit = jd->has_limit;
        jt->lower = jd->lower;
        jt->upper = jd->upper;
        const char *ord = jd->euler_order[0] ? jd->euler_order : "zxy";
        for (int k = 0; k < 3; k++) jt->order[k] = ord[k] - 'x';
        const occ_body *parent = &m->bodies[jt->parent];
        occ_mat_mul(parent->link_rot0, jt->origin_rot, body->link_rot0);
        occ_mat_vec(parent->link_rot0, jt->origin_pos, body->link_pos0);
        for (int k = 0; k < 3; k++) body->link_pos0[k] += parent->link_pos0[k];
    }
    free(parent_joint);
    free(order);
    return 1;
}

/* Muscles: mechanics compiled by occ_muscle_init, vias on the compiled body indices. */
static int compile_muscles(const occ_model_desc *d, const int *body_of_link, model_storage *s,
                           char *err, size_t errlen)
{
    occ_model *m = &s->model;
    int n_via = 0;
    for (int i = 0; i < d->n_muscles; i++) n_via += d->muscles[i].n_via;
    m->muscles = calloc(d->n_muscles > 0 ? (size_t)d->n_muscles : 1, sizeof *m->muscles);
    s->vias = calloc(n_via > 0 ? (size_t)n_via : 1, sizeof *s->vias);
    if (!m->muscles || !s->vias) {
        snprintf(err, errlen, "%s: out of memory", d->file);
        return 0;
    }
    int vi = 0;
    for (int i = 0; i < d->n_muscles; i++) {
        const occ_muscle_desc *md = &d->muscles[i];
        occ_model_muscle *mm = &m->muscles[i];
        snprintf(mm->name, sizeof mm->name, "%s", md->name);
        char why[512];
        /* neighbours mostly share their curves: copy what the previous muscle built */
        if (occ_muscle_init_like(&mm->mech, &md->params, i > 0 ? &m->muscles[i - 1].mech : NULL, why, sizeof why) != 0) {
            /* the muscle module's message already names the muscle */
            snprintf(err, errlen, "%s:%d: %s", d->file, md->line, why);
            return 0;
        }
        mm->via = s->vias + vi;
        mm->n_via = md->n_via;
        for (int k = 0; k < md->n_via; k++, vi++) {
            s->vias[vi].body = body_of_link[occ_desc_link(d, md->via[k].link)];
            memcpy(s->vias[vi].pos, md->via[k].xyz, sizeof s->vias[vi].pos);
        }
    }
    m->n_muscles = d->n_muscles;
    return 1;
}

occ_model *occ_model_compile(const occ_model_desc *d, char *err, size_t errlen)
{
    model_storage *s = calloc(1, sizeof *s);
    int *body_of_link = malloc(sizeof(int) * (d->n_links ? d->n_links : 1));
    if (!s || !body_of_link) {
        free(s);
        free(body_of_link);
        snprintf(err, errlen, "%s: out of memory", d->file);
        return NULL;
    }
    occ_model *m = &s->model;
    snprintf(m->file, sizeof m->file, "%s", d->file);
    snprintf(m->name, sizeof m->name, "%s", d->name);
    m->n_bodies = d->n_links;
    m->n_joints = d->n_joints;
    m->n_points = d->n_points;
    m->bodies = calloc(d->n_links ? d->n_links : 1, sizeof *m->bodies);
    m->joints = calloc(d->n_joints ? d->n_joints : 1, sizeof *m->joints);
    m->points = calloc(d->n_points ? d->n_points : 1, sizeof *m->points);
    int ok = m->bodies && m->joints && m->points;
    if (ok) ok = compile_tree(d, s, body_of_link, err, errlen);
    else snprintf(err, errlen, "%s: out of memory", d->file);
    if (ok && !(compile_laws(d, s) && compile_geoms(d, body_of_link, s))) {
        snprintf(err, errlen, "%s: out of memory", d->file);
        ok = 0;
    }
    if (ok) ok = compile_muscles(d, body_of_link, s, err, errlen);
    for (int p = 0; ok && p < d->n_points; p++) {
        occ_point *pt = &m->points[p];
        snprintf(pt->name, sizeof pt->name, "%s", d->points[p].name);
        pt->body = body_of_link[occ_desc_link(d, d->points[p].link)];
        memcpy(pt->pos, d->points[p].xyz, sizeof pt->pos);
    }
    free(body_of_link);
    if (!ok) {
        occ_model_free(m);
        return NULL;
    }
    return m;
}

occ_model *occ_model_load(const char *path, char *err, size_t errlen)
{
    occ_model_desc *d = occ_read_urdf(path, err, errlen);
    if (!d) return NULL;
    occ_model *m = occ_model_compile(d, err, errlen);
    occ_model_desc_free(d);
    return m;
}

void occ_model_free(occ_model *model)
{
    if (!model) return;
    model_storage *s = (model_storage *)model; /* the model is the first member */
    free(s->laws);
    free(s->curve_data);
    free(s->mesh_vertices);
    free(s->mesh_triangles);
    free(s->vias);
    free(model->muscles);
    free(model->bodies);
    free(model->joints);
    free(model->geoms);
    free(model->points);
    free(s);
}

static int find_name(const char *names, size_t stride, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(names + stride * (size_t)i, name) == 0) return i;
    return -1;
}

int occ_model_body(const occ_model *m, const char *name)
{
    return find_name(m->bodies[0].name, sizeof(occ_body), m->n_bodies, name);
}

int occ_model_joint(const occ_model *m, const char *name)
{
    return m->n_joints ? find_name(m->joints[0].name, sizeof(occ_joint), m->n_joints, name) : -1;
}

int occ_model_point(const occ_model *m, const char *name)
{
    return m->n_points ? find_name(m->points[0].name, sizeof(occ_point), m->n_points, name) : -1;
}

int occ_model_muscle_index(const occ_model *m, const char *name)
{
    return m->n_muscles ? find_name(m->muscles[0].name, sizeof(occ_model_muscle), m->n_muscles, name) : -1;
}
