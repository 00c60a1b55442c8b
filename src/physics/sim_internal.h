/* sim_internal.h - the layout of occ_data and the functions the physics files share.
 * Not a public header: only the files of src/physics include it. */
#ifndef OCC_SIM_INTERNAL_H
#define OCC_SIM_INTERNAL_H

#include <ode/ode.h>

#include "math/rot.h"
#include "physics/motion.h"
#include "occusim/sim.h"

typedef struct driven_body {
    occ_motion motion;
    double pivot0[3]; /* pivot in the world at the initial pose */
    double com0[3];   /* COM in the world at the initial pose */
    double rot0[9];   /* body axes in the world at the initial pose */
    int active;
    int moves_body;   /* its ODE body follows this record (0: another member of its merged cluster's does) */
} driven_body;

/* A motion evaluated at a time (drive.c's memo). */
typedef struct motion_memo {
    int valid;
    double t;
    const occ_signal *dof[6];
    occ_motion_state s;
} motion_memo;

/* A joint's frame and Euler rate matrix at the current state, computed once per step. */
typedef struct joint_cache {
    double RJ[9];        /* joint frame in the world */
    double E[9];         /* Euler rate matrix (3/6-DOF joints) */
    double w_rel[3];     /* relative angular velocity in the joint frame */
    double c_set[6];     /* implicit damping coefficient last given to ODE, -1 before the first */
    double Qel[6];       /* elastic generalized force of the laws (no damping) */
    double k_tan[6];     /* tangent stiffness of the laws */
} joint_cache;

typedef struct producer_entry {
    occ_force_fn fn;
    void *user;
} producer_entry;

typedef struct load_entry {
    int body;
    occ_load load;
} load_entry;

/* Joint damping made implicit in joint space (damping.c): the layout of the tree DOFs of the
 * free bodies and the per-step workspace. */
typedef struct damping_tree {
    int n_dof;
    int *joint_dof;       /* per joint: its first DOF when it is stiff (damping.c), else -1 */
    unsigned char *joint_explicit; /* per joint: damping applied explicitly (not stiff) */
    unsigned char *stiff; /* per joint: its damping is solved in joint space */
    unsigned char *kind;  /* per body: not a member, a tree's free root, through a stiff joint, fixed */
    int *cluster;         /* per body: the top body of its rigid cluster (fixed joints) */
    int *up;              /* per body: its parent inside the same tree, -1 at a tree's top */
    int *dof_body;        /* per DOF: the body whose subtree it moves */
    int *dof_parent;      /* per DOF: the next DOF towards its tree's root, -1 at the root */
    int *dof_joint;       /* per DOF: its joint, -1 for a free root body's 6 DOFs */
    unsigned char *dof_rot, *dof_axis; /* rotation (1) or translation; axis 0-2 of the joint frame */
    double *D;            /* per DOF: damping coefficient of this step (N m s/rad or N s/m) */
    double *s;            /* per DOF: motion vector (axis, velocity of the reference point), 6 */
    double *Lp, *diag;    /* M + h D, then its L^T D L factors: per DOF its entries at its
                             ancestors (packed like anc) and its diagonal */
    double *x;            /* per DOF: right-hand side, then end-of-step joint velocity */
    double *x_pred;       /* per DOF: the predicted end-of-step velocity the damping used */
    double *r;            /* per DOF: the correction's u - x */
    double *u_now;        /* per DOF: the rate at the start of the step (muscles only) */
    /* muscle_damping.c: per muscle its velocity slope b (N s/m, 0: none this step), J u_now,
     * and (fixed by the layout) the DOFs its path rate row J covers, mnz[mnz_first[i]..
     * mnz_first[i+1]) ascending, with J packed alike in mJ, and the bodies its subtree sums
     * visit, mtouch[mtouch_first[i]..], children first */
    double *mb, *mJu, *mJ;
    int *mnz, *mnz_first, *mtouch, *mtouch_first;
    double *mW;           /* per body: the unit tension's wrench summed over its subtree, 6 */
    double O[3];          /* reference point of this step's motion vectors and inertias */
    int applied;          /* damping forces were applied this step: correct after it */
    int *anc, *anc_first; /* per DOF: its ancestor DOFs, nearest first: anc[anc_first[k]..anc_first[k+1]) */
    unsigned char *anc_chain; /* per DOF: its ancestors are k-1, k-2, ... (a chain) */
    double *body_inertia; /* per body: mass and inertia about the COM in body axes, 10 */
    double *pose;         /* per body: predicted end-of-step COM and axes, 12 */
    int *base;            /* per body: the kinematic body its tree hangs from; -1 none; -2 not free */
    int *last_dof;        /* per body: the last DOF on its path from the tree root, -1 none */
    double *inert;        /* per body: subtree mass, first moment, inertia about the reference, 13 */
    double *W;            /* per body: subtree momentum + h * wrench about the reference, 6 */
} damping_tree;

