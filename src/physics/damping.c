/* damping.c - implicit joint damping solved in joint space instead of as ODE constraint rows.
 *
 * ODE's dense step costs the cube of its constraint rows; a damping row per damped joint axis
 * nearly doubles them. Joints whose explicit damping would be inaccurate or unstable (h c / I
 * above occ_sim_def.explicit_damping_limit) form trees; the others are damped explicitly
 * (joints.c). For each tree, with its joint-space inertia M (composite-rigid-body method about
 * a reference point O, at the poses predicted to the end of the step, which carries the
 * velocity-product terms to O(h^2)), the end-of-step joint velocities x of implicit Euler solve
 *     (M + h D) x = S^T sum over the subtree of (momentum - momentum with the base + h wrench),
 * with D the damping coefficients and S the joint motion vectors; the damping forces -D x are
 * then applied explicitly and ODE integrates the step. M is factorised as L^T D L along the
 * tree (Featherstone, Rigid Body Dynamics Algorithms, 2008, section 6.5), without fill-in,
 * stored packed along each DOF's ancestors. What the prediction leaves out (constraint
 * stabilisation, gyroscopic terms, a free base's own acceleration, the hinge stops) is taken
 * out after ODE's step by the correction of sim_damping_correct. The muscles' velocity terms
 * join the same solve (muscle_damping.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "physics/sim_internal.h"

static int joint_has_tree_damping(const occ_joint *jt)
{
    switch (jt->kind) {
    case OCC_JOINTKIND_REVOLUTE:
    case OCC_JOINTKIND_CONTINUOUS:
    case OCC_JOINTKIND_PRISMATIC:
    case OCC_JOINTKIND_SPHERICAL:
    case OCC_JOINTKIND_BUSHING:
        return 1;
    default:
        return 0;
    }
}

void sim_damping_free(damping_tree *t)
{
    free(t->joint_dof);
    free(t->joint_explicit);
    free(t->stiff);
    free(t->kind);
    free(t->cluster);
    free(t->up);
    free(t->dof_body);
    free(t->dof_parent);
    free(t->dof_joint);
    free(t->dof_rot);
    free(t->dof_axis);
    free(t->D);
    free(t->s);
    free(t->Lp);
    free(t->diag);
    free(t->x);
    free(t->anc);
    free(t->anc_first);
    free(t->anc_chain);
    free(t->body_inertia);
    free(t->pose);
    free(t->x_pred);
    free(t->r);
    free(t->u_now);
    free(t->mJu);
    free(t->mb);
    free(t->mJ);
    free(t->mnz);
    free(t->mnz_first);
    free(t->mtouch);
    free(t->mtouch_first);
    free(t->mW);
    free(t->base);
    free(t->last_dof);
    free(t->inert);
    free(t->W);
    damping_tree empty = {0};
    *t = empty;
}

/* DOFs of joint j: its coordinates as tree mobilities (a 6-DOF joint: 3 rotations, 3 translations). */
static int joint_mobilities(const occ_joint *jt) { return jt->kind == OCC_JOINTKIND_FIXED ? 0 : jt->n_dof; }

/* Mass, first moment and inertia tensor about O (13 numbers) of body b with COM c and axes R. */
static void body_inertia_about(const damping_tree *t, int b, const double c[3], const double R[9],
                               const double O[3], double ci[13], double Iw[9])
{
    const double *Ib = t->body_inertia + 10 * b + 1;
    double RI[9], r[3], rr = 0, mass = t->body_inertia[10 * b];
    occ_mat_mul(R, Ib, RI);
    occ_mat_mult(RI, R, Iw);
    for (int i = 0; i < 3; i++) r[i] = c[i] - O[i], rr += r[i] * r[i];
    ci[0] = mass;
    for (int i = 0; i < 3; i++) ci[1 + i] = mass * r[i];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) ci[4 + 3 * i + k] = Iw[3 * i + k] + mass * ((i == k) * rr - r[i] * r[k]);
}

