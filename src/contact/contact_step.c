/* contact_step.c - the contact force producer: pose the collision objects, detect, and turn
 * each colliding geom pair into one patch with a normal and a friction force (docs/contact.md
 * sections 1-4). No allocation. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "contact/contact_internal.h"
#include "math/rot.h"
#include "physics/ode_guard.h"

static double profile_clock(const occ_contact_set *s)
{
    if (!s->profile) return 0;
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void pose_slots(occ_contact_set *s)
{
    for (int i = 0; i < s->n_slots; i++) {
        contact_shape *sh = &s->slots[i].shape;
        occ_data_geom_pose(s->data, s->slots[i].geom, sh->pos, sh->rot);
        if (s->backend == OCC_CONTACT_BULLET)
            contact_bullet_pose(s->bullet, i, sh->pos, sh->rot);
        else
            contact_ode_pose(s->ode, i, sh->pos, sh->rot);
        if (s->slots[i].needs_world) contact_area_place(sh);
    }
}

/* Deepest first, then by position: an order that does not depend on the back end's. */
static int point_before(const contact_point *a, const contact_point *b)
{
    if (a->depth != b->depth) return a->depth > b->depth;
    for (int k = 0; k < 3; k++)
        if (a->pos[k] != b->pos[k]) return a->pos[k] < b->pos[k];
    return 0;
}

/* Keeps the penetrating points of each candidate, sorted (insertion sort: at most
 * CONTACT_MAX_POINTS, and qsort may allocate). */
static void detect(occ_contact_set *s)
{
    if (s->backend == OCC_CONTACT_BULLET)
        contact_bullet_collide(s->bullet, s->points, s->n_points);
    else
        contact_ode_collide(s->ode, s->points, s->n_points);
    for (int c = 0; c < s->n_candidates; c++) {
        contact_point *p = s->cand[c].points;
        int n = 0;
        for (int i = 0; i < s->n_points[c]; i++)
            if (p[i].depth > 0 && isfinite(p[i].depth)) p[n++] = p[i];
        for (int i = 1; i < n; i++)
            for (int j = i; j > 0 && point_before(&p[j], &p[j - 1]); j--) {
                contact_point t = p[j];
                p[j] = p[j - 1];
                p[j - 1] = t;
            }
        s->cand[c].n_points = n;
    }
}

/* World point <-> the frame of a slot's geom, and the link frame of its body. */
static void to_geom(const contact_shape *sh, const double p[3], double local[3])
{
    double r[3] = {p[0] - sh->pos[0], p[1] - sh->pos[1], p[2] - sh->pos[2]};
    occ_mat_tvec(sh->rot, r, local);
}

static void from_geom(const contact_shape *sh, const double local[3], double p[3])
{
    occ_mat_vec(sh->rot, local, p);
    for (int k = 0; k < 3; k++) p[k] += sh->pos[k];
}

/* The motion of a body, read from the data at the first use in this detection. */
static const contact_motion *body_motion(occ_contact_set *s, int body)
{
    contact_motion *m = &s->motion[body];
    if (m->detection != s->detection) {
        occ_kinematics k;
        occ_data_point_kinematics(s->data, body, s->model->bodies[body].com, &k);
        for (int i = 0; i < 3; i++) m->com[i] = k.pos[i], m->vel[i] = k.vel[i], m->angvel[i] = k.angvel[i];
        m->detection = s->detection;
    }
    return m;
}

/* The velocity of the body's material point at world position p. */
static void point_velocity(const contact_motion *m, const double p[3], double v[3])
{
    const double *w = m->angvel;
    double r[3] = {p[0] - m->com[0], p[1] - m->com[1], p[2] - m->com[2]};
    v[0] = m->vel[0] + w[1] * r[2] - w[2] * r[1];
    v[1] = m->vel[1] + w[2] * r[0] - w[0] * r[2];
    v[2] = m->vel[2] + w[0] * r[1] - w[1] * r[0];
}

