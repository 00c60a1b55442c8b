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

int sim_muscle_damping_takes(const occ_data *d, int i)
{
    const damping_tree *t = &d->dt;
    if (d->def.ode_damping_rows || d->def.muscles_off || t->n_dof == 0 || !t->mnz_first) return 0;
    return t->mnz_first[i + 1] > t->mnz_first[i] && damping_slope(d, i) > 0;
}

int sim_muscle_damping_layout(occ_data *d)
{
    damping_tree *t = &d->dt;
    const occ_model *m = d->model;
    int nm = m->n_muscles, nb = m->n_bodies;
    size_t cap = (size_t)(nm ? nm : 1);
    t->mtouch_first = malloc(sizeof(int) * (cap + 1));
    t->mnz_first = malloc(sizeof(int) * (cap + 1));
    int *count = malloc(sizeof(int) * (nb ? nb : 1)), *stamp = calloc(nb ? nb : 1, sizeof(int));
    int *touch = malloc(sizeof(int) * (size_t)(nb ? nb : 1) * cap), *nz = malloc(sizeof(int) * cap * (size_t)(t->n_dof ? t->n_dof : 1));
    if (!t->mtouch_first || !t->mnz_first || !count || !stamp || !touch || !nz) {
        free(count), free(stamp), free(touch), free(nz);
        return sim_fail(d, "out of memory");
    }
    int n_touch = 0, n_nz = 0;
    for (int i = 0; i < nm; i++) {
        const occ_model_muscle *mm = &m->muscles[i];
        int first = n_touch, ends = 0;
        t->mtouch_first[i] = first;
        t->mnz_first[i] = n_nz;
        /* the bodies on the paths from the ends up to their tree's top, and the ends below each */
        for (int k = 1; k < mm->n_via; k++) {
            int e[2] = {mm->via[k - 1].body, mm->via[k].body};
            if (e[0] == e[1]) continue;
            for (int s = 0; s < 2; s++) {
                ends++;
                if (t->base[e[s]] == -2) continue; /* outside the tree: the DOFs do not move it */
                for (int v = e[s]; v >= 0 && stamp[v] != i + 1; v = t->up[v]) {
                    stamp[v] = i + 1;
                    count[v] = 0;
                    touch[n_touch++] = v;
                }
                count[e[s]]++;
            }
        }
        /* children (larger indices) before parents, for the subtree sums */
        for (int a = first + 1; a < n_touch; a++)
            for (int b = a; b > first && touch[b - 1] < touch[b]; b--) {
                int tmp = touch[b];
                touch[b] = touch[b - 1];
                touch[b - 1] = tmp;
            }
        for (int q = first; q < n_touch; q++)
            if (t->up[touch[q]] >= 0) count[t->up[touch[q]]] += count[touch[q]];
        /* a body whose subtree holds every end moves the whole path rigidly: no rate; the
         * others' DOFs carry the row (ascending: the bodies descend, and so do their DOFs) */
        int from = n_nz;
        for (int q = first; q < n_touch; q++) {
            int b = touch[q];
            if (count[b] == ends) continue;
            for (int k = t->last_dof[b]; k >= 0 && t->dof_body[k] == b; k = t->dof_parent[k]) nz[n_nz++] = k;
        }
        for (int l = from, r = n_nz - 1; l < r; l++, r--) {
            int tmp = nz[l];
            nz[l] = nz[r];
            nz[r] = tmp;
        }
    }
    t->mtouch_first[nm] = n_touch;
    t->mnz_first[nm] = n_nz;
    free(count);
    free(stamp);
    t->mtouch = touch;
    t->mnz = nz;
    t->mJ = malloc(sizeof(double) * (n_nz ? (size_t)n_nz : 1));
    return t->mJ ? 0 : sim_fail(d, "out of memory");
}

/* Adds the unit tension's wrench about O at point p to body's slot, `sign` +1 at a segment's end. */
static void add_end(damping_tree *t, int body, const double *p, const double e[3], double sign)
{
    double *w = t->mW + 6 * body, r[3], rxe[3];
    for (int i = 0; i < 3; i++) r[i] = p[i] - t->O[i];
    occ_cross(r, e, rxe);
    for (int i = 0; i < 3; i++) w[i] += sign * rxe[i], w[3 + i] += sign * e[i];
}

/* J of muscle i over its DOFs (mJ at the muscle's mnz slots): the unit tension's wrenches,
 * summed over subtrees, against each DOF's motion vector. */