/* Moment of inertia of body b about the axis a through the point p (world, current pose). */
static double inertia_about(const occ_data *d, int b, const double p[3], const double a[3])
{
    double c[3], R[9], ci[13], Iw[9], Ja[3];
    body_frame(d, b, c, R);
    body_inertia_about(&d->dt, b, c, R, p, ci, Iw);
    occ_mat_vec(ci + 4, a, Ja);
    return occ_dot(a, Ja);
}

/* A joint whose explicit damping would be inaccurate or unstable: h c / I above
 * def.explicit_damping_limit on an axis, with c its damping plus h times its largest tangent
 * stiffness (the implicit-stiffness term) plus the settling damping, and 1/I = 1/I_child +
 * 1/I_parent about the axis (translations: masses). */
static int joint_is_stiff(const occ_data *d, int j)
{
    const occ_joint *jt = &d->model->joints[j];
    const double h = d->def.step;
    if (!joint_has_tree_damping(jt) || jt->n_laws == 0) return 0;
    double pp[3], Rp[9], RJ[9], pc[3], Rc[9];
    link_pose(d, jt->parent, pp, Rp);
    occ_mat_mul(Rp, jt->origin_rot, RJ);
    link_pose(d, jt->child, pc, Rc);
    for (int l = 0; l < jt->n_laws; l++) {
        const occ_passive_law *law = &jt->laws[l];
        /* translations against the masses; a bushing's with their own damping only (no
         * settling damping), as sim_apply_passive applies them */
        int bushing_translation = law->dof >= 3;
        int translation = jt->kind == OCC_JOINTKIND_PRISMATIC || bushing_translation;
        double c = law->damping + (bushing_translation ? 0 : d->extra_damping) +
                   (d->def.implicit_stiffness ? h * law->max_stiffness : 0);
        double a[3], inv = 0;
        if (jt->n_dof == 1) occ_mat_vec(RJ, jt->axis, a);
        else for (int i = 0; i < 3; i++) a[i] = RJ[3 * i + law->dof % 3];
        int ends[2] = {jt->child, jt->parent};
        for (int e = 0; e < 2; e++) {
            if (!sim_is_free(d, ends[e])) continue;
            double mass = d->dt.body_inertia[10 * ends[e]];
            inv += translation ? 1 / mass : 1 / inertia_about(d, ends[e], pc, a);
        }
        if (!(h * c * inv <= d->def.explicit_damping_limit)) return 1;
    }
    return 0;
}

enum { NONE, ROOT, STIFF, FIXED }; /* how a body belongs to a tree (damping_tree.kind) */

/* Which joints are stiff (joint-space) and which explicit; each body's rigid cluster; the
 * trees' members in body order (parents first, so that every DOF's parent has a smaller
 * index): through a stiff joint, as a tree's free root, or fixed to a member. A tree hangs
 * from the rigid cluster (bodies joined by fixed joints) of its first stiff joint's parent: a
 * free cluster is the tree's root with 6 DOFs, a kinematic parent its prescribed base.
 * Returns the number of DOFs. */
static int mark_members(occ_data *d)
{
    const occ_model *m = d->model;
    damping_tree *t = &d->dt;
    int n = 0;
    for (int j = 0; j < m->n_joints; j++) {
        const occ_joint *jt = &m->joints[j];
        t->joint_dof[j] = -1;
        if (!sim_is_free(d, jt->child)) continue;
        t->stiff[j] = (unsigned char)joint_is_stiff(d, j);
        t->joint_explicit[j] = (unsigned char)(!t->stiff[j] && joint_has_tree_damping(jt));
    }
    for (int b = 0; b < m->n_bodies; b++) {
        int j = m->bodies[b].parent_joint, p = j >= 0 ? m->joints[j].parent : -1;
        t->cluster[b] = j >= 0 && m->joints[j].kind == OCC_JOINTKIND_FIXED && sim_is_free(d, p) ? t->cluster[p] : b;
    }
    for (int j = 0; j < m->n_joints; j++)
        if (t->stiff[j] && sim_is_free(d, m->joints[j].parent)) t->kind[t->cluster[m->joints[j].parent]] = ROOT;
    for (int b = 0; b < m->n_bodies; b++) {
        int j = m->bodies[b].parent_joint, p = j >= 0 ? m->joints[j].parent : -1;
        int root = t->kind[b] == ROOT;
        t->kind[b] = NONE;
        t->base[b] = -2;
        if (!sim_is_free(d, b)) continue;
        if (j >= 0 && t->stiff[j]) {
            t->kind[b] = STIFF;
            n += joint_mobilities(&m->joints[j]);
            t->base[b] = t->base[p] == -2 ? p : t->base[p]; /* a parent outside is kinematic */
        } else if (root) {
            t->kind[b] = ROOT;
            n += 6;
            t->base[b] = -1;
        } else if (j >= 0 && m->joints[j].kind == OCC_JOINTKIND_FIXED && t->base[p] != -2) {
            t->kind[b] = FIXED;
            t->base[b] = t->base[p];
        }
    }
    return n;
}