/* The patch of a candidate: depth-weighted normal and centre, and the sum of the depths. */
static void patch_geometry(const contact_candidate *c, double n[3], double cop[3], double *weight_sum)
{
    double sum = 0;
    for (int k = 0; k < 3; k++) n[k] = cop[k] = 0;
    for (int i = 0; i < c->n_points; i++) {
        const contact_point *p = &c->points[i];
        sum += p->depth;
        for (int k = 0; k < 3; k++) {
            n[k] += p->depth * p->normal[k];
            cop[k] += p->depth * p->pos[k];
        }
    }
    double len = sqrt(occ_dot(n, n));
    for (int k = 0; k < 3; k++) {
        n[k] = len > 1e-12 * sum ? n[k] / len : c->points[0].normal[k];
        cop[k] /= sum;
    }
    *weight_sum = sum;
}

static void clear_outputs(contact_candidate *c)
{
    for (int k = 0; k < 3; k++) c->force[k] = c->cop[k] = 0;
    c->normal_force = c->penetration = 0;
}

/* Friction of a touching patch: the stick spring between the anchors, slipping at mu N. */
static void patch_friction(const occ_contact_law_def *law, const contact_candidate *c, contact_state *st,
                           const contact_shape *a, const contact_shape *b, const double n[3], const double cop[3],
                           const double v_rel[3], double N, double Ft[3])
{
    double wa[3], wb[3], s[3], vt[3];
    from_geom(a, st->anchor_a, wa);
    from_geom(b, st->anchor_b, wb);
    for (int k = 0; k < 3; k++) s[k] = wa[k] - wb[k];
    double sn = occ_dot(s, n), vn = occ_dot(v_rel, n);
    for (int k = 0; k < 3; k++) {
        s[k] -= sn * n[k];
        vt[k] = v_rel[k] - vn * n[k];
    }
    if (contact_friction(law->friction, law->stick_stiffness, c->stick_damping, N, s, vt, Ft)) {
        /* slipped: the anchors move so that the spring holds exactly mu N */
        double shifted[3] = {cop[0] + s[0], cop[1] + s[1], cop[2] + s[2]};
        to_geom(b, cop, st->anchor_b);
        to_geom(a, shifted, st->anchor_a);
    }
}

/* Normal forces of the points: each carries its depth share of the elastic patch force plus
 * the damping of its own penetration rate (so rocking is damped too), clipped at 0. Returns
 * the total; fills the pressure centre. */
static double point_normal_forces(const contact_candidate *c, const contact_motion *a, const contact_motion *b,
                                  const double n[3], double elastic, double damping, double sum, double *N,
                                  double cop[3])
{
    double total = 0;
    for (int k = 0; k < 3; k++) cop[k] = 0;
    for (int i = 0; i < c->n_points; i++) {
        const contact_point *p = &c->points[i];
        double va[3], vb[3], dv[3], w = p->depth / sum;
        point_velocity(a, p->pos, va);
        point_velocity(b, p->pos, vb);
        for (int k = 0; k < 3; k++) dv[k] = va[k] - vb[k];
        N[i] = w * (elastic - damping * occ_dot(n, dv));
        if (!(N[i] > 0)) N[i] = 0; /* contact never pulls */
        total += N[i];
        for (int k = 0; k < 3; k++) cop[k] += N[i] * p->pos[k];
    }
    for (int k = 0; k < 3; k++) cop[k] = total > 0 ? cop[k] / total : c->points[0].pos[k];
    return total;
}

