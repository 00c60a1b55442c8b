/* path.h - the geometry of a path through via points fixed on bodies (muscles, belts): its
 * length, lengthening speed, the forces a tension applies along it, and its moment arms. The
 * _vias variants work on a plain via array; the muscle functions call them on the muscle's path. */
#ifndef OCC_MUSCLE_PATH_H
#define OCC_MUSCLE_PATH_H

#include "occusim/model.h"
#include "occusim/sim.h"

/* Unit vector e from a to b and the distance (m); e is zero for coincident points. */
double occ_path_segment(const double a[3], const double b[3], double e[3]);

/* Length (m) and rate (m/s, positive lengthening) of the path through n_via >= 2 vias at the
 * current state; their world positions go to via_pos (3 per via) and the unit vector of the
 * segment ending at each via k >= 1 to seg_dir + 3 k, unless they are NULL. */
void occ_path_eval_vias(const occ_data *data, const occ_via *via, int n_via, double *length, double *velocity,
                        double *via_pos, double *seg_dir);

/* Applies a tension (N, >= 0 pulls the vias together) along every segment whose two vias are on
 * different bodies: +T e at the first via, -T e at the second (e from first to second), at the
 * world via positions of the current state (as occ_path_eval_vias stored them). Only from inside
 * occ_step (a force producer). */
void occ_path_apply_vias(occ_data *data, const occ_via *via, int n_via, double tension, const double *via_pos);

/* The same with the segments' unit vectors as occ_path_eval_vias stored them. */
void occ_path_apply_dirs(occ_data *data, const occ_via *via, int n_via, double tension, const double *via_pos,
                         const double *seg_dir);

/* The same on a muscle's path (seg_dir may be NULL). */
void occ_path_eval(const occ_data *data, const occ_model_muscle *muscle, double *length, double *velocity,
                   double *via_pos, double *seg_dir);
void occ_path_apply(occ_data *data, const occ_model_muscle *muscle, double tension, const double *via_pos,
                    const double *seg_dir);

/* Moment arm (m) of the path about a world axis (unit) through a joint's centre, for a
 * rotation of the joint's child subtree: r = -dL/dtheta. 0 when the path does not cross it. */
double occ_path_moment_arm(const occ_model *model, const occ_data *data, const occ_model_muscle *muscle,
                           int joint, const double axis[3]);

#endif