/* DOFs in body order: each member's, after its parent's. */
static void number_dofs(occ_data *d)
{
    const occ_model *m = d->model;
    damping_tree *t = &d->dt;
    int k = 0;
    for (int b = 0; b < m->n_bodies; b++) {
        int j = m->bodies[b].parent_joint, p = j >= 0 ? m->joints[j].parent : -1;
        int kind = t->kind[b];
        t->last_dof[b] = -1;
        t->up[b] = kind != NONE && kind != ROOT && p >= 0 && t->kind[p] != NONE ? p : -1;
        if (kind == NONE) continue;
        int prev = t->up[b] >= 0 ? t->last_dof[p] : -1;
        int count = kind == ROOT ? 6 : kind == STIFF ? joint_mobilities(&m->joints[j]) : 0;
        if (kind == STIFF && count > 0) t->joint_dof[j] = k;
        for (int i = 0; i < count; i++, k++) {
            t->dof_parent[k] = prev;
            t->dof_joint[k] = kind == ROOT ? -1 : j;
            t->dof_body[k] = b;
            /* a free root: translations first, then rotations about its COM */
            t->dof_rot[k] = kind == ROOT ? i >= 3 : i < 3 && m->joints[j].kind != OCC_JOINTKIND_PRISMATIC;
            t->dof_axis[k] = (unsigned char)(i % 3);
            prev = k;
        }
        t->last_dof[b] = prev;
    }
}

/* Each DOF's ancestors as one list (nearest first): the factorisation's loops run over
 * independent indices instead of chasing parents. */
static int ancestor_lists(occ_data *d)
{
    damping_tree *t = &d->dt;
    int n = t->n_dof, total = 0;
    for (int k = 0; k < n; k++) {
        t->anc_first[k] = total;
        for (int i = t->dof_parent[k]; i >= 0; i = t->dof_parent[i]) total++;
    }
    t->anc_first[n] = total;
    t->anc = malloc(sizeof(int) * (total ? (size_t)total : 1));
    t->Lp = malloc(sizeof(double) * (total ? (size_t)total : 1));
    t->anc_chain = malloc(n ? (size_t)n : 1);
    if (!t->anc || !t->Lp || !t->anc_chain) return sim_fail(d, "out of memory");
    for (int k = 0; k < n; k++) {
        int *a = t->anc + t->anc_first[k], len = 0;
        t->anc_chain[k] = 1;
        for (int i = t->dof_parent[k]; i >= 0; i = t->dof_parent[i], len++) {
            *a++ = i;
            t->anc_chain[k] &= i == k - 1 - len;
        }
    }
    return 0;
}

