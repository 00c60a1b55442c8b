/* model.h - the compiled, immutable occupant model.
 *
 * occ_model_load reads a URDF file with occ: extensions, validates it and compiles it into an
 * occ_model: bodies with their mass properties at the zero configuration, joints with their
 * frames and passive laws, named points. The model is never modified after compilation; one
 * model can back any number of simulations (occ_data, see sim.h).
 *
 * Frames: the world frame is the root link frame at the zero configuration. Every body keeps
 * the axes of its URDF link frame; its ODE body sits at its centre of mass (COM).
 * Units: SI (m, kg, kg m^2, rad, N m/rad, N m s/rad).
 * Ownership: the caller owns the returned model and releases it with occ_model_free.
 * Errors: NULL is returned and err receives "FILE:LINE: ELEMENT 'NAME': RULE".
 */
#ifndef OCC_MODEL_H
#define OCC_MODEL_H

#include <stddef.h>

#include "occusim/muscle.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { OCC_MODEL_NAME_MAX = 64 };

typedef enum occ_joint_kind_public {
    OCC_JOINTKIND_FIXED,
    OCC_JOINTKIND_REVOLUTE,
    OCC_JOINTKIND_CONTINUOUS,
    OCC_JOINTKIND_PRISMATIC,
    OCC_JOINTKIND_SPHERICAL,
    OCC_JOINTKIND_BUSHING,
    OCC_JOINTKIND_FLOATING
} occ_joint_kind_public;

/* A passive law on one joint coordinate (see docs/formats.md):
 * Q = -(M(q - neutral) + damping dq/dt + stiffening * excess^2 * sign). */
typedef struct occ_passive_law {
    int dof;             /* 0..5: rx ry rz tx ty tz for 3/6-DOF joints; 0 for 1-DOF joints */
    double stiffness;    /* linear part, used when n_points == 0 */
    double damping;
    double neutral;
    int has_range;
    double range_lower, range_upper;
    double stiffening;
    int odd;             /* curve mirrored about 0 */
    int n_points;        /* curve points (deflection ascending), 0 for linear */
    const double *x, *y; /* deflection, moment */
    const double *slope; /* Fritsch-Carlson tangents at the points */
    double max_stiffness; /* largest |tangent stiffness| over the curve (sampled 16 times an
                             interval; the linear stiffness without a curve), INFINITY with range
                             stiffening: what the implicit-stiffness term can reach */
} occ_passive_law;

typedef struct occ_body {
    char name[OCC_MODEL_NAME_MAX];
    double mass;            /* kg */
    double com[3];          /* COM in the link frame, m */
    double inertia[9];      /* about the COM, in link axes, kg m^2 (row-major) */
    double link_pos0[3];    /* link frame origin in the world at the zero configuration */
    double link_rot0[9];    /* link frame axes in the world at the zero configuration */
    int parent_joint;       /* index into joints, -1 for the root */
    int n_geoms;
    int first_geom;         /* index into geoms */
} occ_body;

typedef struct occ_joint {
    char name[OCC_MODEL_NAME_MAX];
    occ_joint_kind_public kind;
    int parent, child;      /* body indices */
    double origin_pos[3];   /* joint frame in the parent link frame (= child frame at zero) */
    double origin_rot[9];
    double axis[3];         /* unit axis in the joint frame (1-DOF joints) */
    int has_limit;
    double lower, upper;
    int order[3];           /* Euler order of rotation coordinates (axes 0 x, 1 y, 2 z) */
    int n_dof;              /* 0 fixed, 1 revolute/continuous/prismatic, 3 spherical, 6 bushing/floating */
    int n_laws;
    const occ_passive_law *laws;
} occ_joint;

typedef enum occ_geom_type {
    OCC_GEOMTYPE_BOX,
    OCC_GEOMTYPE_SPHERE,
    OCC_GEOMTYPE_CYLINDER,
    OCC_GEOMTYPE_CAPSULE,
    OCC_GEOMTYPE_MESH
} occ_geom_type;

