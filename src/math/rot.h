/* rot.h - small 3-D rotation helpers (row-major 3x3 matrices, vectors as double[3]).
 * R maps body coordinates to world coordinates: x_world = R x_body. */
#ifndef OCC_ROT_H
#define OCC_ROT_H

#include <string.h>

void occ_mat_identity(double R[9]);

/* The small products C = A B, A^T B, A B^T, R v, R^T v, a x b, a . b (the output may alias an
 * input), inline: they sit in every inner loop of the step. */
static inline void occ_mat_mul(const double A[9], const double B[9], double C[9])
{
    double T[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
    memcpy(C, T, sizeof T);
}

static inline void occ_mat_tmul(const double A[9], const double B[9], double C[9])
{
    double T[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            T[3 * i + j] = A[i] * B[j] + A[3 + i] * B[3 + j] + A[6 + i] * B[6 + j];
    memcpy(C, T, sizeof T);
}

static inline void occ_mat_mult(const double A[9], const double B[9], double C[9])
{
    double T[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            T[3 * i + j] = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
    memcpy(C, T, sizeof T);
}

static inline void occ_mat_vec(const double R[9], const double v[3], double out[3])
{
    double t[3];
    for (int i = 0; i < 3; i++)
        t[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
    memcpy(out, t, sizeof t);
}

static inline void occ_mat_tvec(const double R[9], const double v[3], double out[3])
{
    double t[3];
    for (int i = 0; i < 3; i++)
        t[i] = R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
    memcpy(out, t, sizeof t);
}

static inline void occ_cross(const double a[3], const double b[3], double out[3])
{
    double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, t, sizeof t);
}

static inline double occ_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void occ_mat_axis_angle(const double axis[3], double angle, double R[9]); /* unit axis */
void occ_mat_from_rpy(const double rpy[3], double R[9]);  /* URDF: Rz(yaw) Ry(pitch) Rx(roll) */

/* Rotation about a coordinate axis (0 x, 1 y, 2 z). */
void occ_mat_axis(int axis, double angle, double R[9]);

/* Body-fixed Euler angles in a given order, e.g. {2, 0, 1} for z then x then y:
 * R = R_o0(q[o0]) R_o1(q[o1]) R_o2(q[o2]); q is indexed by axis (q[0] about x ...). */
void occ_euler_to_mat(const int order[3], const double q[3], double R[9]);
void occ_mat_to_euler(const int order[3], const double R[9], double q[3]);

/* The Euler angles of R (as occ_mat_to_euler) and E with omega = E dq/dt (omega in the frame
 * R is expressed relative to; q indexed by axis): the column of axis order[0] is e_o0, of
 * order[1] R_o0 e_o1, of order[2] R_o0 R_o1 e_o2 (= column o2 of R). Row-major; column j
 * belongs to axis j. Computed from R's entries, without trigonometric calls beyond the
 * angles themselves. */
void occ_mat_to_euler_rates(const int order[3], const double R[9], double q[3], double E[9]);

/* Solve A x = b for a 3x3 A; returns 0 if |det| is below tiny. */
int occ_solve3(const double A[9], const double b[3], double x[3]);

/* Rotation vector (axis * angle) of R, angle in [0, pi]. */
void occ_mat_to_rotvec(const double R[9], double v[3]);


#endif
