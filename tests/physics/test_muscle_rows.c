/* test_muscle_rows.c - a muscle whose path-rate row spans two joint-space damping trees
 * (src/physics/muscle_damping.c): its h b J J^T terms go to the pairs of DOFs that are
 * ancestor and descendant in one tree, and nowhere else.
 *
 * Model: a fixed base with b1 hinged on it (tree 1: DOF 0) and the chain b2-b3-b4 hinged on
 * it (tree 2: DOFs 1, 2, 3); one rigid-tendon muscle from b1 to b3, so its row is DOFs 0, 1, 2.
 * The pair (2, 1) is in one chain and gets h b J2 J1; the pairs with DOF 0 are across the
 * trees and get nothing; DOF 3 is not on the muscle's path, so its entries (3, 2) and (3, 1)
 * stay 0. (An earlier version wrote the cross-tree pair (2, 0) into DOF 3's entries, or past
 * the end of the packed matrix.) The entries are products of the same doubles, so they must be
 * equal to the rounding of one multiplication: relative 1e-15. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "occusim/occusim.h"
#include "physics/sim_internal.h"

#define LINK(name, com)                                                                                     \
    "  <link name='" name "'><inertial><origin xyz='" com "'/><mass value='0.2'/>"                           \
    "<inertia ixx='0.0005' ixy='0' ixz='0' iyy='0.0005' iyz='0' izz='0.0005'/></inertial></link>\n"
#define HINGE(name, parent, child, xyz)                                                                      \
    "  <joint name='" name "' type='continuous'><parent link='" parent "'/><child link='" child "'/>"        \
    "<origin xyz='" xyz "'/><axis xyz='1 0 0'/><occ:passive stiffness='5' damping='2'/></joint>\n"

static const char *urdf =
    "<robot name='two_trees' xmlns:occ='https://occusim.org/ns/1'>\n"
    "  <link name='base'><inertial><mass value='5'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' "
    "izz='1'/></inertial></link>\n" LINK("b1", "0 -0.05 0") LINK("b2", "0 0.05 0") LINK("b3", "0 0.05 0")
        LINK("b4", "0 0.05 0") HINGE("h1", "base", "b1", "0 0 0") HINGE("h2", "base", "b2", "0 0.02 0")
            HINGE("h3", "b2", "b3", "0 0.1 0") HINGE("h4", "b3", "b4", "0 0.1 0")
    "  <occ:muscle name='m' max_isometric_force='200' optimal_fiber_length='0.1' tendon_slack_length='0.05' "
    "pennation_angle='0' tendon='rigid'>\n"
    "    <occ:via link='b1' xyz='0 -0.08 0.03'/><occ:via link='b3' xyz='0 0.08 0.03'/></occ:muscle>\n"
    "</robot>\n";

/* The packed slot of DOF j in row k (j an ancestor of k), or -1. */
static int slot(const damping_tree *t, int k, int j)
{
    for (int q = t->anc_first[k]; q < t->anc_first[k + 1]; q++)
        if (t->anc[q] == j) return q;
    return -1;
}

int main(void)
{
    char err[2048];
    const char *path = fixture_write("two_trees.urdf", urdf);
    occ_model *m = occ_model_load(path, err, sizeof err);
    occ_data *d = m ? occ_data_create(m, NULL, err, sizeof err) : NULL;
    CHECK(d != NULL);
    if (!d) {
        fprintf(stderr, "%s\n", err);
        occ_model_free(m);
        return check_report("test_muscle_rows");
    }
    damping_tree *t = &d->dt;
    CHECK(occ_data_set_activation(d, 0, 1.0) == 0);
    CHECK(occ_step(m, d) == 0); /* the motion vectors of a step */
    const int *row = t->mnz + t->mnz_first[0];
    int n_row = t->mnz_first[1] - t->mnz_first[0];
    CHECK(t->n_dof == 4 && n_row == 3 && row[0] == 0 && row[1] == 1 && row[2] == 2);
    CHECK(t->dof_parent[0] == -1 && t->dof_parent[1] == -1 && t->dof_parent[2] == 1 && t->dof_parent[3] == 2);
    CHECK(sim_muscle_damping_takes(d, 0));
    if (t->n_dof != 4 || n_row != 3) return check_report("test_muscle_rows");

    /* only the muscle's terms: assemble into a zeroed matrix */
    const double h = d->def.step;
    int n_packed = t->anc_first[t->n_dof];
    memset(t->Lp, 0, sizeof(double) * (size_t)n_packed);
    memset(t->diag, 0, sizeof(double) * (size_t)t->n_dof);
    memset(t->u_now, 0, sizeof(double) * (size_t)t->n_dof);
    CHECK(sim_muscle_damping_assemble(d, h) == 1);
    const double *J = t->mJ + t->mnz_first[0], hb = h * t->mb[0];
    CHECK(hb > 0 && J[0] != 0 && J[1] != 0 && J[2] != 0);
    double expect[8] = {0};
    int s21 = slot(t, 2, 1), s32 = slot(t, 3, 2), s31 = slot(t, 3, 1);
    CHECK(n_packed == 3 && s21 >= 0 && s32 >= 0 && s31 >= 0);
    if (s21 >= 0) expect[s21] = hb * J[2] * J[1];
    double worst = 0;
    for (int q = 0; q < n_packed && q < 8; q++) worst = fmax(worst, fabs(t->Lp[q] - expect[q]));
    for (int a = 0; a < 3; a++) worst = fmax(worst, fabs(t->diag[a] - hb * J[a] * J[a]));
    worst = fmax(worst, fabs(t->diag[3]));
    printf("h b J J^T over DOFs 0-2 (two trees): worst entry error %.2e (scale %.2e); entries (3,2) %.2e, "
           "(3,1) %.2e\n",
           worst, hb * J[2] * J[2], s32 >= 0 ? t->Lp[s32] : NAN, s31 >= 0 ? t->Lp[s31] : NAN);
    CHECK(worst <= 1e-15 * hb * (J[0] * J[0] + J[1] * J[1] + J[2] * J[2]));
    occ_data_free(d);
    occ_model_free(m);
    return check_report("test_muscle_rows");
}
