/* muscle_damping.c - the velocity dependence of rigid-tendon muscles (fibre damping and the
 * active force-velocity slope), made implicit in the joint-space damping solve (damping.c).
 *
 * With a rigid tendon a muscle's tension grows by b = F_max (beta + a f_L f_V') cos^2(alpha) /
 * (l_opt v_max) per m/s of lengthening (occ_muscle_out.dforce_dvelocity). Applied explicitly,
 * at the state of the start of the step, its h b r^2 / I on a light vertebra exceeds explicit
 * Euler's limit of 2 and the neck keeps a period-two limit cycle (docs/controllers.md 6.3). Here each muscle's path rate in the tree DOFs, v = J u, adds
 * h b J J^T to the tree's M + h D and h b J v_now to its right-hand side; after the solve the
 * tension b (J x - v_now) is applied along the path: the damping then acts on the end-of-step
 * rate, as implicit Euler. J is the path's rate under each DOF's motion vector, from the unit
 * tension's wrenches on the bodies that DOF moves. A pair of DOFs on different branches of a
 * tree has no place in the tree factorisation; a muscle spanning branches drops that coupling
 * (none of the models' muscles does: they span one chain). */
#include <math.h>
#include <string.h>

#include "muscle/path.h"
#include "physics/sim_internal.h"

/* The velocity slope of muscle i's tension (N s/m along its path: the fibre damping and the
 * active force-velocity slope, at fixed activation), 0 while slack, clamped or saturated, and
 * for a compliant tendon (its fibre velocity is then a state of its own). */
static double damping_slope(const occ_data *d, int i)
{
    const occ_muscle *m = &d->model->muscles[i].mech;
    const occ_muscle_state *ms = &d->muscle[i];
    if (!m->p.ignore_tendon_compliance || !(ms->out.force > 0)) return 0;
    return fmax(ms->out.dforce_dvelocity, 0);
}

/* Adds the unit tension's wrench about O on via k's body, `sign` +1 at a segment's end. */
static void add_end(damping_tree *t, int body, const double *p, const double e[3], double sign, const double O[3])
{
    double *w = t->mW + 6 * body, r[3], rxe[3];
    for (int i = 0; i < 3; i++) r[i] = p[i] - O[i];
    occ_cross(r, e, rxe);
    for (int i = 0; i < 3; i++) w[i] += sign * rxe[i], w[3 + i] += sign * e[i];
}

/* J of muscle i over the tree DOFs (dense row mJ, its nonzero DOFs ascending in mnz). */
static void path_jacobian(occ_data *d, int i)
{
    damping_tree *t = &d->dt;
    const occ_model_muscle *mm = &d->model->muscles[i];
    const double *vp = d->via_pos + 3 * d->via_first[i];
    double *J = t->mJ + (size_t)i * t->n_dof;
    int *nz = t->mnz + (size_t)i * t->n_dof, ends = 0, touched = 0;
    for (int a = 0; a < t->mnz_n[i]; a++) J[nz[a]] = 0; /* the row is kept zero between uses */
    t->mnz_n[i] = 0;
    if (++t->mvisit == 0) { /* the visit stamp wrapped: forget every stamp */
        memset(t->mstamp, 0, sizeof(unsigned) * (size_t)d->model->n_bodies);
        t->mvisit = 1;
    }
    /* the ends' wrenches on their bodies, and the bodies on the paths from them up to the
     * tree's top */
    for (int k = 1; k < mm->n_via; k++) {
        int a = mm->via[k - 1].body, b = mm->via[k].body;
        if (a == b) continue;
        double e[3];
        occ_path_segment(vp + 3 * (k - 1), vp + 3 * k, e);
        int end_body[2] = {a, b};
        const double *end_pos[2] = {vp + 3 * (k - 1), vp + 3 * k};
        for (int s = 0; s < 2; s++) {
            ends++;
            int u = end_body[s];
            if (t->base[u] == -2) continue; /* outside the tree: the DOFs do not move it */
            for (int v = u; v >= 0 && t->mstamp[v] != t->mvisit; v = t->up[v]) {
                t->mstamp[v] = t->mvisit;
                t->mcount[v] = 0;
                memset(t->mW + 6 * v, 0, 6 * sizeof(double));
                t->mtouched[touched++] = v;
            }
            t->mcount[u]++;
            add_end(t, u, end_pos[s], e, s ? 1 : -1, t->O);
        }
    }
    /* subtree sums: children (larger indices) before parents */
    for (int a = 1; a < touched; a++)
        for (int b = a; b > 0 && t->mtouched[b - 1] < t->mtouched[b]; b--) {
            int tmp = t->mtouched[b];
            t->mtouched[b] = t->mtouched[b - 1];
            t->mtouched[b - 1] = tmp;
        }
    for (int q = 0; q < touched; q++) {
        int b = t->mtouched[q], p = t->up[b];
        if (p < 0) continue;
        t->mcount[p] += t->mcount[b];
        for (int c = 0; c < 6; c++) t->mW[6 * p + c] += t->mW[6 * b + c];
    }
    /* a body whose subtree holds every end moves the whole path rigidly: no rate. The bodies
     * go in descending order and so do their DOFs: nz is filled from its end */
    int n_nz = 0;
    for (int q = 0; q < touched; q++) {
        int b = t->mtouched[q];
        if (t->mcount[b] == ends) continue;
        for (int k = t->last_dof[b]; k >= 0 && t->dof_body[k] == b; k = t->dof_parent[k]) n_nz++;
    }
    int at = n_nz;
    for (int q = 0; q < touched; q++) {
        int b = t->mtouched[q];
        if (t->mcount[b] == ends) continue;
        const double *w = t->mW + 6 * b;
        for (int k = t->last_dof[b]; k >= 0 && t->dof_body[k] == b; k = t->dof_parent[k]) {
            const double *s = t->s + 6 * k;
            J[k] = s[0] * w[0] + s[1] * w[1] + s[2] * w[2] + s[3] * w[3] + s[4] * w[4] + s[5] * w[5];
            nz[--at] = k;
        }
    }
    t->mnz_n[i] = n_nz;
}