int sim_damping_layout(occ_data *d)
{
    const occ_model *m = d->model;
    damping_tree *t = &d->dt;
    int nb = m->n_bodies;
    sim_damping_free(t);
    for (int b = 0; b < nb; b++) {
        int j = m->bodies[b].parent_joint;
        if (j >= 0 && m->joints[j].parent >= b)
            return sim_fail(d, "joint-space damping: body '%s' comes before its parent", m->bodies[b].name);
    }
    size_t nbb = nb ? (size_t)nb : 1, njj = m->n_joints ? (size_t)m->n_joints : 1;
    t->joint_dof = malloc(sizeof(int) * njj);
    t->joint_explicit = calloc(njj, 1);
    t->stiff = calloc(njj, 1);
    t->kind = calloc(nbb, 1);
    t->base = malloc(sizeof(int) * nbb);
    t->last_dof = malloc(sizeof(int) * nbb);
    t->cluster = malloc(sizeof(int) * nbb);
    t->up = malloc(sizeof(int) * nbb);
    t->body_inertia = malloc(sizeof(double) * 10 * nbb);
    if (!t->joint_dof || !t->joint_explicit || !t->stiff || !t->kind || !t->base || !t->last_dof || !t->cluster ||
        !t->up || !t->body_inertia)
        return sim_fail(d, "out of memory");
    /* mass and inertia about the COM in link axes, per model body (a merged cluster's ODE body
     * holds their composite) */
    for (int b = 0; b < nb; b++) body_mass_params(&m->bodies[b], t->body_inertia + 10 * b);
    int n = mark_members(d);
    size_t nn = n ? (size_t)n : 1, nm = m->n_muscles ? (size_t)m->n_muscles : 1;
    t->dof_parent = malloc(sizeof(int) * nn);
    t->dof_joint = malloc(sizeof(int) * nn);
    t->dof_body = malloc(sizeof(int) * nn);
    t->dof_rot = malloc(nn);
    t->dof_axis = malloc(nn);
    t->D = calloc(nn, sizeof(double));
    t->s = malloc(sizeof(double) * 6 * nn);
    t->diag = malloc(sizeof(double) * nn);
    t->x = malloc(sizeof(double) * nn);
    t->x_pred = malloc(sizeof(double) * nn);
    t->r = malloc(sizeof(double) * nn);
    t->u_now = malloc(sizeof(double) * nn);
    t->anc_first = malloc(sizeof(int) * (nn + 1));
    t->mb = calloc(nm, sizeof(double));
    t->mJu = calloc(nm, sizeof(double));
    t->mW = malloc(sizeof(double) * 6 * nbb);
    t->pose = malloc(sizeof(double) * 12 * nbb);
    t->inert = malloc(sizeof(double) * 13 * nbb);
    t->W = malloc(sizeof(double) * 6 * nbb);
    if (!t->dof_parent || !t->dof_joint || !t->dof_body || !t->dof_rot || !t->dof_axis || !t->D || !t->s ||
        !t->diag || !t->x || !t->x_pred || !t->r || !t->u_now || !t->anc_first || !t->mb || !t->mJu || !t->mW ||
        !t->pose || !t->inert || !t->W)
        return sim_fail(d, "out of memory");
    t->n_dof = n;
    number_dofs(d);
    if (ancestor_lists(d)) return 1;
    return sim_muscle_damping_layout(d);
}

int sim_damping_refresh(occ_data *d) { return d->def.ode_damping_rows ? 0 : sim_damping_layout(d); }

/* Every body's pose at the end of the step to first order (c + h v, R + h [w] R): the joint
 * axes and inertias of the end of the step carry the velocity-product terms of the projection. */
static void predict_poses(occ_data *d, double h)
{
    const occ_model *m = d->model;
    damping_tree *t = &d->dt;
    for (int b = 0; b < m->n_bodies; b++) {
        double *c = t->pose + 12 * b, *R = c + 3, x[3], v[3], R0[9], W[9], WR[9];
        const dReal *w = dBodyGetAngularVel(d->body[b]);
        body_frame(d, b, x, R0);
        body_com_velocity(d, b, v);
        for (int i = 0; i < 3; i++) c[i] = x[i] + h * v[i];
        W[0] = 0, W[1] = -w[2], W[2] = w[1];
        W[3] = w[2], W[4] = 0, W[5] = -w[0];
        W[6] = -w[1], W[7] = w[0], W[8] = 0;
        occ_mat_mul(W, R0, WR);
        for (int i = 0; i < 9; i++) R[i] = R0[i] + h * WR[i];
    }
}

/* Link frame origin of body b at its predicted pose. */
static void predicted_origin(const occ_data *d, int b, double p[3])
{
    const double *c = d->dt.pose + 12 * b;
    double off[3];
    occ_mat_vec(c + 3, d->model->bodies[b].com, off);
    for (int i = 0; i < 3; i++) p[i] = c[i] - off[i];
}

