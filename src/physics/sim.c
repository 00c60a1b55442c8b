/* sim.c - occ_data creation, the step, loads, force producers, divergence; see sim.h. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "physics/ode_guard.h"
#include "physics/sim_internal.h"

occ_sim_def occ_sim_def_default(void)
{
    occ_sim_def d;
    memset(&d, 0, sizeof d);
    d.step = 1e-3;
    d.gravity[1] = -9.81;
    d.max_speed = 1e3;
    d.max_angular_speed = 1e4;
    d.implicit_stiffness = 1;
    d.explicit_damping_limit = 0.5;
    d.merge_fixed = 1;
    return d;
}

/* Marks the data failed with a formatted message; returns 1 for `return sim_fail(...)`. */
int sim_fail(occ_data *d, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    d->failed = 1;
    vsnprintf(d->error, sizeof d->error, fmt, ap);
    va_end(ap);
    return 1;
}

occ_data *occ_data_create(const occ_model *model, const occ_sim_def *def, char *err, size_t errlen)
{
    occ_sim_def dd = def ? *def : occ_sim_def_default();
    if (!(dd.step > 0) || !isfinite(dd.step)) {
        snprintf(err, errlen, "simulation step must be a positive number (got %g)", dd.step);
        return NULL;
    }
    for (int i = 0; i < 3; i++)
        if (!isfinite(dd.gravity[i])) {
            snprintf(err, errlen, "gravity must be finite");
            return NULL;
        }
    occ_data *d = calloc(1, sizeof *d);
    int nb = model->n_bodies, nj = model->n_joints ? model->n_joints : 1;
    if (d) d->model = model;
    if (d) {
        d->body = calloc(nb, sizeof *d->body);
        d->owner = calloc(nb, sizeof *d->owner);
        d->merged = calloc(nb, 1);
        d->off_rot = calloc(9 * (size_t)nb, sizeof(double));
        d->off_pos = calloc(3 * (size_t)nb, sizeof(double));
        d->constraint = calloc(nj, sizeof *d->constraint);
        d->damper = calloc(nj, sizeof *d->damper);
        d->driven = calloc(nb, sizeof *d->driven);
        d->welded = calloc(nb, 1);
        d->acc = calloc(3 * nb, sizeof(double));
        d->angacc = calloc(3 * nb, sizeof(double));
        d->v_prev = calloc(3 * nb, sizeof(double));
        d->w_prev = calloc(3 * nb, sizeof(double));
        d->q = calloc(6 * nj, sizeof(double));
        d->qd = calloc(6 * nj, sizeof(double));
        d->Q = calloc(6 * nj, sizeof(double));
        d->jc = calloc(nj, sizeof *d->jc);
        d->muscle = calloc(model->n_muscles ? model->n_muscles : 1, sizeof *d->muscle);
        d->via_first = calloc(model->n_muscles ? model->n_muscles : 1, sizeof *d->via_first);
        int n_via = 0;
        for (int i = 0; i < model->n_muscles; i++) n_via += model->muscles[i].n_via;
        d->via_pos = calloc(n_via ? 3 * (size_t)n_via : 1, sizeof *d->via_pos);
        d->via_dir = calloc(n_via ? 3 * (size_t)n_via : 1, sizeof *d->via_dir);
        for (int i = 0, k = 0; d->via_first && i < model->n_muscles; k += model->muscles[i++].n_via)
            d->via_first[i] = k;
        d->geom = calloc(model->n_geoms ? model->n_geoms : 1, sizeof *d->geom);
        d->mesh = calloc(model->n_geoms ? model->n_geoms : 1, sizeof *d->mesh);
    }
    if (!d || !d->body || !d->owner || !d->merged || !d->off_rot || !d->off_pos || !d->constraint || !d->damper || !d->driven || !d->welded || !d->acc || !d->angacc ||
        !d->v_prev || !d->w_prev || !d->q || !d->qd || !d->Q || !d->jc || !d->muscle || !d->via_pos || !d->via_dir ||
        !d->via_first || !d->geom || !d->mesh) {
        snprintf(err, errlen, "out of memory");
        occ_data_free(d);
        return NULL;
    }
    d->def = dd;
    /* rig parts fixed to a fixed or driven root move with it exactly: kinematic bodies, no joint rows */
    for (int b = 0; b < nb && !dd.free_base; b++) {
        int j = model->bodies[b].parent_joint;
        d->welded[b] = j >= 0 && model->joints[j].kind == OCC_JOINTKIND_FIXED &&
                       (model->joints[j].parent == model->root || d->welded[model->joints[j].parent]);
    }
    occ_ode_init();
    occ_ode_trap trap;
    if (OCC_ODE_ARM(&trap)) {
        d->world = dWorldCreate();
        dWorldSetGravity(d->world, dd.gravity[0], dd.gravity[1], dd.gravity[2]);
        dWorldSetERP(d->world, 0.2);
        dWorldSetCFM(d->world, 1e-10);
        sim_create_bodies(d);
        sim_create_geoms(d);
        for (int j = 0; j < model->n_joints; j++) {
            sim_create_joint(d, j);
            for (int k = 0; k < 6; k++) d->jc[j].c_set[k] = -1;
        }
        occ_ode_disarm(&trap);
    } else {
        occ_ode_disarm(&trap);
        snprintf(err, errlen, "%s: building the ODE world failed: %s", model->file, trap.message);
        occ_data_free(d);
        return NULL;
    }
    sim_update_joints(d); /* the zero configuration is never singular */
    if (sim_start_muscles(d) || sim_damping_refresh(d)) {
        snprintf(err, errlen, "%s", d->error);
        occ_data_free(d);
        return NULL;
    }
    return d;
}

