/* state.c - a simulation's state written to a file and read back (sim.h: occ_data_state_save,
 * occ_data_state_load): the settled state that later runs start from. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "physics/sim_internal.h"

enum { BODY_VALUES = 19, ODE_VALUES = 13, MUSCLE_VALUES = 3, FORMAT_VERSION = 2 };

static long body_values(const occ_data *d) { return (long)BODY_VALUES * d->model->n_bodies; }
static long muscle_values(const occ_data *d) { return (long)MUSCLE_VALUES * d->model->n_muscles; }

/* How many merged clusters (ODE bodies shared by several bodies) there are: their tops. */
static long merged_clusters(const occ_data *d)
{
    long n = 0;
    for (int b = 0; b < d->model->n_bodies; b++) n += d->merged[b] && d->owner[b] == b;
    return n;
}

/* An ODE body's state: position, quaternion, linear and angular velocity (ODE_VALUES). */
static void pack_ode(dBodyID id, double *v)
{
    const dReal *x = dBodyGetPosition(id), *q = dBodyGetQuaternion(id);
    const dReal *lv = dBodyGetLinearVel(id), *av = dBodyGetAngularVel(id);
    for (int i = 0; i < 3; i++) v[i] = x[i], v[7 + i] = lv[i], v[10 + i] = av[i];
    for (int i = 0; i < 4; i++) v[3 + i] = q[i];
}

static void unpack_ode(dBodyID id, const double *v)
{
    dBodySetPosition(id, v[0], v[1], v[2]);
    dQuaternion q = {v[3], v[4], v[5], v[6]};
    dBodySetQuaternion(id, q);
    dBodySetLinearVel(id, v[7], v[8], v[9]);
    dBodySetAngularVel(id, v[10], v[11], v[12]);
}

/* Per body: its COM position, its axes as a quaternion, its COM velocity and angular velocity,
 * and the last step's accelerations (the channels at the first sample read them). A body with
 * its own ODE body: exactly that body's state. */
static void pack_bodies(const occ_data *d, double *v)
{
    for (int b = 0; b < d->model->n_bodies; b++, v += BODY_VALUES) {
        pack_ode(d->body[b], v);
        if (d->merged[b]) {
            double R[9];
            body_frame(d, b, v, R);
            dMatrix3 M = {R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0};
            dRtoQ(M, v + 3);
            body_com_velocity(d, b, v + 7);
        }
        memcpy(v + 13, d->acc + 3 * b, 3 * sizeof(double));
        memcpy(v + 16, d->angacc + 3 * b, 3 * sizeof(double));
    }
}

/* Per merged cluster (cluster order): its ODE body's state, exactly. */
static void pack_clusters(const occ_data *d, double *v)
{
    for (int b = 0; b < d->model->n_bodies; b++)
        if (d->merged[b] && d->owner[b] == b) pack_ode(d->body[b], v), v += ODE_VALUES;
}

/* The bodies' states; a merged cluster's ODE body from its section (`clusters`, exact) or, in a
 * state saved without merging (NULL), from its top's COM state. */
static void unpack_bodies(occ_data *d, const double *v, const double *clusters)
{
    for (int b = 0; b < d->model->n_bodies; b++, v += BODY_VALUES) {
        if (!d->merged[b]) unpack_ode(d->body[b], v);
        else if (d->owner[b] == b && clusters) unpack_ode(d->body[b], clusters), clusters += ODE_VALUES;
        else if (d->owner[b] == b) {
            dQuaternion q = {v[3], v[4], v[5], v[6]};
            dMatrix3 M;
            dQtoR(q, M);
            double R[9] = {M[0], M[1], M[2], M[4], M[5], M[6], M[8], M[9], M[10]};
            set_body_state(d, b, v, R, v + 7, v + 10);
        }
        memcpy(d->acc + 3 * b, v + 13, 3 * sizeof(double));
        memcpy(d->angacc + 3 * b, v + 16, 3 * sizeof(double));
    }
}

static void write_values(FILE *f, const char *name, const double *v, long n)
{
    fprintf(f, "section %s %ld\n", name, n);
    for (long i = 0; i < n; i++) fprintf(f, "%.17g%c", v[i], (i % 8 == 7 || i == n - 1) ? '\n' : ' ');
}

