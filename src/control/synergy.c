/* synergy.c - synergy patterns and the per-joint balance activation; see control.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/chain.h"
#include "control/control_internal.h"
#include "control/qp.h"
#include "control/setup_memo.h"
#include "math/rot.h"

/* Unit moment command of each direction (occ_direction order). */
static const double dir_moment[OCC_DIR_COUNT][3] = {
    {0, 0, -1}, {0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};

/* Unit translation force of each translation direction (occ_translation_direction order). */
static const double tdir_force[OCC_TDIR_COUNT][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}};

void occ_synergy_info_free(occ_synergy_info *s)
{
    if (!s) return;
    free(s->moment);
    free(s->translation_force);
    for (int k = 0; k < OCC_TDIR_COUNT; k++) free(s->translation[k]);
    for (int k = 0; k < OCC_DIR_COUNT; k++) free(s->pattern[k]);
    free(s->cocontraction);
    free(s->postural);
    memset(s, 0, sizeof *s);
}

/* Chain-mode moment matrix (3 x n): sum over the chain's joints of moment arm x gain. */
static void chain_matrix(const occ_model *m, const occ_data *d, const occ_chain *c, const double *gain,
                         double *M)
{
    int n = m->n_muscles;
    memset(M, 0, sizeof(double) * 3 * (size_t)n);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < c->n_joints; j++) {
            double r[3];
            occ_moment_arms(d, i, c->joint[j], r);
            for (int k = 0; k < 3; k++) M[k * n + i] += r[k] * gain[i];
        }
}

static int alloc_info(occ_synergy_info *s, int n)
{
    memset(s, 0, sizeof *s);
    s->n_muscles = n;
    size_t sz = sizeof(double) * (size_t)(n ? n : 1);
    s->moment = calloc(3, sz);
    int ok = s->moment != NULL;
    for (int k = 0; k < OCC_DIR_COUNT; k++) ok &= (s->pattern[k] = calloc(1, sz)) != NULL;
    ok &= (s->translation_force = calloc(3, sz)) != NULL;
    for (int k = 0; k < OCC_TDIR_COUNT; k++) ok &= (s->translation[k] = calloc(1, sz)) != NULL;
    ok &= (s->cocontraction = calloc(1, sz)) != NULL;
    ok &= (s->postural = calloc(1, sz)) != NULL;
    return ok;
}

/* One pattern: min sum w (a - t)^2, M a = b, a >= 0, from a start of all ones. */
static int pattern(const double *M, int n, const double b[3], const double *t, double *a,
                   occ_qp_report *rep)
{
    occ_qp q = {3, n, M, b, NULL, NULL, NULL, t};
    for (int i = 0; i < n; i++) a[i] = t ? t[i] : 0.01;
    return occ_qp_solve(&q, a, rep);
}

/* The translation modes (occ_synergy_info): V is 3 x (3 n_joints), row e the joint rotations
 * (joint j about world axis k at column 3 j + k) that move the head point p by 1 m along e
 * without rotating the head. J's column (j, k) is [e_k; e_k x (p - c_j)], c_j the joint
 * centre. 0 when J J^T is singular (fewer than two joints, or centres on the line through p). */
static int translation_modes(const occ_model *m, const occ_data *d, const occ_chain *c, double *V)
{
    int nj = c->n_joints, nc = 3 * nj;
    double p[3], hp[3], A[36] = {0};
    occ_kinematics k;
    occ_ctrl_head_point(m, c->head, hp);
    occ_data_point_kinematics(d, c->head, hp, &k);
    memcpy(p, k.pos, sizeof p);
    double *J = calloc((size_t)(6 * nc), sizeof *J); /* column-major: 6 numbers a column */
    if (!J) return 0;
    for (int j = 0; j < nj; j++) {
        double cj[3], r[3];
        occ_joint_centre(d, m, c->joint[j], cj);
        for (int i = 0; i < 3; i++) r[i] = p[i] - cj[i];
        for (int a = 0; a < 3; a++) {
            double *col = J + 6 * (3 * j + a), e[3] = {0, 0, 0};
            e[a] = 1;
            memcpy(col, e, sizeof e);
            occ_cross(e, r, col + 3);
        }
    }
    for (int q = 0; q < nc; q++)
        for (int r = 0; r < 6; r++)
            for (int t = 0; t < 6; t++) A[6 * r + t] += J[6 * q + r] * J[6 * q + t];
    int ok = 1;
    for (int e = 0; ok && e < 3; e++) {
        double S[36], y[6] = {0, 0, 0, 0, 0, 0};
        memcpy(S, A, sizeof S);
        y[3 + e] = 1;
        ok = occ_qp_chol_solve(S, 6, y);
        for (int q = 0; ok && q < nc; q++) {
            double v = 0;
            for (int r = 0; r < 6; r++) v += J[6 * q + r] * y[r];
            V[e * nc + q] = v;
        }
    }
    free(J);
    return ok;
}