typedef struct occ_geom {
    char name[OCC_MODEL_NAME_MAX]; /* the <collision> name, or LINK#k (k-th geometry of the link) */
    occ_geom_type type;
    int body;
    double pos[3];          /* geometry frame in the link frame */
    double rot[9];
    double size[3];         /* box full sizes; sphere/cylinder/capsule: radius, length, 0 */
    int n_vertices, n_triangles;
    const double *vertices; /* mesh, geometry frame */
    const int *triangles;
} occ_geom;

typedef struct occ_point {
    char name[OCC_MODEL_NAME_MAX];
    int body;
    double pos[3];          /* in the link frame */
} occ_point;

/* A via point of a muscle path, fixed on a body. */
typedef struct occ_via {
    int body;
    double pos[3];          /* link frame, m */
} occ_via;

/* A Hill-type muscle (muscle.h) with its path of via points. */
typedef struct occ_model_muscle {
    char name[OCC_MODEL_NAME_MAX];
    occ_muscle mech;        /* compiled parameters and curves */
    int n_via;
    const occ_via *via;     /* path order */
} occ_model_muscle;

typedef struct occ_model {
    char file[1024];
    char name[OCC_MODEL_NAME_MAX];
    int n_bodies, n_joints, n_geoms, n_points, n_muscles;
    occ_body *bodies;       /* parents before children */
    occ_joint *joints;      /* joints[i] ends in a body whose parent_joint is i */
    occ_geom *geoms;
    occ_point *points;
    occ_model_muscle *muscles;
    int root;               /* body index of the root link */
    int n_dof;              /* degrees of freedom of the joints (not counting a free base) */
    double total_mass;
} occ_model;

occ_model *occ_model_load(const char *path, char *err, size_t errlen);
void occ_model_free(occ_model *model);

/* An occupant in a rig (a seat, sled, platform, table; the URDF files in seats/): both files become one
 * model. The rig's root link is the model's root (fixed, or driven as a whole); the
 * occupant's root link hangs on a floating joint named OCC_SEAT_MOUNT_JOINT from the rig link
 * `mount_link`, its frame at mount_xyz/mount_rpy (m, URDF rpy in rad) in that link's frame when
 * the joint's coordinates are zero (a posture entry for the joint moves it from there). A rig
 * adjustment locks a revolute, continuous or prismatic rig joint at a value (rad or m): it
 * becomes a fixed joint (seat-back angle, head-restraint distance). Rig and occupant names
 * (links, joints, points) must differ. `where`/lines name the file that asked for the seat. */
#define OCC_SEAT_MOUNT_JOINT "seat_mount"

typedef struct occ_seat_adjust {
    char joint[OCC_MODEL_NAME_MAX];
    double value;
    const char *where;
    int line;
} occ_seat_adjust;

typedef struct occ_seat_def {
    char mount_link[OCC_MODEL_NAME_MAX];
    double mount_xyz[3], mount_rpy[3];
    int n_adjust;
    const occ_seat_adjust *adjust;
    const char *where;
    int mount_line;
} occ_seat_def;

/* NULL with "FILE:LINE: ..." in err (err must not be NULL). */
occ_model *occ_model_load_seated(const char *occupant_path, const char *rig_path, const occ_seat_def *seat,
                                 char *err, size_t errlen);

/* Index by name, -1 if absent. */
int occ_model_body(const occ_model *model, const char *name);
int occ_model_joint(const occ_model *model, const char *name);
int occ_model_point(const occ_model *model, const char *name);
int occ_model_muscle_index(const occ_model *model, const char *name);

/* Passive moment (or force) of a law at coordinate q and rate qd, and its tangent stiffness
 * dQ/dq (>= 0 when returned negated, as -dQ/dq). Q includes damping. */
double occ_passive_moment(const occ_passive_law *law, double q, double qd, double *tangent);

#ifdef __cplusplus
}
#endif

#endif