/* Motion vectors of every DOF at the predicted poses: (axis, velocity of O) in the world. */
static void motion_vectors(occ_data *d, const double O[3])
{
    const occ_model *m = d->model;
    damping_tree *t = &d->dt;
    double RJ[9], p[3];
    for (int k = 0; k < t->n_dof; k++) {
        int j = t->dof_joint[k];
        double *s = t->s + 6 * k, a[3];
        if (j < 0) {
            /* free root: world axes, rotations about its COM */
            for (int i = 0; i < 3; i++) a[i] = i == t->dof_axis[k], p[i] = t->pose[12 * t->dof_body[k] + i];
        } else {
            const occ_joint *jt = &m->joints[j];
            if (k == 0 || t->dof_joint[k - 1] != j) {
                /* once per joint: its frame and centre (the child origin) */
                occ_mat_mul(t->pose + 12 * jt->parent + 3, jt->origin_rot, RJ);
                predicted_origin(d, jt->child, p);
            }
            if (jt->n_dof == 1) {
                occ_mat_vec(RJ, jt->axis, a);
            } else {
                for (int i = 0; i < 3; i++) a[i] = RJ[3 * i + t->dof_axis[k]];
            }
        }
        if (t->dof_rot[k]) {
            double r[3];
            for (int i = 0; i < 3; i++) r[i] = p[i] - O[i];
            s[0] = a[0], s[1] = a[1], s[2] = a[2];
            occ_cross(r, a, s + 3);
        } else {
            s[0] = s[1] = s[2] = 0;
            s[3] = a[0], s[4] = a[1], s[5] = a[2];
        }
    }
}

static void inertia_times(const double *ci, const double *s, double F[6]);

/* The force and torque ODE has accumulated on body b's ODE body, about b's COM: counted once,
 * on the cluster's top, zero on the other members of a merged cluster. */
static void applied_wrench(const occ_data *d, int b, const double c[3], double f[3], double tq[3])
{
    dBodyID id = d->body[b];
    f[0] = f[1] = f[2] = tq[0] = tq[1] = tq[2] = 0;
    if (d->owner[b] != b) return;
    vec_copy(f, dBodyGetForce(id));
    vec_copy(tq, dBodyGetTorque(id));
    if (!d->merged[b]) return;
    const dReal *x = dBodyGetPosition(id);
    double r[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]}, rf[3];
    occ_cross(r, f, rf);
    for (int i = 0; i < 3; i++) tq[i] += rf[i];
}

/* Per body about O, summed over subtrees: the composite inertia at the predicted poses, and
 * W = momentum now + h * applied wrench (gravity included) - momentum at the end of the step
 * of the body moving rigidly with its base (the base's motion is prescribed). Then
 * S^T W = M x at the end of the step, the velocity-product terms to O(h^2). The members of a
 * merged cluster count as the bodies they are: their own mass, COM and COM velocity. */
static void subtree_sums(occ_data *d, const double O[3], double h)
{
    const occ_model *m = d->model;
    damping_tree *t = &d->dt;
    const double *g = d->def.gravity;
    for (int b = 0; b < m->n_bodies; b++) {
        if (t->base[b] == -2) continue;
        double *ci = t->inert + 13 * b, *W = t->W + 6 * b, ci_now[13], Iw[9];
        dBodyID id = d->body[b];
        double x[3], v[3], R[9], f[3], tq[3];
        body_frame(d, b, x, R);
        body_com_velocity(d, b, v);
        const dReal *w = dBodyGetAngularVel(id);
        body_inertia_about(t, b, x, R, O, ci_now, Iw);
        double mass = ci_now[0], r[3] = {ci_now[1] / mass, ci_now[2] / mass, ci_now[3] / mass};
        applied_wrench(d, b, x, f, tq);
        double P[3], L[3], F[3], rP[3], rF[3];
        int gmode = dBodyGetGravityMode(id);
        for (int i = 0; i < 3; i++) P[i] = mass * v[i], F[i] = f[i] + (gmode ? mass * g[i] : 0);
        occ_mat_vec(Iw, w, L);
        occ_cross(r, P, rP);
        occ_cross(r, F, rF);
        for (int i = 0; i < 3; i++) {
            W[i] = L[i] + rP[i] + h * (tq[i] + rF[i]);
            W[3 + i] = P[i] + h * F[i];
        }
        body_inertia_about(t, b, t->pose + 12 * b, t->pose + 12 * b + 3, O, ci, Iw);
        int base = t->base[b];
        if (base >= 0) {
            /* the base's twist about O: (w, v of the base point at O) */
            const dReal *xb = dBodyGetPosition(d->body[base]);
            const dReal *vb = dBodyGetLinearVel(d->body[base]), *wb = dBodyGetAngularVel(d->body[base]);
            double V[6], rb[3], wr[3], Hb[6];
            for (int i = 0; i < 3; i++) rb[i] = O[i] - xb[i];
            occ_cross(wb, rb, wr);
            for (int i = 0; i < 3; i++) V[i] = wb[i], V[3 + i] = vb[i] + wr[i];
            inertia_times(ci, V, Hb);
            for (int i = 0; i < 6; i++) W[i] -= Hb[i];
        }
    }
    /* children before parents: add each body's sums to its parent in the same tree */
    for (int b = m->n_bodies - 1; b >= 0; b--) {
        int p = t->up[b];
        if (p < 0) continue;
        for (int i = 0; i < 13; i++) t->inert[13 * p + i] += t->inert[13 * b + i];
        for (int i = 0; i < 6; i++) t->W[6 * p + i] += t->W[6 * b + i];
    }
}