/* Translation synergies: the generalised forces along the modes, then one pattern per
 * direction with zero chain moment (6 rows: the chain moment, then the three mode forces).
 * A chain without modes, or a direction no activation can produce, leaves has_translation 0
 * (not an error: only G_trans needs them). -1 when out of memory, else 0. */
static int translation_patterns(const occ_model *m, const occ_data *d, const occ_chain *c, const double *gain,
                                occ_synergy_info *s)
{
    int n = m->n_muscles, nc = 3 * c->n_joints, bad = 0;
    double *V = calloc((size_t)(3 * nc), sizeof *V), *A = calloc(6 * (size_t)n, sizeof *A);
    if (!V || !A) bad = -1;
    s->has_translation = !bad && translation_modes(m, d, c, V);
    for (int i = 0; s->has_translation && i < n; i++)
        for (int j = 0; j < c->n_joints; j++) {
            double r[3];
            occ_moment_arms(d, i, c->joint[j], r);
            for (int e = 0; e < 3; e++)
                for (int k = 0; k < 3; k++) s->translation_force[e * n + i] += V[e * nc + 3 * j + k] * r[k] * gain[i];
        }
    if (s->has_translation) {
        memcpy(A, s->moment, sizeof(double) * 3 * (size_t)n);
        memcpy(A + 3 * n, s->translation_force, sizeof(double) * 3 * (size_t)n);
        for (int k = 0; k < OCC_TDIR_COUNT && s->has_translation; k++) {
            double b[6] = {0, 0, 0, tdir_force[k][0], tdir_force[k][1], tdir_force[k][2]};
            occ_qp q = {6, n, A, b, NULL, NULL, NULL, NULL};
            for (int i = 0; i < n; i++) s->translation[k][i] = 0.01;
            if (occ_qp_solve(&q, s->translation[k], &s->translation_report[k])) s->has_translation = 0;
        }
    }
    free(V);
    free(A);
    return bad;
}

static int synergy_compute(const occ_model *m, const occ_data *d, const occ_chain_def *def,
                           occ_synergy_info *s, char *err, size_t errlen)
{
    occ_chain c;
    if (!occ_chain_resolve(m, def, &c, err, errlen)) return 1;
    int n = m->n_muscles;
    if (n == 0) {
        snprintf(err, errlen, "the model has no muscles");
        return 1;
    }
    double *gain = calloc((size_t)n, sizeof *gain), *ones = calloc((size_t)n, sizeof *ones);
    if (!gain || !ones || !alloc_info(s, n)) {
        free(gain);
        free(ones);
        occ_synergy_info_free(s);
        snprintf(err, errlen, "out of memory");
        return 1;
    }
    occ_muscle_gains(m, d, gain, NULL);
    chain_matrix(m, d, &c, gain, s->moment);
    for (int i = 0; i < n; i++) ones[i] = 1;
    int bad = -1;
    for (int k = 0; k < OCC_DIR_COUNT; k++)
        if (pattern(s->moment, n, dir_moment[k], NULL, s->pattern[k], &s->report[k]) && bad < 0) bad = k;
    static const double zero[3] = {0, 0, 0};
    if (pattern(s->moment, n, zero, ones, s->cocontraction, &s->report[OCC_DIR_COUNT]) && bad < 0)
        bad = OCC_DIR_COUNT;
    s->gravity[0] = s->gravity[1] = s->gravity[2] = 0;
    for (int j = 0; j < c.n_joints; j++) {
        double t[3];
        occ_gravity_moment(m, d, c.joint[j], t);
        for (int k = 0; k < 3; k++) s->gravity[k] += t[k];
    }
    double hold[3] = {-s->gravity[0], -s->gravity[1], -s->gravity[2]};
    if (pattern(s->moment, n, hold, NULL, s->postural, &s->report[OCC_DIR_COUNT + 1]) && bad < 0)
        bad = OCC_DIR_COUNT + 1;
    int oom = translation_patterns(m, d, &c, gain, s);
    free(gain);
    free(ones);
    if (oom && bad < 0) {
        snprintf(err, errlen, "out of memory");
        occ_synergy_info_free(s);
        return 1;
    }
    if (bad >= 0) {
        static const char *const what[] = {"flexion", "extension", "right bending", "left bending",
                                           "left twist", "right twist", "cocontraction", "postural"};
        snprintf(err, errlen,
                 "synergy '%s': no non-negative activation gives the moment (NLopt %d, residual %.3g N m): "
                 "do the muscles span all three axes?",
                 what[bad], s->report[bad].nlopt_result, s->report[bad].primal);
        occ_synergy_info_free(s);
        return 1;
    }
    return 0;
}

int occ_synergy_compute(const occ_model *m, const occ_data *d, const occ_chain_def *def,
                        occ_synergy_info *s, char *err, size_t errlen)
{
    uint64_t key = ctrl_memo_key(m, d, def, 0);
    if (ctrl_memo_synergy_get(key, s)) return 0;
    int rc = synergy_compute(m, d, def, s, err, errlen);
    if (rc == 0) ctrl_memo_synergy_put(key, s);
    return rc;
}

