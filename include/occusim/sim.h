/* sim.h - the mutable simulation state (occ_data) and the fixed-step integrator.
 *
 * occ_data holds an ODE world built from an occ_model, every state variable, the kinematic
 * drivers and the external loads. occ_step advances it by one fixed step with ODE's
 * dWorldStep (deterministic: same inputs, bit-identical states).
 *
 * Integration: ODE's semi-implicit Euler with joint constraints. Passive joint stiffness
 * (curves, range stiffening) is applied explicitly; viscous joint damping, plus the tangent
 * stiffness times the step, is implicit for the joints whose explicit damping would be unstable
 * (h c / I above explicit_damping_limit: the light vertebrae, the ankles), solved in joint space
 * over their tree's inertia, together with the rigid-tendon muscles' velocity slopes; the other
 * joints are damped explicitly (ode_damping_rows = 1: the former ODE motor rows instead).
 * Bodies joined by a fixed joint, both free, share one ODE body (merge_fixed).
 *
 * Time: data time starts at -settle (see occ_data_set_time); while time < 0 every driver and
 * load holds its value at t = 0 with zero rates (the settling phase).
 *
 * Ownership: occ_data_create copies what it needs from the model but keeps a pointer to it:
 * the model must outlive the data. Signals given to drivers and loads are borrowed too.
 * Errors: functions return 0 on success and non-zero on failure, with the message in
 * occ_data_error(). A failed step leaves the data unusable except for reading the error.
 * Not thread-safe (ODE is not): run parallel simulations in separate processes.
 */
#ifndef OCC_SIM_H
#define OCC_SIM_H

#include <stddef.h>

#include "occusim/model.h"
#include "occusim/signal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct occ_sim_def {
    double step;              /* s, > 0; default 1e-3 (docs/performance.md: converged within 1 %) */
    double gravity[3];        /* m/s^2 in world axes; default (0, -9.81, 0): sitting, OpenSim axes */
    int free_base;            /* 0: the root body is fixed in space (or driven); 1: free */
    double max_speed;         /* m/s: a body faster than this is divergence; default 1e3 */
    double max_angular_speed; /* rad/s; default 1e4 */
    int implicit_stiffness;   /* 1 (default): add tangent stiffness * step to the implicit damping */
    int profile;              /* 1: accumulate wall time per phase of the step (occ_data_profile) */
    int muscles_off;          /* 1: the model's muscles apply no force (a ligamentous neck) */
    int ode_damping_rows;     /* 0 (default): joint damping implicit in joint space (tree inertia,
                                 docs/architecture.md) where it is stiff, explicit elsewhere; 1: as
                                 ODE constraint rows (slower: ODE's dense step grows with the cube
                                 of its rows) */
    double explicit_damping_limit; /* h c / I at or below which a joint's damping is explicit,
                                      with c including h times the law's largest tangent stiffness
                                      (its range ends); default 0.5: explicit Euler's decay factor
                                      1 - h c / I stays >= 0.5 (no step-rate sign flip, stability
                                      limit 2); 0: every damped joint implicit */
    int merge_fixed;          /* 1 (default): free bodies joined by fixed joints share one ODE
                                 body (the composite mass at the composite COM) with no ODE
                                 fixed joint, fewer constraint rows; each body keeps its frame,
                                 points, geometry, channels and state (docs/architecture.md,
                                 "Body frames"); 0: one ODE body each, held by ODE fixed joints */
} occ_sim_def;

occ_sim_def occ_sim_def_default(void);

typedef struct occ_data occ_data;

occ_data *occ_data_create(const occ_model *model, const occ_sim_def *def, char *err, size_t errlen);
void occ_data_free(occ_data *data);

const char *occ_data_error(const occ_data *data);
double occ_data_time(const occ_data *data);
void occ_data_set_time(occ_data *data, double t);

/* Initial joint coordinates (rad or m, in the joint's coordinate order: rx ry rz [tx ty tz]
 * for 3/6-DOF joints, the single coordinate for 1-DOF joints); n is the joint's DOF count, or 3
 * for a 6-DOF joint, whose translations are then 0. Call before the first step; bodies are
 * re-placed from the root by forward kinematics, with zero velocities. Returns non-zero (see
 * occ_data_error) for a wrong n, a non-finite value or one outside the joint's limits. */