struct occ_data {
    const occ_model *model;
    occ_sim_def def;
    dWorldID world;
    dBodyID *body;        /* per body: its ODE body, shared by the members of a merged rigid cluster */
    /* merged rigid clusters (bodies.c, occ_sim_def.merge_fixed): per body the cluster's top body
     * (the body itself when it has its own ODE body), whether it shares its ODE body, and its COM
     * frame in that ODE body's frame (axes off_rot, 9 each; origin off_pos, 3 each) */
    int *owner;
    unsigned char *merged;
    double *off_rot, *off_pos;
    dJointID *constraint; /* per joint, 0 for bushings and floating joints */
    dJointID *damper;     /* per joint: AMotor of 3/6-DOF joints, 0 otherwise */
    dSpaceID space;       /* collision geometry of all bodies */
    dGeomID *geom;        /* per model geom */
    dTriMeshDataID *mesh; /* per model geom, 0 unless a mesh */
    driven_body *driven;  /* per body */
    motion_memo motion_memo[2]; /* the last two motions evaluated (drive.c) */
    int motion_memo_next;
    unsigned char *welded; /* per body: fixed to a fixed or driven root through fixed joints only */
    double extra_damping;  /* added to every passive law's damping (settling aid), SI */
    double *acc;          /* per body: COM acceleration over the last step, 3 each */
    double *angacc;       /* per body, 3 each */
    double *v_prev, *w_prev;
    double *q, *qd, *Q;   /* per joint, 6 each */
    joint_cache *jc;      /* per joint */
    load_entry *loads;
    int n_loads;
    producer_entry *producers;
    int n_producers;
    occ_muscle_state *muscle; /* per model muscle */
    double *via_pos;          /* world via positions at the current state, 3 per via */
    double *via_dir;          /* unit vector of the segment ending at each via, 3 per via */
    int *via_first;           /* per muscle: its first via in via_pos */
    double time;          /* t0 + n_steps * step, computed so, without accumulated rounding */
    double t0;
    long n_steps;
    occ_step_profile profile;
    damping_tree dt;
    int failed;
    char error[1024];
};

/* Marks the data failed with a formatted message; returns 1 for `return sim_fail(...)`. */
int sim_fail(occ_data *d, const char *fmt, ...);

/* A body that ODE integrates: not driven, not welded, and not the fixed root. */
int sim_is_free(const occ_data *d, int b);

/* bodies.c: ODE bodies at the COM with link axes; collision geometry. */
void sim_create_bodies(occ_data *d);
void sim_create_geoms(occ_data *d);

/* joints.c: constraints and damping rows; coordinates and passive laws. */
void sim_create_joint(occ_data *d, int j);
int sim_apply_passive(occ_data *d, int j, double h);
int sim_update_joints(occ_data *d);
/* Re-places every non-root body from the root by forward kinematics with the stored
 * coordinates (zero velocities). */
void sim_apply_posture(occ_data *d);

/* damping.c: joint damping solved in joint space (occ_sim_def.ode_damping_rows = 0). */
int sim_damping_layout(occ_data *d);
/* The layout again after what it depends on changed (creation, posture, drives, settling
 * damping, a loaded state): outside the step, so that no step allocates. */
int sim_damping_refresh(occ_data *d);
int sim_damping_apply(occ_data *d, double h);
void sim_damping_correct(occ_data *d, double h);

/* Rate of DOF k along its motion vector at the current body velocities. */
double sim_damping_rate(const occ_data *d, int k);

/* muscle_damping.c: the rigid-tendon muscles' fibre damping inside that solve. Takes: muscle i
 * takes part this step (its slope b > 0 over tree DOFs); then sim_apply_muscles leaves its
 * tension T to the solve. Assemble adds h b J J^T to the packed matrix (after M + h D, before
 * factorising) and returns 1 when any muscle took part (u_now set first); rhs adds
 * h (b J u_now - T) J; apply puts the tension T + b J (x - u_now) on each path;
 * times adds sum b J (J r) to y. */
int sim_muscle_damping_takes(const occ_data *d, int i);
int sim_muscle_damping_layout(occ_data *d);
int sim_muscle_damping_assemble(occ_data *d, double h);
void sim_muscle_damping_rhs(occ_data *d, double h, double *rhs);
void sim_muscle_damping_apply(occ_data *d, const double *x);
void sim_muscle_damping_times(const occ_data *d, const double *r, double *y);
void sim_damping_free(damping_tree *t);

/* drive.c: kinematically driven bodies. */
void sim_drive_for_step(occ_data *d, int b, double t, double h);
void sim_drive_exact(occ_data *d, int b, double t);

/* muscles.c: muscle states in the step. */
int sim_start_muscles(occ_data *d);
int sim_restart_muscles(occ_data *d);
int sim_advance_muscles(occ_data *d, double h);
void sim_apply_muscles(occ_data *d);

static inline void set_rotation(dBodyID b, const double R[9])
{
    dMatrix3 M = {R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0};
    dBodySetRotation(b, M);
}

static inline void get_rotation(dBodyID b, double R[9])
{
    const dReal *M = dBodyGetRotation(b);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) R[3 * i + k] = M[4 * i + k];
}