/* The per-joint equilibrium rows (3 per joint): A a = b; rows no muscle crosses are dropped
 * (their imbalance, if any, is added to *unbalanced). */
static int balance_rows(const occ_model *m, const occ_data *d, const occ_chain *c, const double *gain,
                        const double *passive, double *R, double *A, double *b, double *unbalanced)
{
    int n = m->n_muscles, rows = 0;
    *unbalanced = 0;
    for (int j = 0; j < c->n_joints; j++) {
        int jt = c->joint[j];
        double tg[3], tp[3];
        occ_gravity_moment(m, d, jt, tg);
        occ_passive_torque(m, d, jt, tp);
        double rhs[3]; /* R: this joint's three rows (3 x n scratch) */
        for (int k = 0; k < 3; k++) rhs[k] = -(tg[k] + tp[k]);
        memset(R, 0, sizeof(double) * 3 * (size_t)n);
        for (int i = 0; i < n; i++) {
            double r[3];
            occ_moment_arms(d, i, jt, r);
            for (int k = 0; k < 3; k++) {
                R[k * n + i] = r[k] * gain[i];
                rhs[k] -= r[k] * passive[i];
            }
        }
        for (int k = 0; k < 3; k++) {
            double norm = 0;
            for (int i = 0; i < n; i++) norm = fmax(norm, fabs(R[k * n + i]));
            if (norm == 0) {
                *unbalanced = fmax(*unbalanced, fabs(rhs[k]));
                continue;
            }
            memcpy(A + (size_t)rows * n, R + k * n, sizeof(double) * (size_t)n);
            b[rows++] = rhs[k];
        }
    }
    return rows;
}

static int balance_activation(const occ_model *m, const occ_data *d, const occ_chain_def *def, double *a,
                              double *residual, occ_qp_report *report, char *err, size_t errlen)
{
    occ_chain c;
    if (!occ_chain_resolve(m, def, &c, err, errlen)) return 1;
    int n = m->n_muscles, nr = 3 * c.n_joints;
    double *gain = calloc((size_t)n + 1, sizeof *gain), *passive = calloc((size_t)n + 1, sizeof *passive);
    double *A = calloc((size_t)(nr * n) + 1, sizeof *A), *b = calloc((size_t)nr + 1, sizeof *b);
    double *lo = calloc((size_t)n + 1, sizeof *lo), *hi = calloc((size_t)n + 1, sizeof *hi);
    double *R = calloc(3 * (size_t)n + 1, sizeof *R);
    int status = 1;
    occ_qp_report rep;
    memset(&rep, 0, sizeof rep);
    if (!gain || !passive || !A || !b || !lo || !hi || !R) {
        snprintf(err, errlen, "out of memory");
        goto out;
    }
    occ_muscle_gains(m, d, gain, passive);
    double unbalanced;
    int rows = balance_rows(m, d, &c, gain, passive, R, A, b, &unbalanced);
    for (int i = 0; i < n; i++) {
        lo[i] = m->muscles[i].mech.p.minimum_activation;
        hi[i] = 1;
        a[i] = lo[i];
    }
    occ_qp q = {rows, n, A, b, lo, hi, NULL, NULL};
    /* the penalised least squares first (robust from any start; the answer when the posture
     * cannot be balanced), then the exact equality-constrained problem from its result */
    double scale = 0;
    for (int k = 0; k < rows; k++) scale = fmax(scale, fabs(b[k]));
    occ_qp_solve_penalised(&q, 1e6 / (scale * scale + 1e-12), a, &rep);
    double *x = calloc((size_t)n + 1, sizeof *x);
    if (x) {
        memcpy(x, a, sizeof(double) * (size_t)n);
        occ_qp_report eq;
        occ_qp_solve(&q, x, &eq);
        /* accepted when it balances (optimality is reported, not required: the active set of
         * a degenerate problem can leave the multipliers undetermined) */
        if (eq.primal <= 1e-9 * (scale > 0 ? scale : 1) && eq.bound <= 1e-12 && eq.primal < rep.primal) {
            memcpy(a, x, sizeof(double) * (size_t)n);
            rep = eq;
        }
        free(x);
    }
    if (residual) *residual = fmax(rep.primal, unbalanced);
    if (report) *report = rep;
    status = 0;
out:
    free(gain);
    free(passive);
    free(A);
    free(b);
    free(lo);
    free(hi);
    free(R);
    return status;
}

int occ_balance_activation(const occ_model *m, const occ_data *d, const occ_chain_def *def, double *a,
                           double *residual, occ_qp_report *report, char *err, size_t errlen)
{
    uint64_t key = ctrl_memo_key(m, d, def, 1);
    if (ctrl_memo_balance_get(key, m->n_muscles, a, residual, report)) return 0;
    double res;
    occ_qp_report rep;
    int rc = balance_activation(m, d, def, a, &res, &rep, err, errlen);
    if (rc) return rc;
    ctrl_memo_balance_put(key, m->n_muscles, a, res, &rep);
    if (residual) *residual = res;
    if (report) *report = rep;
    return 0;
}