static double pair(const double *s, const double *F)
{
    return s[0] * F[0] + s[1] * F[1] + s[2] * F[2] + s[3] * F[3] + s[4] * F[4] + s[5] * F[5];
}

/* Spatial momentum (angular about O, linear) of composite inertia ci moving with twist s. */
static void inertia_times(const double *ci, const double *s, double F[6])
{
    double m = ci[0], hv[3], hw[3];
    const double *hm = ci + 1, *J = ci + 4, *w = s, *v = s + 3;
    occ_cross(hm, v, hv);
    occ_cross(hm, w, hw);
    for (int i = 0; i < 3; i++) {
        F[i] = J[3 * i] * w[0] + J[3 * i + 1] * w[1] + J[3 * i + 2] * w[2] + hv[i];
        F[3 + i] = m * v[i] - hw[i];
    }
}

/* The body whose subtree a DOF moves. */
static int dof_body(const occ_data *d, int k) { return d->dt.dof_body[k]; }

/* M + h D by the composite-rigid-body method, packed per DOF along its ancestors (row k:
 * Lp[anc_first[k] + q] is the entry at ancestor anc[anc_first[k] + q]; diag[k] the diagonal). */
static void assemble(occ_data *d, double h)
{
    damping_tree *t = &d->dt;
    int n = t->n_dof;
    double *Lp = t->Lp, *diag = t->diag;
    for (int k = 0; k < n; k++) {
        double F[6];
        inertia_times(t->inert + 13 * dof_body(d, k), t->s + 6 * k, F);
        diag[k] = pair(t->s + 6 * k, F) + h * t->D[k];
        for (int q = t->anc_first[k]; q < t->anc_first[k + 1]; q++) Lp[q] = pair(t->s + 6 * t->anc[q], F);
    }
}

/* The packed matrix factorised in place as L^T D L; returns 0 when a pivot is not positive. */
static int factorise(damping_tree *t)
{
    int n = t->n_dof;
    double *Lp = t->Lp, *diag = t->diag;
    /* the ancestors of the p-th ancestor i of k are the tail of k's list after p: row i's
     * entries line up with row k's, and the update is one contiguous loop */
    for (int k = n - 1; k >= 0; k--) {
        double hkk = diag[k];
        if (!(hkk > 0)) return 0;
        double inv = 1 / hkk;
        double *restrict Rk = Lp + t->anc_first[k];
        const int *A = t->anc + t->anc_first[k];
        int len = t->anc_first[k + 1] - t->anc_first[k];
        for (int p = 0; p < len; p++) {
            int i = A[p];
            double a = Rk[p] * inv;
            double *restrict Ri = Lp + t->anc_first[i] - (p + 1);
            diag[i] -= a * Rk[p];
            for (int q = p + 1; q < len; q++) Ri[q] -= a * Rk[q];
            Rk[p] = a;
        }
    }
    return 1;
}

