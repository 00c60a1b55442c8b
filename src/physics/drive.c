/* drive.c - kinematically driven bodies: placed exactly on their prescribed motion. */
#include <string.h>

#include "physics/motion.h"
#include "physics/sim_internal.h"

/* Body b follows `motion` about the world point pivot0 (its pose now is the motion's zero);
 * moves: its ODE body is placed from this record. */
static void drive_about(occ_data *d, int b, const occ_motion *motion, const double pivot0[3], int moves)
{
    driven_body *db = &d->driven[b];
    db->motion = *motion;
    db->active = 1;
    db->moves_body = moves;
    vec_copy(db->pivot0, pivot0);
    body_frame(d, b, db->com0, db->rot0);
    dBodySetKinematic(d->body[b]);
}

int occ_data_drive(occ_data *d, int body, const occ_motion *motion)
{
    const occ_model *m = d->model;
    if (body < 0 || body >= m->n_bodies) return sim_fail(d, "driven body index %d out of range", body);
    if (d->welded[body])
        return sim_fail(d, "body '%s' is fixed to the root '%s': drive the root", m->bodies[body].name,
                        m->bodies[m->root].name);
    /* one motion per merged cluster: a second member's would silently replace the first's */
    for (int b = 0; b < m->n_bodies; b++)
        if (b != body && d->owner[b] == d->owner[body] && d->driven[b].active && d->driven[b].moves_body)
            return sim_fail(d, "body '%s' is fixed to the driven body '%s' (one rigid body, merge_fixed): drive one of them",
                            m->bodies[body].name, m->bodies[b].name);
    double p[3], R[9], pivot0[3];
    link_pose(d, body, p, R);
    occ_mat_vec(R, motion->pivot, pivot0);
    for (int i = 0; i < 3; i++) pivot0[i] += p[i];
    /* a merged cluster moves as one rigid body with its driven member, the others of it along
     * (their accelerations are their own) */
    for (int b = 0; b < m->n_bodies; b++)
        if (d->owner[b] == d->owner[body]) drive_about(d, b, motion, pivot0, b == body);
    /* what is welded to the root moves as one rigid body with it */
    for (int b = 0; body == m->root && b < m->n_bodies; b++)
        if (d->welded[b]) drive_about(d, b, motion, pivot0, 1);
    /* before the first step the root goes to its motion at t = 0 at once (a constant tilt is
     * there when the controllers take their references), the others after it by their joint
     * coordinates */
    if (body != m->root || d->n_steps > 0) return sim_damping_refresh(d); /* one body fewer in it */
    for (int b = 0; b < m->n_bodies; b++)
        if (d->driven[b].active) sim_drive_exact(d, b, 0);
    sim_apply_posture(d);
    return sim_update_joints(d) || sim_start_muscles(d) || sim_damping_refresh(d);
}

/* Pose, velocity and acceleration of a driven body's COM at time t. */
/* The motion at t, from the data's two-entry memo when the same signals were just evaluated
 * at t: a root and the rig parts welded to it share one motion, and each step asks for t and
 * t + h, the next one for t + h again. */
static void motion_at(occ_data *d, const occ_motion *mo, double t, occ_motion_state *s)
{
    for (int k = 0; k < 2; k++) {
        const motion_memo *e = &d->motion_memo[k];
        if (e->valid && e->t == t && memcmp(e->dof, mo->dof, sizeof e->dof) == 0) {
            *s = e->s;
            return;
        }
    }
    occ_motion_eval(mo, t, s);
    motion_memo *e = &d->motion_memo[d->motion_memo_next];
    d->motion_memo_next ^= 1;
    e->valid = 1;
    e->t = t;
    memcpy(e->dof, mo->dof, sizeof e->dof);
    e->s = *s;
}

static void driven_state(occ_data *d, const driven_body *db, double t, double c[3], double R[9], double v[3],
                         double w[3], double a[3], double wd[3])
{
    occ_motion_state s;
    motion_at(d, &db->motion, t, &s);
    double r0[3], r[3], wr[3], wwr[3], wdr[3];
    for (int i = 0; i < 3; i++) r0[i] = db->com0[i] - db->pivot0[i];
    occ_mat_vec(s.R, r0, r);
    occ_mat_mul(s.R, db->rot0, R);
    occ_cross(s.w, r, wr);
    occ_cross(s.w, wr, wwr);
    occ_cross(s.wd, r, wdr);
    for (int i = 0; i < 3; i++) {
        c[i] = db->pivot0[i] + s.d[i] + r[i];
        v[i] = s.dd[i] + wr[i];
        a[i] = s.ddd[i] + wdr[i] + wwr[i];
        w[i] = s.w[i];
        wd[i] = s.wd[i];
    }
}

/* Sets a driven body's pose at t and its velocity to the mean over [t, t + h], so that the
 * joint constraints see the displacement the body really makes during the step. */
void sim_drive_for_step(occ_data *d, int b, double t, double h)
{
    double c[3], R[9], c0[3], R0[9], c1[3], R1[9], v[3], w[3], a[3], wd[3], dR[9], rv[3];
    if (!d->driven[b].moves_body) return;
    /* the ODE body's origin and axes (a merged cluster's COM) at both ends */
    driven_state(d, &d->driven[b], t, c, R, v, w, a, wd);
    ode_pose_for(d, b, c, R, c0, R0);
    driven_state(d, &d->driven[b], t + h, c, R, v, w, a, wd);
    ode_pose_for(d, b, c, R, c1, R1);
    dBodySetPosition(d->body[b], c0[0], c0[1], c0[2]);
    set_rotation(d->body[b], R0);
    occ_mat_mult(R1, R0, dR);
    occ_mat_to_rotvec(dR, rv);
    dBodySetLinearVel(d->body[b], (c1[0] - c0[0]) / h, (c1[1] - c0[1]) / h, (c1[2] - c0[2]) / h);
    dBodySetAngularVel(d->body[b], rv[0] / h, rv[1] / h, rv[2] / h);
}

/* Sets a driven body exactly on its motion at t, with its analytic rates (a member of a merged
 * cluster that another member moves: its accelerations only). */
void sim_drive_exact(occ_data *d, int b, double t)
{
    double c[3], R[9], v[3], w[3], a[3], wd[3];
    driven_state(d, &d->driven[b], t, c, R, v, w, a, wd);
    if (d->driven[b].moves_body) set_body_state(d, b, c, R, v, w);
    memcpy(d->acc + 3 * b, a, sizeof a);
    memcpy(d->angacc + 3 * b, wd, sizeof wd);
}
