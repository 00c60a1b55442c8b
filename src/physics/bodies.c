/* bodies.c - ODE bodies (one per rigid cluster of free bodies joined by fixed joints) and
 * collision geometry of a model; point kinematics and energy. */
#include <math.h>
#include <string.h>

#include "physics/sim_internal.h"

/* Rigid clusters (occ_sim_def.merge_fixed): a body joined to its parent by a fixed joint, both
 * free, shares its parent's ODE body. The model is ordered parents first, so a cluster's top
 * comes before its members. */
static void find_clusters(occ_data *d)
{
    const occ_model *m = d->model;
    for (int b = 0; b < m->n_bodies; b++) {
        int j = m->bodies[b].parent_joint, p = j >= 0 ? m->joints[j].parent : -1;
        int fixed = j >= 0 && m->joints[j].kind == OCC_JOINTKIND_FIXED;
        d->owner[b] = d->def.merge_fixed && fixed && sim_is_free(d, b) && sim_is_free(d, p) ? d->owner[p] : b;
        if (d->owner[b] != b) d->merged[b] = d->merged[d->owner[b]] = 1;
    }
}

/* Cluster top o's composite at the zero configuration: mass and inertia about the composite
 * COM in o's link axes (mp, as body_mass_params), and each member's COM frame in that frame. */
static void cluster_mass(occ_data *d, int o, double mp[10])
{
    const occ_model *m = d->model;
    const double *R0 = m->bodies[o].link_rot0;
    double mass = 0, C[3] = {0, 0, 0}, Iw[9] = {0};
    for (int b = o; b < m->n_bodies; b++) {
        const occ_body *ob = &m->bodies[b];
        double c[3];
        if (d->owner[b] != o) continue;
        occ_mat_vec(ob->link_rot0, ob->com, c);
        mass += ob->mass;
        for (int i = 0; i < 3; i++) C[i] += ob->mass * (ob->link_pos0[i] + c[i]);
    }
    for (int i = 0; i < 3; i++) C[i] /= mass;
    for (int b = o; b < m->n_bodies; b++) {
        const occ_body *ob = &m->bodies[b];
        double c[3], r[3], bp[10], RS[9], Ib[9];
        if (d->owner[b] != o) continue;
        occ_mat_vec(ob->link_rot0, ob->com, c);
        for (int i = 0; i < 3; i++) r[i] = ob->link_pos0[i] + c[i] - C[i];
        /* parallel axes: R I R^T + m (|r|^2 1 - r r^T) */
        body_mass_params(ob, bp);
        occ_mat_mul(ob->link_rot0, bp + 1, RS);
        occ_mat_mult(RS, ob->link_rot0, Ib);
        double rr = occ_dot(r, r);
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) Iw[3 * i + k] += Ib[3 * i + k] + ob->mass * ((i == k) * rr - r[i] * r[k]);
        if (b == o) occ_mat_identity(d->off_rot + 9 * b);
        else occ_mat_tmul(R0, ob->link_rot0, d->off_rot + 9 * b);
        occ_mat_tvec(R0, r, d->off_pos + 3 * b);
    }
    double T[9];
    occ_mat_tmul(R0, Iw, T);
    mp[0] = mass;
    occ_mat_mul(T, R0, mp + 1);
}

/* One ODE body per cluster (a body on its own is its own cluster) at the cluster's COM, with
 * its top's link axes: ODE needs the COM at the body origin. */
void sim_create_bodies(occ_data *d)
{
    const occ_model *m = d->model;
    find_clusters(d);
    for (int b = 0; b < m->n_bodies; b++) {
        const occ_body *ob = &m->bodies[b];
        if (d->owner[b] != b) {
            d->body[b] = d->body[d->owner[b]];
            continue;
        }
        double mp[10];
        if (d->merged[b]) cluster_mass(d, b, mp);
        else body_mass_params(ob, mp);
        dBodyID id = dBodyCreate(d->world);
        dMass mass;
        dMassSetZero(&mass);
        const double *I = mp + 1; /* symmetric: ODE takes the upper triangle */
        dMassSetParameters(&mass, mp[0], 0, 0, 0, I[0], I[4], I[8], I[1], I[2], I[5]);
        dBodySetMass(id, &mass);
        d->body[b] = id;
        place_body(d, b, ob->link_pos0, ob->link_rot0);
    }
    if (!d->def.free_base) dBodySetKinematic(d->body[m->root]);
    for (int b = 0; b < m->n_bodies; b++)
        if (d->welded[b]) dBodySetKinematic(d->body[b]);
}