int occ_data_state_save(const occ_data *d, const char *path, const occ_state_section *extra, int n_extra, char *err,
                        size_t errlen)
{
    long nb = body_values(d), nm = muscle_values(d), nc = ODE_VALUES * merged_clusters(d);
    double *v = malloc(sizeof(double) * (size_t)(nb + nm + nc + 1));
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = v ? fopen(tmp, "w") : NULL;
    if (!f) {
        snprintf(err, errlen, "%s: cannot write the state: %s", path, v ? strerror(errno) : "out of memory");
        free(v);
        return 1;
    }
    pack_bodies(d, v);
    pack_clusters(d, v + nb + nm);
    for (int i = 0; i < d->model->n_muscles; i++) {
        const occ_muscle_state *ms = &d->muscle[i];
        double *m = v + nb + (long)MUSCLE_VALUES * i;
        m[0] = ms->excitation, m[1] = ms->activation, m[2] = ms->fiber_length;
    }
    fprintf(f, "occusim-state %d\nmodel %s\nbodies %d\nmuscles %d\ntime %.17g\n", FORMAT_VERSION, d->model->name,
            d->model->n_bodies, d->model->n_muscles, d->time);
    write_values(f, "bodies", v, nb);
    write_values(f, "muscles", v + nb, nm);
    write_values(f, "clusters", v + nb + nm, nc);
    for (int s = 0; s < n_extra; s++) write_values(f, extra[s].name, extra[s].values, extra[s].n);
    fprintf(f, "end\n");
    free(v);
    int bad = ferror(f);
    bad |= fflush(f) != 0 || fsync(fileno(f)) != 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        snprintf(err, errlen, "%s: cannot write the state: %s", path, strerror(errno));
        remove(tmp);
        return 1;
    }
    return 0;
}

/* Reads "section NAME N" and N numbers into v (capacity n_expected); 0 with a message. With
 * `loose` (the merged clusters) N may also be 0, or any count when n_expected is 0 (the values
 * are then skipped); *n_read gets N. */
static int read_section_n(FILE *f, const char *path, const char *name, double *v, long n_expected, int loose,
                          long *n_read, char *err, size_t errlen)
{
    char got[128];
    long n;
    if (fscanf(f, " section %127s %ld", got, &n) != 2 || strcmp(got, name) != 0 ||
        !(n == n_expected || (loose && (n == 0 || n_expected == 0)))) {
        snprintf(err, errlen, "%s: expected section '%s' of %ld values (the state belongs to another model or run setup)",
                 path, name, n_expected);
        return 0;
    }
    for (long i = 0; i < n; i++) {
        double x;
        if (fscanf(f, "%lf", &x) != 1 || !isfinite(x)) {
            snprintf(err, errlen, "%s: section '%s': value %ld is missing or not finite", path, name, i + 1);
            return 0;
        }
        if (i < n_expected) v[i] = x;
    }
    *n_read = n;
    return 1;
}

static int read_section(FILE *f, const char *path, const char *name, double *v, long n_expected, char *err,
                        size_t errlen)
{
    long n;
    return read_section_n(f, path, name, v, n_expected, 0, &n, err, errlen);
}

int occ_data_state_load(occ_data *d, const char *path, const occ_state_section *extra, int n_extra, char *err,
                        size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot read the state: %s", path, strerror(errno));
        return 2;
    }
    const occ_model *m = d->model;
    long nb = body_values(d), nm = muscle_values(d), nc = ODE_VALUES * merged_clusters(d), nc_read = 0;
    double *v = malloc(sizeof(double) * (size_t)(nb + nm + nc + 1)), t;
    char model[128];
    int version, n_bodies, n_muscles;
    int ok = v && fscanf(f, "occusim-state %d model %127s bodies %d muscles %d time %lf", &version, model, &n_bodies,
                         &n_muscles, &t) == 5;
    if (!ok) snprintf(err, errlen, "%s: not an occusim state file", path);
    else if (version < 1 || version > FORMAT_VERSION || strcmp(model, m->name) != 0 || n_bodies != m->n_bodies ||
             n_muscles != m->n_muscles) {
        snprintf(err, errlen, "%s: the state is of model '%s' (%d bodies, %d muscles, format %d), not of '%s'", path,
                 model, n_bodies, n_muscles, version, m->name);
        ok = 0;
    }
    ok = ok && read_section(f, path, "bodies", v, nb, err, errlen) &&
         read_section(f, path, "muscles", v + nb, nm, err, errlen);
    /* format 1 had no merged clusters; a state saved with another merge_fixed has none or
     * other ones, and the bodies' own states stand in */
    ok = ok && (version < 2 || read_section_n(f, path, "clusters", v + nb + nm, nc, 1, &nc_read, err, errlen));
    for (int s = 0; ok && s < n_extra; s++)
        ok = read_section(f, path, extra[s].name, extra[s].values, extra[s].n, err, errlen);
    if (ok) {
        unpack_bodies(d, v, nc_read == nc && nc > 0 ? v + nb + nm : NULL);
        for (int i = 0; i < m->n_muscles; i++) {
            const double *mv = v + nb + (long)MUSCLE_VALUES * i;
            d->muscle[i].excitation = mv[0];
            d->muscle[i].activation = mv[1];
            d->muscle[i].fiber_length = mv[2];
        }
        occ_data_set_time(d, t);
        if (sim_update_joints(d) || sim_restart_muscles(d) || sim_damping_refresh(d)) {
            snprintf(err, errlen, "%s: %s", path, d->error);
            ok = 0;
        }
    }
    free(v);
    fclose(f);
    return ok ? 0 : 2;
}