/* J . v over the muscle's nonzero DOFs. */
static double row_times(const damping_tree *t, int i, const double *v)
{
    const double *J = t->mJ + (size_t)i * t->n_dof;
    const int *nz = t->mnz + (size_t)i * t->n_dof;
    double sum = 0;
    for (int a = 0; a < t->mnz_n[i]; a++) sum += J[nz[a]] * v[nz[a]];
    return sum;
}

int sim_muscle_damping_assemble(occ_data *d, double h)
{
    damping_tree *t = &d->dt;
    int any = 0;
    if (d->def.muscles_off) return 0;
    for (int i = 0; i < d->model->n_muscles; i++) {
        t->mb[i] = damping_slope(d, i);
        if (t->mb[i] > 0) path_jacobian(d, i);
        if (t->mb[i] == 0 || t->mnz_n[i] == 0) {
            t->mb[i] = 0;
            continue;
        }
        any = 1;
        t->mJu[i] = row_times(t, i, t->u_now);
        const double *J = t->mJ + (size_t)i * t->n_dof;
        const int *nz = t->mnz + (size_t)i * t->n_dof;
        double hb = h * t->mb[i];
        /* h b J J^T into the packed lower triangle: each nonzero DOF k against its ancestors
         * (nearest first, descending) among the nonzero ones (ascending) */
        for (int a = 0; a < t->mnz_n[i]; a++) {
            int k = nz[a];
            double hbJ = hb * J[k];
            t->diag[k] += hbJ * J[k];
            int q = t->anc_first[k], q_end = t->anc_first[k + 1];
            if (t->anc_chain[k]) {
                /* ancestors k-1, k-2, ...: DOF j sits at q + k - 1 - j */
                double *row = t->Lp + q + k - 1;
                for (int c = a - 1; c >= 0; c--) row[-nz[c]] += hbJ * J[nz[c]];
                continue;
            }
            for (int c = a - 1; c >= 0; c--) {
                while (q < q_end && t->anc[q] > nz[c]) q++;
                if (q < q_end && t->anc[q] == nz[c]) t->Lp[q] += hbJ * J[nz[c]];
            }
        }
    }
    return any;
}

static void add_row(const damping_tree *t, int i, double factor, double *y)
{
    const double *J = t->mJ + (size_t)i * t->n_dof;
    const int *nz = t->mnz + (size_t)i * t->n_dof;
    for (int a = 0; a < t->mnz_n[i]; a++) y[nz[a]] += factor * J[nz[a]];
}

void sim_muscle_damping_rhs(occ_data *d, double h, double *rhs)
{
    const damping_tree *t = &d->dt;
    for (int i = 0; i < d->model->n_muscles; i++)
        if (t->mb[i] > 0) add_row(t, i, h * t->mb[i] * t->mJu[i], rhs);
}

void sim_muscle_damping_apply(occ_data *d, const double *x)
{
    const damping_tree *t = &d->dt;
    for (int i = 0; i < d->model->n_muscles; i++) {
        if (!(t->mb[i] > 0)) continue;
        double dT = t->mb[i] * (row_times(t, i, x) - t->mJu[i]);
        occ_path_apply(d, &d->model->muscles[i], dT, d->via_pos + 3 * d->via_first[i]);
    }
}

void sim_muscle_damping_times(const occ_data *d, const double *r, double *y)
{
    const damping_tree *t = &d->dt;
    for (int i = 0; i < d->model->n_muscles; i++)
        if (t->mb[i] > 0) add_row(t, i, t->mb[i] * row_times(t, i, r), y);
}