static void path_jacobian(occ_data *d, int i)
{
    damping_tree *t = &d->dt;
    const occ_model_muscle *mm = &d->model->muscles[i];
    const double *vp = d->via_pos + 3 * d->via_first[i], *dir = d->via_dir + 3 * d->via_first[i];
    const int *touch = t->mtouch + t->mtouch_first[i];
    int n_touch = t->mtouch_first[i + 1] - t->mtouch_first[i];
    for (int q = 0; q < n_touch; q++) memset(t->mW + 6 * touch[q], 0, 6 * sizeof(double));
    for (int k = 1; k < mm->n_via; k++) {
        int a = mm->via[k - 1].body, b = mm->via[k].body;
        if (a == b) continue;
        const double *e = dir + 3 * k;
        if (t->base[a] != -2) add_end(t, a, vp + 3 * (k - 1), e, -1);
        if (t->base[b] != -2) add_end(t, b, vp + 3 * k, e, 1);
    }
    for (int q = 0; q < n_touch; q++) {
        int b = touch[q], p = t->up[b];
        if (p < 0) continue;
        for (int c = 0; c < 6; c++) t->mW[6 * p + c] += t->mW[6 * b + c];
    }
    double *J = t->mJ + t->mnz_first[i];
    const int *nz = t->mnz + t->mnz_first[i];
    for (int a = 0; a < t->mnz_first[i + 1] - t->mnz_first[i]; a++) {
        int k = nz[a];
        const double *s = t->s + 6 * k, *w = t->mW + 6 * t->dof_body[k];
        J[a] = s[0] * w[0] + s[1] * w[1] + s[2] * w[2] + s[3] * w[3] + s[4] * w[4] + s[5] * w[5];
    }
}

/* J . v over the muscle's DOFs. */
static double row_times(const damping_tree *t, int i, const double *v)
{
    const double *J = t->mJ + t->mnz_first[i];
    const int *nz = t->mnz + t->mnz_first[i];
    double sum = 0;
    for (int a = 0; a < t->mnz_first[i + 1] - t->mnz_first[i]; a++) sum += J[a] * v[nz[a]];
    return sum;
}

int sim_muscle_damping_assemble(occ_data *d, double h)
{
    damping_tree *t = &d->dt;
    int any = 0;
    if (d->def.muscles_off) return 0;
    for (int i = 0; i < d->model->n_muscles; i++) {
        int n_nz = t->mnz_first[i + 1] - t->mnz_first[i];
        t->mb[i] = n_nz > 0 ? damping_slope(d, i) : 0;
        if (!(t->mb[i] > 0)) continue;
        any = 1;
        path_jacobian(d, i);
        t->mJu[i] = row_times(t, i, t->u_now);
        const double *J = t->mJ + t->mnz_first[i];
        const int *nz = t->mnz + t->mnz_first[i];
        double hb = h * t->mb[i];
        int contiguous = n_nz > 0 && nz[n_nz - 1] - nz[0] == n_nz - 1;
        /* h b J J^T into the packed lower triangle: each DOF k of the row against its ancestors
         * (nearest first, descending) among the row's (ascending) */
        for (int a = 0; a < n_nz; a++) {
            int k = nz[a];
            double hbJ = hb * J[a];
            t->diag[k] += hbJ * J[a];
            int q = t->anc_first[k], q_end = t->anc_first[k + 1];
            if (t->anc_chain[k]) {
                /* ancestors k-1, ..., k-len: DOF j sits at q + k - 1 - j; for a row of
                 * consecutive DOFs (nz[c] = nz[0] + c) that is q + a - 1 - c. Earlier DOFs
                 * of the row below k - len are in another tree: no entry */
                int len = q_end - q;
                double *row = t->Lp + q + k - 1;
                if (contiguous) {
                    double *dst = t->Lp + q + a - 1;
                    for (int c = a > len ? a - len : 0; c < a; c++) dst[-c] += hbJ * J[c];
                } else {
                    for (int c = a - 1; c >= 0 && nz[c] >= k - len; c--) row[-nz[c]] += hbJ * J[c];
                }
                continue;
            }
            for (int c = a - 1; c >= 0; c--) {
                while (q < q_end && t->anc[q] > nz[c]) q++;
                if (q < q_end && t->anc[q] == nz[c]) t->Lp[q] += hbJ * J[c];
            }
        }
    }
    return any;
}

static void add_row(const damping_tree *t, int i, double factor, double *y)
{
    const double *J = t->mJ + t->mnz_first[i];
    const int *nz = t->mnz + t->mnz_first[i];
    for (int a = 0; a < t->mnz_first[i + 1] - t->mnz_first[i]; a++) y[nz[a]] += factor * J[a];
}

/* The tension T itself was left to this solve (sim_muscle_damping_takes): its generalised force
 * -T J joins the right-hand side, and T + dT goes on the path once, after the solve. */
void sim_muscle_damping_rhs(occ_data *d, double h, double *rhs)
{
    const damping_tree *t = &d->dt;
    for (int i = 0; i < d->model->n_muscles; i++)
        if (t->mb[i] > 0) add_row(t, i, h * (t->mb[i] * t->mJu[i] - d->muscle[i].out.force), rhs);
}

void sim_muscle_damping_apply(occ_data *d, const double *x)
{
    const damping_tree *t = &d->dt;
    for (int i = 0; i < d->model->n_muscles; i++) {
        if (!(t->mb[i] > 0)) continue;
        double T = d->muscle[i].out.force + t->mb[i] * (row_times(t, i, x) - t->mJu[i]);
        occ_path_apply(d, &d->model->muscles[i], T, d->via_pos + 3 * d->via_first[i], d->via_dir + 3 * d->via_first[i]);
    }
}

void sim_muscle_damping_times(const occ_data *d, const double *r, double *y)
{
    const damping_tree *t = &d->dt;
    for (int i = 0; i < d->model->n_muscles; i++)
        if (t->mb[i] > 0) add_row(t, i, t->mb[i] * row_times(t, i, r), y);
}