/* x = (L^T D L)^-1 x in place. */
static void solve(damping_tree *t)
{
    int n = t->n_dof;
    const double *Lp = t->Lp;
    const int *A = t->anc;
    double *x = t->x;
    /* along a chain the ancestors k-1, k-2, ... are consecutive: no index loads */
    for (int k = n - 1; k >= 0; k--) {
        int q0 = t->anc_first[k], len = t->anc_first[k + 1] - q0;
        double xk = x[k];
        if (t->anc_chain[k]) {
            for (int q = 0; q < len; q++) x[k - 1 - q] -= Lp[q0 + q] * xk;
        } else {
            for (int q = 0; q < len; q++) x[A[q0 + q]] -= Lp[q0 + q] * xk;
        }
    }
    for (int k = 0; k < n; k++) {
        int q0 = t->anc_first[k], len = t->anc_first[k + 1] - q0;
        double sum = x[k] / t->diag[k];
        if (t->anc_chain[k]) {
            for (int q = 0; q < len; q++) sum -= Lp[q0 + q] * x[k - 1 - q];
        } else {
            for (int q = 0; q < len; q++) sum -= Lp[q0 + q] * x[A[q0 + q]];
        }
        x[k] = sum;
    }
}

int sim_damping_apply(occ_data *d, double h)
{
    const occ_model *m = d->model;
    damping_tree *t = &d->dt;
    int n = t->n_dof, any = 0;
    for (int k = 0; k < n; k++) any |= t->D[k] > 0;
    int muscles = n > 0 && !d->def.muscles_off && m->n_muscles > 0;
    t->applied = 0;
    if (!any && !muscles) return 0;
    double *O = t->O;
    vec_copy(O, dBodyGetPosition(d->body[dof_body(d, 0)]));
    predict_poses(d, h);
    motion_vectors(d, O);
    subtree_sums(d, O, h);
    assemble(d, h);
    if (muscles)
        for (int k = 0; k < n; k++) t->u_now[k] = sim_damping_rate(d, k);
    muscles = muscles && sim_muscle_damping_assemble(d, h);
    if (!any && !muscles) return 0;
    t->applied = 1;
    if (!factorise(t)) return sim_fail(d, "t = %.6f s: joint-space damping: singular inertia", d->time);
    for (int k = 0; k < n; k++) t->x[k] = pair(t->s + 6 * k, t->W + 6 * dof_body(d, k));
    if (muscles) sim_muscle_damping_rhs(d, h, t->x);
    solve(t);
    memcpy(t->x_pred, t->x, sizeof(double) * (size_t)n);
    if (muscles) sim_muscle_damping_apply(d, t->x);
    for (int k = 0; k < n; k++) {
        if (!(t->D[k] > 0)) continue;
        const occ_joint *jt = &m->joints[t->dof_joint[k]];
        const double *s = t->s + 6 * k;
        double f = -t->D[k] * t->x[k];
        dBodyID c = d->body[jt->child], p = d->body[jt->parent];
        int parent_free = sim_is_free(d, jt->parent);
        if (t->dof_rot[k]) {
            dBodyAddTorque(c, f * s[0], f * s[1], f * s[2]);
            if (parent_free) dBodyAddTorque(p, -f * s[0], -f * s[1], -f * s[2]);
        } else {
            /* both at one point, the child's COM: an internal pair, no couple */
            double x[3], Rc[9];
            body_frame(d, jt->child, x, Rc);
            dBodyAddForceAtPos(c, f * s[3], f * s[4], f * s[5], x[0], x[1], x[2]);
            if (parent_free) dBodyAddForceAtPos(p, -f * s[3], -f * s[4], -f * s[5], x[0], x[1], x[2]);
        }
    }
    return 0;
}