int occ_data_set_joint_position(occ_data *data, int joint, const double *q, int n);

/* Prescribed 6-DOF motion of a body: the pivot point (in the link frame) moves by
 * dof[0..2] (m, world axes) from its initial position, and the body rotates about it by the
 * angles dof[3..5] about world x, y, z composed as R = Rz Rx Ry (rad) from its initial
 * orientation. NULL entries hold zero. The body becomes kinematic: it follows the motion
 * exactly, whatever the forces. Driving the root before the first step places it at once on
 * its motion at t = 0 (with what is welded to it) and the other bodies after it by their
 * joint coordinates, so that a constant offset is there from the start. */
typedef struct occ_motion {
    const occ_signal *dof[6];
    double pivot[3];
} occ_motion;

int occ_data_drive(occ_data *data, int body, const occ_motion *motion);

/* External force (N) and torque (N m) on a body from signals (NULL entries zero), applied at
 * `point` (link frame), components in world axes (body_axes = 0) or in the body's axes. */
typedef struct occ_load {
    const occ_signal *force[3];
    const occ_signal *torque[3];
    double point[3];
    int body_axes;
} occ_load;

int occ_data_add_load(occ_data *data, int body, const occ_load *load);

/* Muscles (model->muscles): each has an excitation u (set by controllers, held over a step),
 * an activation a (first-order dynamics, exact for the held u), a path (length, rate), and the
 * last evaluation of its mechanics at the current state (force, fibre length and velocity).
 * The force is applied along the path in every step (unless def.muscles_off). Muscles start
 * passive: activation and excitation at the muscle's minimum activation (occ_data_set_activation
 * sets another initial state); a compliant muscle starts at its static equilibrium fibre
 * length. */
typedef struct occ_muscle_state {
    double excitation;
    double activation;
    double length;       /* musculotendon path length, m */
    double velocity;     /* its rate, m/s (lengthening positive) */
    double fiber_length; /* m: the state of a compliant muscle; rigid: from the path */
    occ_muscle_out out;  /* the mechanics at the current state (force >= 0, N) */
} occ_muscle_state;

const occ_muscle_state *occ_data_muscle(const occ_data *data, int muscle);

/* Sets a muscle's excitation for the next step (clamped to [a_min, 1]). Non-zero for a
 * non-finite value or a bad index. */
int occ_data_set_excitation(occ_data *data, int muscle, double u);

/* Sets a muscle's activation and excitation now (an initial state, e.g. the activation that
 * holds the initial posture), clamped to [a_min, 1], and re-evaluates its mechanics. */
int occ_data_set_activation(occ_data *data, int muscle, double a);

/* Moment arm (m) of a muscle about a world axis through a joint's centre at the current state,
 * for a rotation of the joint's child side: -dL/dtheta (0 when the path does not cross it). */
double occ_data_moment_arm(const occ_data *data, int muscle, int joint, const double axis[3]);

/* Force producers: every step, after the passive laws and loads and before ODE integrates,
 * occ_step calls each producer in the order added. A producer reads the state through the
 * accessors below (the state at the start of the step) and adds forces with
 * occ_data_apply_force / occ_data_apply_torque, which may only be called from a producer.
 * Muscles, contacts and belts are producers; users can add their own. `user` is borrowed. */
typedef void (*occ_force_fn)(const occ_model *model, occ_data *data, void *user);

int occ_data_add_force_producer(occ_data *data, occ_force_fn fn, void *user);

/* Force (N, world axes) at a world point on a body, and a torque (N m, world axes). */
void occ_data_apply_force(occ_data *data, int body, const double point[3], const double force[3]);
void occ_data_apply_torque(occ_data *data, int body, const double torque[3]);

/* Advance one step. Returns 0, or non-zero on divergence (non-finite state or a speed
 * bound exceeded: the message names the time and the body) or an ODE error. */
int occ_step(const occ_model *model, occ_data *data);

