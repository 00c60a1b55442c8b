/* rot.c - rotation helpers; see rot.h. */
#include "math/rot.h"

#include <math.h>
#include <string.h>

void occ_mat_identity(double R[9])
{
    static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    memcpy(R, I, sizeof I);
}

void occ_mat_axis_angle(const double a[3], double angle, double R[9])
{
    double c = cos(angle), s = sin(angle), C = 1 - c;
    R[0] = c + a[0] * a[0] * C;
    R[1] = a[0] * a[1] * C - a[2] * s;
    R[2] = a[0] * a[2] * C + a[1] * s;
    R[3] = a[1] * a[0] * C + a[2] * s;
    R[4] = c + a[1] * a[1] * C;
    R[5] = a[1] * a[2] * C - a[0] * s;
    R[6] = a[2] * a[0] * C - a[1] * s;
    R[7] = a[2] * a[1] * C + a[0] * s;
    R[8] = c + a[2] * a[2] * C;
}

void occ_mat_axis(int axis, double angle, double R[9])
{
    double a[3] = {0, 0, 0};
    a[axis] = 1;
    occ_mat_axis_angle(a, angle, R);
}

void occ_mat_from_rpy(const double rpy[3], double R[9])
{
    double Rx[9], Ry[9], Rz[9];
    occ_mat_axis(0, rpy[0], Rx);
    occ_mat_axis(1, rpy[1], Ry);
    occ_mat_axis(2, rpy[2], Rz);
    occ_mat_mul(Rz, Ry, R);
    occ_mat_mul(R, Rx, R);
}

void occ_euler_to_mat(const int order[3], const double q[3], double R[9])
{
    double A[9];
    occ_mat_axis(order[0], q[order[0]], R);
    occ_mat_axis(order[1], q[order[1]], A);
    occ_mat_mul(R, A, R);
    occ_mat_axis(order[2], q[order[2]], A);
    occ_mat_mul(R, A, R);
}

/* Sign of the permutation (i, j, k): +1 for cyclic orders (xyz, yzx, zxy), -1 otherwise. */
static double permutation_sign(const int order[3])
{
    return ((order[1] - order[0] + 3) % 3 == 1) ? 1.0 : -1.0;
}

void occ_mat_to_euler(const int order[3], const double R[9], double q[3])
{
    /* Tait-Bryan decomposition R = R_i(a) R_j(b) R_k(c) for distinct i, j, k. */
    int i = order[0], j = order[1], k = order[2];
    double s = permutation_sign(order);
    double sb = s * R[3 * i + k];
    if (sb > 1) sb = 1;
    if (sb < -1) sb = -1;
    q[j] = asin(sb);
    q[i] = atan2(-s * R[3 * j + k], R[3 * k + k]);
    q[k] = atan2(-s * R[3 * i + j], R[3 * i + i]);
}

void occ_mat_to_euler_rates(const int order[3], const double R[9], double q[3], double E[9])
{
    int i = order[0], j = order[1], k = order[2];
    double s = permutation_sign(order);
    occ_mat_to_euler(order, R, q);
    /* cos and sin of the first angle from the entries its atan2 used: cos(q_j) cancels */
    double ca = R[3 * k + k], sa = -s * R[3 * j + k], n = sqrt(ca * ca + sa * sa);
    if (n > 0) {
        ca /= n;
        sa /= n;
    } else {
        ca = cos(q[i]);
        sa = sin(q[i]);
    }
    for (int r = 0; r < 3; r++) {
        E[3 * r + i] = r == i;
        /* R_i(a) e_j = cos a e_j + sin a (e_i x e_j), and e_i x e_j = s e_k */
        E[3 * r + j] = ca * (r == j) + s * sa * (r == k);
        E[3 * r + k] = R[3 * r + k];
    }
}

int occ_solve3(const double A[9], const double b[3], double x[3])
{
    double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                 A[2] * (A[3] * A[7] - A[4] * A[6]);
    if (fabs(det) < 1e-12) return 0;
    double inv[9] = {
        (A[4] * A[8] - A[5] * A[7]), -(A[1] * A[8] - A[2] * A[7]), (A[1] * A[5] - A[2] * A[4]),
        -(A[3] * A[8] - A[5] * A[6]), (A[0] * A[8] - A[2] * A[6]), -(A[0] * A[5] - A[2] * A[3]),
        (A[3] * A[7] - A[4] * A[6]), -(A[0] * A[7] - A[1] * A[6]), (A[0] * A[4] - A[1] * A[3])};
    for (int r = 0; r < 3; r++)
        x[r] = (inv[3 * r] * b[0] + inv[3 * r + 1] * b[1] + inv[3 * r + 2] * b[2]) / det;
    return 1;
}

void occ_mat_to_rotvec(const double R[9], double v[3])
{
    double c = 0.5 * (R[0] + R[4] + R[8] - 1);
    if (c > 1) c = 1;
    if (c < -1) c = -1;
    double angle = acos(c);
    double w[3] = {R[7] - R[5], R[2] - R[6], R[3] - R[1]};
    double s = sin(angle);
    if (s > 1e-9) {
        for (int i = 0; i < 3; i++) v[i] = w[i] * angle / (2 * s);
    } else if (c > 0) {
        for (int i = 0; i < 3; i++) v[i] = 0.5 * w[i]; /* small angle: R - R^T = 2 [v]x */
    } else {
        /* angle near pi: axis from the diagonal */
        int k = (R[0] >= R[4] && R[0] >= R[8]) ? 0 : (R[4] >= R[8] ? 1 : 2);
        double a[3];
        a[k] = sqrt(fmax(0.0, (R[4 * k] + 1) / 2));
        for (int i = 0; i < 3; i++)
            if (i != k) a[i] = (R[3 * i + k] + R[3 * k + i]) / (4 * a[k]);
        for (int i = 0; i < 3; i++) v[i] = a[i] * angle;
    }
}