static inline void vec_copy(double *dst, const dReal *src)
{
    dst[0] = src[0];
    dst[1] = src[1];
    dst[2] = src[2];
}

/* Body b's COM and axes in the world (a merged member: through its offset in the ODE body). */
static inline void body_frame(const occ_data *d, int b, double c[3], double R[9])
{
    const dReal *x = dBodyGetPosition(d->body[b]);
    if (!d->merged[b]) {
        get_rotation(d->body[b], R);
        vec_copy(c, x);
        return;
    }
    double Ro[9], r[3];
    get_rotation(d->body[b], Ro);
    occ_mat_mul(Ro, d->off_rot + 9 * b, R);
    occ_mat_vec(Ro, d->off_pos + 3 * b, r);
    for (int i = 0; i < 3; i++) c[i] = x[i] + r[i];
}

/* Velocity of body b's COM (the ODE body's point velocity there). */
static inline void body_com_velocity(const occ_data *d, int b, double v[3])
{
    if (!d->merged[b]) {
        vec_copy(v, dBodyGetLinearVel(d->body[b]));
        return;
    }
    const double *p = d->off_pos + 3 * b;
    dVector3 pv;
    dBodyGetRelPointVel(d->body[b], p[0], p[1], p[2], pv);
    vec_copy(v, pv);
}

/* A point given in body b's link frame, relative to its ODE body's origin in the ODE body's axes. */
static inline void body_relative(const occ_data *d, int b, const double local[3], double rel[3])
{
    const double *com = d->model->bodies[b].com;
    double l[3] = {local[0] - com[0], local[1] - com[1], local[2] - com[2]};
    if (!d->merged[b]) {
        rel[0] = l[0], rel[1] = l[1], rel[2] = l[2];
        return;
    }
    occ_mat_vec(d->off_rot + 9 * b, l, rel);
    for (int i = 0; i < 3; i++) rel[i] += d->off_pos[3 * b + i];
}

/* The ODE body's origin and axes that put body b's COM at c with axes R. */
static inline void ode_pose_for(const occ_data *d, int b, const double c[3], const double R[9], double o[3],
                                double Ro[9])
{
    if (!d->merged[b]) {
        vec_copy(o, c);
        for (int i = 0; i < 9; i++) Ro[i] = R[i];
        return;
    }
    double r[3];
    occ_mat_mult(R, d->off_rot + 9 * b, Ro);
    occ_mat_vec(Ro, d->off_pos + 3 * b, r);
    for (int i = 0; i < 3; i++) o[i] = c[i] - r[i];
}

/* Sets body b's ODE body so that b's COM is at c with axes R, its COM moving at v and the body
 * turning at w (a merged cluster moves with it as one rigid body). */
static inline void set_body_state(occ_data *d, int b, const double c[3], const double R[9], const double v[3],
                                  const double w[3])
{
    double o[3], Ro[9], vo[3] = {v[0], v[1], v[2]};
    ode_pose_for(d, b, c, R, o, Ro);
    if (d->merged[b]) {
        /* the origin's velocity: v - w x (c - o) */
        double r[3], wr[3];
        occ_mat_vec(Ro, d->off_pos + 3 * b, r);
        occ_cross(w, r, wr);
        for (int i = 0; i < 3; i++) vo[i] -= wr[i];
    }
    dBodySetPosition(d->body[b], o[0], o[1], o[2]);
    set_rotation(d->body[b], Ro);
    dBodySetLinearVel(d->body[b], vo[0], vo[1], vo[2]);
    dBodySetAngularVel(d->body[b], w[0], w[1], w[2]);
}

/* World pose of a body's link frame from its ODE state. */
static inline void link_pose(const occ_data *d, int b, double p[3], double R[9])
{
    double c[3], x[3];
    body_frame(d, b, x, R);
    occ_mat_vec(R, d->model->bodies[b].com, c);
    for (int i = 0; i < 3; i++) p[i] = x[i] - c[i];
}

/* Places body b's link frame at (p, R) at rest. A merged member other than its cluster's top
 * moves with the top, which is placed first (bodies are ordered parents first). */
static inline void place_body(occ_data *d, int b, const double p[3], const double R[9])
{
    if (d->owner[b] != b) return;
    double c[3], zero[3] = {0, 0, 0};
    occ_mat_vec(R, d->model->bodies[b].com, c);
    for (int i = 0; i < 3; i++) c[i] += p[i];
    set_body_state(d, b, c, R, zero, zero);
}

/* Body b's mass and inertia about its COM in link axes as ODE holds them (symmetric from the
 * model's upper triangle): mass, then the 3x3 matrix row-major. */
static inline void body_mass_params(const occ_body *ob, double out[10])
{
    const double *I = ob->inertia;
    double S[9] = {I[0], I[1], I[2], I[1], I[4], I[5], I[2], I[5], I[8]};
    out[0] = ob->mass;
    for (int i = 0; i < 9; i++) out[1 + i] = S[i];
}

#endif
