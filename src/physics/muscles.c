/* muscles.c - muscle states in the step: forces along the paths, activation, fibre lengths. */
#include <math.h>

#include "muscle/path.h"
#include "physics/sim_internal.h"

/* The muscle's path at the current state: length, rate and via positions. */
static void evaluate_path(occ_data *d, int i)
{
    occ_muscle_state *ms = &d->muscle[i];
    occ_path_eval(d, &d->model->muscles[i], &ms->length, &ms->velocity, d->via_pos + 3 * d->via_first[i],
                  d->via_dir + 3 * d->via_first[i]);
}

/* The muscle's mechanics from its path (evaluate_path) and activation, into its state record. */
static int evaluate_mechanics(occ_data *d, int i)
{
    const occ_model_muscle *mm = &d->model->muscles[i];
    occ_muscle_state *ms = &d->muscle[i];
    int rc;
    if (mm->mech.p.ignore_tendon_compliance) {
        rc = occ_muscle_rigid(&mm->mech, ms->length, ms->velocity, ms->activation, &ms->out);
        ms->fiber_length = ms->out.fiber_length;
    } else {
        rc = occ_muscle_compliant(&mm->mech, ms->fiber_length, ms->length, ms->velocity, ms->activation, &ms->out);
    }
    if (rc) return sim_fail(d, "t = %.6f s: muscle '%s': its mechanics failed (status %d)", d->time, mm->name, rc);
    return 0;
}

/* Initial activation and fibre lengths at the current posture. */
int sim_start_muscles(occ_data *d)
{
    for (int i = 0; i < d->model->n_muscles; i++) {
        const occ_muscle *m = &d->model->muscles[i].mech;
        occ_muscle_state *ms = &d->muscle[i];
        if (ms->activation < m->p.minimum_activation) ms->activation = ms->excitation = m->p.minimum_activation;
        evaluate_path(d, i);
        if (!m->p.ignore_tendon_compliance &&
            occ_muscle_equilibrium(m, ms->length, ms->activation, &ms->fiber_length) != 0)
            return sim_fail(d, "muscle '%s': no equilibrium fibre length at path length %g m",
                        d->model->muscles[i].name, ms->length);
        if (evaluate_mechanics(d, i)) return 1;
    }
    return 0;
}

/* Paths and mechanics at the current state, the activations and fibre lengths as they are (a
 * restored state). */
int sim_restart_muscles(occ_data *d)
{
    for (int i = 0; i < d->model->n_muscles; i++) {
        evaluate_path(d, i);
        if (evaluate_mechanics(d, i)) return 1;
    }
    return 0;
}

/* After a step: activation over the step, compliant fibre lengths, mechanics at the new state. */
int sim_advance_muscles(occ_data *d, double h)
{
    for (int i = 0; i < d->model->n_muscles; i++) {
        const occ_model_muscle *mm = &d->model->muscles[i];
        occ_muscle_state *ms = &d->muscle[i];
        occ_mt_input start = {ms->length, ms->velocity, ms->activation};
        ms->activation = occ_muscle_activation_step(&mm->mech, ms->activation, ms->excitation, h);
        evaluate_path(d, i);
        if (!mm->mech.p.ignore_tendon_compliance) {
            occ_mt_input end = {ms->length, ms->velocity, ms->activation};
            if (occ_muscle_compliant_step(&mm->mech, &ms->fiber_length, h, &start, &end, NULL) != 0)
                return sim_fail(d, "t = %.6f s: muscle '%s': the fibre-length step failed", d->time, mm->name);
        }
        if (evaluate_mechanics(d, i)) return 1;
    }
    return 0;
}

/* The muscles' forces, evaluated at the current state, along their paths. */
void sim_apply_muscles(occ_data *d)
{
    /* a muscle whose velocity slope is implicit gets its tension from the damping solve */
    for (int i = 0; i < d->model->n_muscles; i++)
        if (d->muscle[i].out.force > 0 && !sim_muscle_damping_takes(d, i))
            occ_path_apply(d, &d->model->muscles[i], d->muscle[i].out.force, d->via_pos + 3 * d->via_first[i],
                           d->via_dir + 3 * d->via_first[i]);
}

const occ_muscle_state *occ_data_muscle(const occ_data *d, int i) { return &d->muscle[i]; }

int occ_data_set_excitation(occ_data *d, int i, double u)
{
    if (i < 0 || i >= d->model->n_muscles) return sim_fail(d, "muscle index %d out of range", i);
    if (!isfinite(u)) return sim_fail(d, "muscle '%s': excitation is not finite", d->model->muscles[i].name);
    const occ_muscle *m = &d->model->muscles[i].mech;
    d->muscle[i].excitation = fmin(1.0, fmax(m->p.minimum_activation, u));
    return 0;
}

int occ_data_set_activation(occ_data *d, int i, double a)
{
    if (occ_data_set_excitation(d, i, a)) return 1;
    occ_muscle_state *ms = &d->muscle[i];
    ms->activation = ms->excitation;
    const occ_muscle *m = &d->model->muscles[i].mech;
    if (!m->p.ignore_tendon_compliance &&
        occ_muscle_equilibrium(m, ms->length, ms->activation, &ms->fiber_length) != 0)
        return sim_fail(d, "muscle '%s': no equilibrium fibre length at path length %g m", d->model->muscles[i].name,
                    ms->length);
    return evaluate_mechanics(d, i); /* the path has not moved since it was evaluated */
}

double occ_data_moment_arm(const occ_data *d, int muscle, int joint, const double axis[3])
{
    return occ_path_moment_arm(d->model, d, &d->model->muscles[muscle], joint, axis);
}