void occ_data_free(occ_data *d)
{
    if (!d) return;
    if (d->space) dSpaceDestroy(d->space); /* destroys its geoms */
    for (int g = 0; d->mesh && d->model && g < d->model->n_geoms; g++)
        if (d->mesh[g]) dGeomTriMeshDataDestroy(d->mesh[g]);
    if (d->world) dWorldDestroy(d->world);
    sim_damping_free(&d->dt);
    free(d->body);
    free(d->owner);
    free(d->merged);
    free(d->off_rot);
    free(d->off_pos);
    free(d->constraint);
    free(d->damper);
    free(d->driven);
    free(d->welded);
    free(d->acc);
    free(d->angacc);
    free(d->v_prev);
    free(d->w_prev);
    free(d->q);
    free(d->qd);
    free(d->Q);
    free(d->jc);
    free(d->muscle);
    free(d->via_pos);
    free(d->via_dir);
    free(d->via_first);
    free(d->loads);
    free(d->producers);
    free(d->geom);
    free(d->mesh);
    free(d);
}

const char *occ_data_error(const occ_data *d) { return d->error; }

double occ_data_time(const occ_data *d) { return d->time; }

void occ_data_set_time(occ_data *d, double t)
{
    d->t0 = d->time = t;
    d->n_steps = 0;
}

const double *occ_data_gravity(const occ_data *d) { return d->def.gravity; }

int occ_data_add_load(occ_data *d, int body, const occ_load *load)
{
    if (body < 0 || body >= d->model->n_bodies) return sim_fail(d, "loaded body index %d out of range", body);
    load_entry *l = realloc(d->loads, sizeof *l * (size_t)(d->n_loads + 1));
    if (!l) return sim_fail(d, "out of memory");
    d->loads = l;
    d->loads[d->n_loads].body = body;
    d->loads[d->n_loads].load = *load;
    d->n_loads++;
    return 0;
}

int occ_data_add_force_producer(occ_data *d, occ_force_fn fn, void *user)
{
    producer_entry *p = realloc(d->producers, sizeof *p * (size_t)(d->n_producers + 1));
    if (!p) return sim_fail(d, "out of memory");
    d->producers = p;
    d->producers[d->n_producers].fn = fn;
    d->producers[d->n_producers].user = user;
    d->n_producers++;
    return 0;
}

