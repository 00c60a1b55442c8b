/* contact_internal.h - the layout of occ_contact_set, shared by the files of src/contact. */
#ifndef OCC_CONTACT_INTERNAL_H
#define OCC_CONTACT_INTERNAL_H

#include "contact/contact_area.h"
#include "contact/contact_backend.h"
#include "contact/contact_law.h"
#include "occusim/contact.h"

/* State of one candidate geom pair between steps. */
typedef struct contact_state {
    int touching;                /* had points in the last committed step */
    contact_hysteresis hyst;
    double anchor_a[3], anchor_b[3]; /* stick anchors in the frames of geom a and geom b */
} contact_state;

/* One geom of side a against one geom of side b. */
typedef struct contact_candidate {
    int pair, slot_a, slot_b;
    double stick_damping;        /* N s/m, resolved at creation */
    contact_state state;
    int n_points;
    contact_point *points;       /* CONTACT_MAX_POINTS, sorted after detection */
    double force[3], cop[3], normal_force, penetration; /* last evaluation */
} contact_candidate;

typedef struct contact_pair {
    char name[OCC_CONTACT_NAME_MAX];
    int law;
    int body_a, body_b;
    int first, n;                /* its candidates */
    occ_contact_out out;
} contact_pair;

/* A body's rigid motion at the current detection, read once per detection and body. */
typedef struct contact_motion {
    long detection;              /* the detection it was read at */
    double com[3], vel[3], angvel[3]; /* world: centre of mass, its velocity, angular velocity */
} contact_motion;

/* A model geom used by some pair: one collision object of the back end. */
typedef struct contact_slot {
    contact_shape shape;         /* its world pose this step (and world vertices of meshes) */
    int geom;
    int needs_world;             /* a mesh in a stress-model pair: place its vertices each step */
} contact_slot;

struct occ_contact_set {
    const occ_model *model;
    occ_data *data;
    occ_contact_backend backend;
    int n_laws, n_pairs, n_slots, n_candidates;
    occ_contact_law_def *laws;
    contact_pair *pairs;
    contact_slot *slots;
    contact_candidate *cand;
    contact_point *points;       /* CONTACT_MAX_POINTS per candidate */
    int *n_points;               /* per candidate, as the back end wrote them */
    double *mesh_world;          /* world vertices of the mesh slots */
    contact_motion *motion;      /* per model body */
    long detection;              /* count of detections, stamps the motions */
    contact_ode *ode;
    contact_bullet *bullet;
    char *channel_names;         /* 7 per pair, CONTACT_CHANNEL_LEN each */
    int profile;
    occ_contact_profile prof;
};

enum { CONTACT_CHANNEL_LEN = OCC_CONTACT_NAME_MAX + 24 };

/* contact_step.c: detection and forces at the data's current state. `commit`: advance the
 * hysteresis and stick states and apply the forces (the producer); otherwise only the
 * outputs change. Needs an armed ODE trap with the ODE back end. */
void contact_compute(occ_contact_set *set, int commit);

/* contact_step.c: the force producer registered by occ_contact_create. */
void contact_producer(const occ_model *model, occ_data *data, void *user);

/* contact_channels.c: fills the channel names at creation. */
void contact_name_channels(occ_contact_set *set);

#endif