/* Collision geometry attached to the bodies, offset from the COM in link axes. */
void sim_create_geoms(occ_data *d)
{
    const occ_model *m = d->model;
    d->space = dHashSpaceCreate(0);
    for (int g = 0; g < m->n_geoms; g++) {
        const occ_geom *og = &m->geoms[g];
        const double *sz = og->size;
        dGeomID id = 0;
        switch (og->type) {
        case OCC_GEOMTYPE_BOX: id = dCreateBox(d->space, sz[0], sz[1], sz[2]); break;
        case OCC_GEOMTYPE_SPHERE: id = dCreateSphere(d->space, sz[0]); break;
        case OCC_GEOMTYPE_CYLINDER: id = dCreateCylinder(d->space, sz[0], sz[1]); break;
        case OCC_GEOMTYPE_CAPSULE: id = dCreateCapsule(d->space, sz[0], sz[1]); break;
        case OCC_GEOMTYPE_MESH:
            d->mesh[g] = dGeomTriMeshDataCreate();
            dGeomTriMeshDataBuildDouble(d->mesh[g], og->vertices, 3 * sizeof(double), og->n_vertices,
                                        og->triangles, 3 * og->n_triangles, 3 * sizeof(int));
            id = dCreateTriMesh(d->space, d->mesh[g], NULL, NULL, NULL);
            break;
        }
        /* in the ODE body's frame: a merged member's geometry through its COM frame's offset */
        double rel[3], R[9];
        body_relative(d, og->body, og->pos, rel);
        if (d->merged[og->body]) occ_mat_mul(d->off_rot + 9 * og->body, og->rot, R);
        else memcpy(R, og->rot, sizeof R);
        dGeomSetBody(id, d->body[og->body]);
        dGeomSetOffsetPosition(id, rel[0], rel[1], rel[2]);
        dMatrix3 M = {R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0};
        dGeomSetOffsetRotation(id, M);
        d->geom[g] = id;
    }
}

void occ_data_point_kinematics(const occ_data *d, int b, const double local[3], occ_kinematics *out)
{
    const occ_body *ob = &d->model->bodies[b];
    double c[3], v[3], r_local[3], r[3], wr[3], wwr[3], ar[3];
    body_frame(d, b, c, out->rot);
    body_com_velocity(d, b, v);
    for (int i = 0; i < 3; i++) r_local[i] = local[i] - ob->com[i];
    occ_mat_vec(out->rot, r_local, r);
    vec_copy(out->angvel, dBodyGetAngularVel(d->body[b]));
    memcpy(out->angacc, d->angacc + 3 * b, sizeof out->angacc);
    occ_cross(out->angvel, r, wr);
    occ_cross(out->angvel, wr, wwr);
    occ_cross(out->angacc, r, ar);
    for (int i = 0; i < 3; i++) {
        out->pos[i] = c[i] + r[i];
        out->vel[i] = v[i] + wr[i];
        out->acc[i] = d->acc[3 * b + i] + ar[i] + wwr[i];
    }
}

void occ_data_point_velocity(const occ_data *d, int b, const double local[3], double pos[3], double vel[3])
{
    const dReal *R = dBodyGetRotation(d->body[b]), *x = dBodyGetPosition(d->body[b]);
    const dReal *v = dBodyGetLinearVel(d->body[b]), *w = dBodyGetAngularVel(d->body[b]);
    double l[3], r[3];
    body_relative(d, b, local, l);
    for (int i = 0; i < 3; i++) r[i] = R[4 * i] * l[0] + R[4 * i + 1] * l[1] + R[4 * i + 2] * l[2];
    pos[0] = x[0] + r[0], pos[1] = x[1] + r[1], pos[2] = x[2] + r[2];
    vel[0] = v[0] + w[1] * r[2] - w[2] * r[1];
    vel[1] = v[1] + w[2] * r[0] - w[0] * r[2];
    vel[2] = v[2] + w[0] * r[1] - w[1] * r[0];
}

void occ_data_geom_pose(const occ_data *d, int g, double pos[3], double rot[9])
{
    vec_copy(pos, dGeomGetPosition(d->geom[g]));
    const dReal *M = dGeomGetRotation(d->geom[g]);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) rot[3 * i + k] = M[4 * i + k];
}

double occ_data_energy(const occ_data *d)
{
    const occ_model *m = d->model;
    double e = 0;
    for (int b = 0; b < m->n_bodies; b++) {
        if (!sim_is_free(d, b)) continue;
        /* per member of a merged cluster: its own COM motion (the parts' energies add up) */
        const occ_body *ob = &m->bodies[b];
        double x[3], v[3], w[3], R[9], wl[3], Iw[3];
        body_frame(d, b, x, R);
        body_com_velocity(d, b, v);
        vec_copy(w, dBodyGetAngularVel(d->body[b]));
        occ_mat_tvec(R, w, wl);
        occ_mat_vec(ob->inertia, wl, Iw);
        double g[3] = {d->def.gravity[0], d->def.gravity[1], d->def.gravity[2]};
        e += 0.5 * ob->mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * occ_dot(wl, Iw) -
             ob->mass * occ_dot(g, x);
    }
    return e;
}