void occ_data_apply_force(occ_data *d, int b, const double x[3], const double F[3])
{
    dBodyAddForceAtPos(d->body[b], F[0], F[1], F[2], x[0], x[1], x[2]);
}

void occ_data_apply_torque(occ_data *d, int b, const double T[3])
{
    dBodyAddTorque(d->body[b], T[0], T[1], T[2]);
}

static void apply_loads(occ_data *d, double t)
{
    double ts = t < 0 ? 0 : t;
    for (int i = 0; i < d->n_loads; i++) {
        const occ_load *l = &d->loads[i].load;
        int b = d->loads[i].body;
        double F[3], T[3], v[3], R[9], p[3], x[3];
        for (int k = 0; k < 3; k++) {
            F[k] = 0;
            T[k] = 0;
            if (l->force[k]) { occ_signal_eval(l->force[k], ts, v); F[k] = v[0]; }
            if (l->torque[k]) { occ_signal_eval(l->torque[k], ts, v); T[k] = v[0]; }
        }
        link_pose(d, b, p, R);
        if (l->body_axes) {
            occ_mat_vec(R, F, F);
            occ_mat_vec(R, T, T);
        }
        occ_mat_vec(R, l->point, x);
        dBodyAddForceAtPos(d->body[b], F[0], F[1], F[2], p[0] + x[0], p[1] + x[1], p[2] + x[2]);
        dBodyAddTorque(d->body[b], T[0], T[1], T[2]);
    }
}

int occ_data_set_extra_damping(occ_data *d, double c)
{
    if (!(c >= 0) || !isfinite(c)) return sim_fail(d, "extra damping must be a finite number >= 0 (got %g)", c);
    int changed = c != d->extra_damping; /* it enters which joints are stiff */
    d->extra_damping = c;
    return changed ? sim_damping_refresh(d) : 0;
}

void occ_data_peak_speeds(const occ_data *d, double *speed, int *speed_body, double *angular_speed,
                          int *angular_body)
{
    *speed = *angular_speed = 0;
    *speed_body = *angular_body = -1;
    for (int b = 0; b < d->model->n_bodies; b++) {
        if (!sim_is_free(d, b)) continue;
        double v[3];
        body_com_velocity(d, b, v);
        const dReal *w = dBodyGetAngularVel(d->body[b]);
        double sv = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), sw = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        if (sv > *speed) *speed = sv, *speed_body = b;
        if (sw > *angular_speed) *angular_speed = sw, *angular_body = b;
    }
}

int sim_is_free(const occ_data *d, int b)
{
    return !d->driven[b].active && !d->welded[b] && (d->def.free_base || b != d->model->root);
}

/* Non-finite or runaway state of any free body. */
static int check_divergence(occ_data *d)
{
    for (int b = 0; b < d->model->n_bodies; b++) {
        if (!sim_is_free(d, b)) continue;
        double v[3];
        body_com_velocity(d, b, v); /* a merged member: its own COM's speed */
        const dReal *x = dBodyGetPosition(d->body[b]);
        const dReal *w = dBodyGetAngularVel(d->body[b]);
        const dReal *q = dBodyGetQuaternion(d->body[b]);
        double s2 = 0, w2 = 0;
        int finite = 1;
        for (int i = 0; i < 3; i++) {
            finite &= isfinite(x[i]) && isfinite(v[i]) && isfinite(w[i]);
            s2 += v[i] * v[i];
            w2 += w[i] * w[i];
        }
        finite &= isfinite(q[0]) && isfinite(q[1]) && isfinite(q[2]) && isfinite(q[3]);
        const char *name = d->model->bodies[b].name;
        if (!finite)
            return sim_fail(d, "diverged: body '%s' has a non-finite state at t = %.6f s", name, d->time);
        if (s2 > d->def.max_speed * d->def.max_speed) {
            return sim_fail(d, "diverged: body '%s' moves at %.3g m/s (> %.3g) at t = %.6f s", name,
                        sqrt(s2), d->def.max_speed, d->time);
        }
        if (w2 > d->def.max_angular_speed * d->def.max_angular_speed) {
            return sim_fail(d, "diverged: body '%s' rotates at %.3g rad/s (> %.3g) at t = %.6f s", name,
                        sqrt(w2), d->def.max_angular_speed, d->time);
        }
    }
    return 0;
}