static void candidate_compute(occ_contact_set *s, contact_candidate *c, int commit)
{
    if (c->n_points == 0) {
        clear_outputs(c);
        if (commit) memset(&c->state, 0, sizeof c->state);
        return;
    }
    const occ_contact_law_def *law = &s->laws[s->pairs[c->pair].law];
    const contact_shape *a = &s->slots[c->slot_a].shape, *b = &s->slots[c->slot_b].shape;
    contact_state trial = c->state, *st = commit ? &c->state : &trial;
    double n[3], centre[3], sum, va[3], vb[3], v_rel[3], N[CONTACT_MAX_POINTS], cop[3];
    patch_geometry(c, n, centre, &sum);
    double depth = c->points[0].depth;
    if (!st->touching) { /* a new contact: no hysteresis yet, the stick anchors here */
        memset(st, 0, sizeof *st);
        st->touching = 1;
        to_geom(a, centre, st->anchor_a);
        to_geom(b, centre, st->anchor_b);
    }
    double area = law->model == OCC_CONTACT_STRESS ? contact_area(a, b, n, depth, c->points[0].pos) : 1;
    double elastic = contact_law_elastic(law, &st->hyst, depth) * area;
    const contact_motion *ma = body_motion(s, a->geom->body), *mb = body_motion(s, b->geom->body);
    double total = point_normal_forces(c, ma, mb, n, elastic, law->damping * area, sum, N, cop);
    double Ft[3] = {0, 0, 0};
    if (law->friction > 0) {
        point_velocity(ma, centre, va);
        point_velocity(mb, centre, vb);
        for (int k = 0; k < 3; k++) v_rel[k] = va[k] - vb[k];
        patch_friction(law, c, st, a, b, n, centre, v_rel, total, Ft);
    }
    for (int k = 0; k < 3; k++) {
        c->force[k] = total * n[k] + Ft[k];
        c->cop[k] = cop[k];
    }
    c->normal_force = total;
    c->penetration = depth;
    if (!commit) return;
    /* each point takes its normal force and its share of the friction */
    for (int i = 0; i < c->n_points; i++) {
        double share = total > 0 ? N[i] / total : 0, fa[3], fb[3];
        for (int k = 0; k < 3; k++) fa[k] = N[i] * n[k] + share * Ft[k], fb[k] = -fa[k];
        occ_data_apply_force(s->data, a->geom->body, c->points[i].pos, fa);
        occ_data_apply_force(s->data, b->geom->body, c->points[i].pos, fb);
    }
}

/* Pair outputs: sums over its candidates, the centre of pressure weighted by normal force. */
static void pair_outputs(occ_contact_set *s, contact_pair *p)
{
    occ_contact_out *o = &p->out;
    memset(o, 0, sizeof *o);
    for (int i = p->first; i < p->first + p->n; i++) {
        const contact_candidate *c = &s->cand[i];
        for (int k = 0; k < 3; k++) {
            o->force[k] += c->force[k];
            o->cop[k] += c->normal_force * c->cop[k];
        }
        o->normal_force += c->normal_force;
        o->penetration = fmax(o->penetration, c->penetration);
        o->n_points += c->n_points;
    }
    for (int k = 0; k < 3; k++) o->cop[k] = o->normal_force > 0 ? o->cop[k] / o->normal_force : 0;
}

void contact_compute(occ_contact_set *s, int commit)
{
    double t0 = profile_clock(s);
    s->detection++;
    pose_slots(s);
    detect(s);
    double t1 = profile_clock(s);
    for (int c = 0; c < s->n_candidates; c++) candidate_compute(s, &s->cand[c], commit);
    for (int p = 0; p < s->n_pairs; p++) pair_outputs(s, &s->pairs[p]);
    if (s->profile && commit) {
        s->prof.collision += t1 - t0;
        s->prof.forces += profile_clock(s) - t1;
        s->prof.steps++;
    }
}

void contact_producer(const occ_model *model, occ_data *data, void *user) { contact_compute(user, 1); }

int occ_contact_evaluate(occ_contact_set *s, char *err, size_t errlen)
{
    occ_ode_init();
    occ_ode_trap trap;
    if (OCC_ODE_ARM(&trap)) {
        contact_compute(s, 0);
        occ_ode_disarm(&trap);
        return 0;
    }
    occ_ode_disarm(&trap);
    snprintf(err, errlen, "contact: collision detection failed: %s", trap.message);
    return 1;
}