double sim_damping_rate(const occ_data *d, int k)
{
    const damping_tree *t = &d->dt;
    const double *s = t->s + 6 * k;
    if (t->dof_joint[k] < 0) {
        /* a free root: its COM velocity and its angular velocity */
        int b = t->dof_body[k];
        double v[3];
        if (t->dof_rot[k]) vec_copy(v, dBodyGetAngularVel(d->body[b]));
        else body_com_velocity(d, b, v);
        const double *a = t->dof_rot[k] ? s : s + 3;
        return a[0] * v[0] + a[1] * v[1] + a[2] * v[2];
    }
    const occ_joint *jt = &d->model->joints[t->dof_joint[k]];
    dBodyID c = d->body[jt->child], p = d->body[jt->parent];
    if (t->dof_rot[k]) {
        const dReal *wc = dBodyGetAngularVel(c), *wp = dBodyGetAngularVel(p);
        return s[0] * (wc[0] - wp[0]) + s[1] * (wc[1] - wp[1]) + s[2] * (wc[2] - wp[2]);
    }
    double o[3];
    dVector3 vc, vp;
    predicted_origin(d, jt->child, o);
    dBodyGetPointVel(c, o[0], o[1], o[2], vc);
    dBodyGetPointVel(p, o[0], o[1], o[2], vp);
    return s[3] * (vc[0] - vp[0]) + s[4] * (vc[1] - vp[1]) + s[5] * (vc[2] - vp[2]);
}

void sim_damping_correct(occ_data *d, double h)
{
    const occ_model *m = d->model;
    damping_tree *t = &d->dt;
    int n = t->n_dof;
    if (!t->applied) return;
    /* the damping used the predicted rate x; forces the prediction left out (constraint
     * stabilisation, gyroscopic terms) moved the joints to u instead. With K the implicit
     * damping (D and the muscles' b J J^T), implicit Euler would have given
     * u - (M + h K)^-1 h K (u - x): correct the velocities, and the positions by h times that
     * change, as if the step had been taken with it */
    for (int k = 0; k < n; k++) t->r[k] = sim_damping_rate(d, k) - t->x_pred[k];
    for (int k = 0; k < n; k++) t->x[k] = t->D[k] * t->r[k];
    if (!d->def.muscles_off) sim_muscle_damping_times(d, t->r, t->x);
    for (int k = 0; k < n; k++) t->x[k] *= -h;
    solve(t);
    for (int b = 0; b < m->n_bodies; b++) {
        double *V = t->W + 6 * b; /* reused: the body's twist change about O */
        if (t->base[b] == -2) continue;
        int p = t->up[b];
        for (int i = 0; i < 6; i++) V[i] = p >= 0 ? t->W[6 * p + i] : 0;
        for (int k = t->last_dof[b]; k >= 0 && dof_body(d, k) == b; k = t->dof_parent[k])
            for (int i = 0; i < 6; i++) V[i] += t->s[6 * k + i] * t->x[k];
        /* a merged cluster's members share its top's twist change: applied once, to the ODE body */
        if (d->owner[b] != b) continue;
        dBodyID id = d->body[b];
        const dReal *x = dBodyGetPosition(id), *v = dBodyGetLinearVel(id), *w = dBodyGetAngularVel(id);
        const dReal *q = dBodyGetQuaternion(id);
        double r[3], wr[3], dv[3];
        for (int i = 0; i < 3; i++) r[i] = x[i] - t->O[i];
        occ_cross(V, r, wr);
        for (int i = 0; i < 3; i++) dv[i] = V[3 + i] + wr[i];
        dBodySetLinearVel(id, v[0] + dv[0], v[1] + dv[1], v[2] + dv[2]);
        dBodySetAngularVel(id, w[0] + V[0], w[1] + V[1], w[2] + V[2]);
        dBodySetPosition(id, x[0] + h * dv[0], x[1] + h * dv[1], x[2] + h * dv[2]);
        /* q += h/2 (0, dw) q, renormalised by ODE */
        const double *dw = V;
        dQuaternion qn = {q[0] - 0.5 * h * (dw[0] * q[1] + dw[1] * q[2] + dw[2] * q[3]),
                          q[1] + 0.5 * h * (dw[0] * q[0] + dw[1] * q[3] - dw[2] * q[2]),
                          q[2] + 0.5 * h * (dw[1] * q[0] + dw[2] * q[1] - dw[0] * q[3]),
                          q[3] + 0.5 * h * (dw[2] * q[0] + dw[0] * q[2] - dw[1] * q[1])};
        dBodySetQuaternion(id, qn);
    }
}