static double profile_clock(const occ_data *d)
{
    if (!d->def.profile) return 0;
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

occ_step_profile occ_data_profile(const occ_data *d) { return d->profile; }

int occ_step(const occ_model *model, occ_data *d)
{
    if (d->failed) return 1;
    const double h = d->def.step, t = d->time;
    int nb = model->n_bodies;
    occ_ode_trap trap;
    if (!OCC_ODE_ARM(&trap)) {
        occ_ode_disarm(&trap);
        return sim_fail(d, "t = %.6f s: %s", t, trap.message);
    }
    double c0 = profile_clock(d);
    /* the forces of the step see every body's state at t, a driven body's exact motion too (its
     * mean velocity over the step, which ODE needs, is set after them) */
    for (int b = 0; b < nb; b++) {
        if (d->driven[b].active && d->n_steps == 0) sim_drive_exact(d, b, t); /* after a (re)start */
        body_com_velocity(d, b, d->v_prev + 3 * b);
        vec_copy(d->w_prev + 3 * b, dBodyGetAngularVel(d->body[b]));
    }
    apply_loads(d, t);
    double c1 = profile_clock(d);
    for (int j = 0; j < model->n_joints; j++) {
        if (!sim_apply_passive(d, j, h)) {
            occ_ode_disarm(&trap);
            return sim_fail(d, "t = %.6f s: joint '%s': coordinates are singular (gimbal lock)", t,
                        model->joints[j].name);
        }
    }
    double c1b = profile_clock(d);
    if (!d->def.muscles_off) sim_apply_muscles(d);
    for (int i = 0; i < d->n_producers; i++) d->producers[i].fn(model, d, d->producers[i].user);
    double c1c = profile_clock(d);
    for (int b = 0; b < nb; b++)
        if (d->driven[b].active) sim_drive_for_step(d, b, t, h);
    double c2 = profile_clock(d);
    if (!d->def.ode_damping_rows && sim_damping_apply(d, h)) {
        occ_ode_disarm(&trap);
        return 1;
    }
    double c2b = profile_clock(d);
    dWorldStep(d->world, h);
    double c3 = profile_clock(d);
    if (!d->def.ode_damping_rows) sim_damping_correct(d, h);
    occ_ode_disarm(&trap);
    double c3b = profile_clock(d);
    d->n_steps++;
    d->time = d->t0 + (double)d->n_steps * h;
    for (int b = 0; b < nb; b++) {
        if (d->driven[b].active) {
            sim_drive_exact(d, b, d->time);
            continue;
        }
        double v[3];
        body_com_velocity(d, b, v);
        const dReal *w = dBodyGetAngularVel(d->body[b]);
        for (int i = 0; i < 3; i++) {
            d->acc[3 * b + i] = (v[i] - d->v_prev[3 * b + i]) / h;
            d->angacc[3 * b + i] = (w[i] - d->w_prev[3 * b + i]) / h;
        }
    }
    int status = check_divergence(d) || sim_update_joints(d) || (!d->def.muscles_off && sim_advance_muscles(d, h));
    if (d->def.profile) {
        d->profile.drivers += (c1 - c0) + (c2 - c1c);
        d->profile.passive += c1b - c1;
        d->profile.producers += c1c - c1b;
        d->profile.damping += (c2b - c2) + (c3b - c3);
        d->profile.ode += c3 - c2b;
        d->profile.outputs += profile_clock(d) - c3b;
        d->profile.steps++;
    }
    return status;
}