/* Kinematics of a point fixed on a body (local: link frame), in world axes, at the current
 * time: position, velocity, acceleration (kinematic, without gravity), and the body's
 * rotation (link axes in world), angular velocity and angular acceleration. Accelerations of
 * free bodies are the mean over the last step, (v_n+1 - v_n) / h; driven bodies give the
 * prescribed values. */
typedef struct occ_kinematics {
    double pos[3], vel[3], acc[3];
    double rot[9], angvel[3], angacc[3];
} occ_kinematics;

void occ_data_point_kinematics(const occ_data *data, int body, const double local[3],
                               occ_kinematics *out);

/* Position and velocity only of a point fixed on a body (world axes): the cheap subset of
 * occ_data_point_kinematics for inner loops (muscle paths). */
void occ_data_point_velocity(const occ_data *data, int body, const double local[3], double pos[3],
                             double vel[3]);

/* Joint coordinates, rates and passive generalized forces (the passive law's moment,
 * including damping), n_dof values each. */
const double *occ_data_joint_q(const occ_data *data, int joint);
const double *occ_data_joint_qd(const occ_data *data, int joint);
const double *occ_data_joint_force(const occ_data *data, int joint);

const double *occ_data_gravity(const occ_data *data);

/* World pose of the model's geom g (model->geoms[g]): its frame's origin and axes. The
 * geometry is attached to its body in ODE (ready for contact, which is not computed yet). */
void occ_data_geom_pose(const occ_data *data, int geom, double pos[3], double rot[9]);

/* Wall time accumulated inside occ_step when def.profile is set, s. */
typedef struct occ_step_profile {
    double drivers;  /* kinematic drivers and loads */
    double passive;  /* passive joint laws */
    double damping;  /* the joint-space implicit damping solve */
    double producers; /* force producers (muscles, contact, ...) */
    double ode;      /* dWorldStep */
    double outputs;  /* accelerations, divergence check, joint outputs */
    long steps;
} occ_step_profile;

occ_step_profile occ_data_profile(const occ_data *data);

/* Damping added to every passive law (N m s/rad on rotations, N s/m on translations; 0 by
 * default), implicit like the laws' own: a settling aid that brings a passive body to rest
 * faster (scenario settle.damping). Non-zero for a negative or non-finite value. */
int occ_data_set_extra_damping(occ_data *data, double c);

/* The largest COM speed (m/s) and angular speed (rad/s) among the free bodies and which bodies
 * (-1 when no body is free): the settling criterion. */
void occ_data_peak_speeds(const occ_data *data, double *speed, int *speed_body, double *angular_speed,
                          int *angular_body);

/* Saved states (a settled occupant reused by later runs). A state file holds, as text with 17
 * significant digits (exact round trip), the model's name and sizes, the time, every body's
 * pose, velocities and last accelerations, the ODE state of every merged rigid cluster
 * (def.merge_fixed), every muscle's excitation, activation and fibre length, and named
 * sections of other modules (contact hysteresis, belt lengths: `extra`) (docs/formats.md 2.5).
 * A state saved with the other merge_fixed loads as each body's own state, to rounding.
 * Loading it into data of the same model (created, posture applied, producers registered)
 * restores that state exactly: the steps that follow are those the saving run would have
 * taken. Controllers' internal states are not part of it. The file is written atomically.
 * Errors: non-zero (save 1, load 2: not a state of this model or setup) with the message. */
typedef struct occ_state_section {
    const char *name; /* no spaces */
    long n;
    double *values;   /* save: read; load: written (n values) */
} occ_state_section;

int occ_data_state_save(const occ_data *data, const char *path, const occ_state_section *extra, int n_extra,
                        char *err, size_t errlen);
int occ_data_state_load(occ_data *data, const char *path, const occ_state_section *extra, int n_extra,
                        char *err, size_t errlen);

/* Mechanical energy of the free bodies: kinetic + gravitational potential, J. (Elastic energy
 * of the joint laws is not included.) */
double occ_data_energy(const occ_data *data);

#ifdef __cplusplus
}
#endif

#endif
