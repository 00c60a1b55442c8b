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

enum { BODY_VALUES = 19, MUSCLE_VALUES = 3, FORMAT_VERSION = 1 };

static long body_values(const occ_data *d) { return (long)BODY_VALUES * d->model->n_bodies; }
static long muscle_values(const occ_data *d) { return (long)MUSCLE_VALUES * d->model->n_muscles; }

/* Per body: position, quaternion, linear and angular velocity, and the last step's
 * accelerations (the channels at the first sample read them). */
static void pack_bodies(const occ_data *d, double *v)
{
    for (int b = 0; b < d->model->n_bodies; b++, v += BODY_VALUES) {
        const dReal *x = dBodyGetPosition(d->body[b]), *q = dBodyGetQuaternion(d->body[b]);
        const dReal *lv = dBodyGetLinearVel(d->body[b]), *av = dBodyGetAngularVel(d->body[b]);
        for (int i = 0; i < 3; i++) {
            v[i] = x[i];
            v[7 + i] = lv[i];
            v[10 + i] = av[i];
            v[13 + i] = d->acc[3 * b + i];
            v[16 + i] = d->angacc[3 * b + i];
        }
        for (int i = 0; i < 4; i++) v[3 + i] = q[i];
    }
}

static void unpack_bodies(occ_data *d, const double *v)
{
    for (int b = 0; b < d->model->n_bodies; b++, v += BODY_VALUES) {
        dBodySetPosition(d->body[b], v[0], v[1], v[2]);
        dQuaternion q = {v[3], v[4], v[5], v[6]};
        dBodySetQuaternion(d->body[b], q);
        dBodySetLinearVel(d->body[b], v[7], v[8], v[9]);
        dBodySetAngularVel(d->body[b], v[10], v[11], v[12]);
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
    long nb = body_values(d), nm = muscle_values(d);
    double *v = malloc(sizeof(double) * (size_t)(nb + nm + 1));
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = v ? fopen(tmp, "w") : NULL;
    if (!f) {
        snprintf(err, errlen, "%s: cannot write the state: %s", path, v ? strerror(errno) : "out of memory");
        free(v);
        return 1;
    }
    pack_bodies(d, v);
    for (int i = 0; i < d->model->n_muscles; i++) {
        const occ_muscle_state *ms = &d->muscle[i];
        double *m = v + nb + (long)MUSCLE_VALUES * i;
        m[0] = ms->excitation, m[1] = ms->activation, m[2] = ms->fiber_length;
    }
    fprintf(f, "occusim-state %d\nmodel %s\nbodies %d\nmuscles %d\ntime %.17g\n", FORMAT_VERSION, d->model->name,
            d->model->n_bodies, d->model->n_muscles, d->time);
    write_values(f, "bodies", v, nb);
    write_values(f, "muscles", v + nb, nm);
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

/* Reads "section NAME N" and N numbers into v (capacity n_expected); 0 with a message. */
static int read_section(FILE *f, const char *path, const char *name, double *v, long n_expected, char *err,
                        size_t errlen)
{
    char got[128];
    long n;
    if (fscanf(f, " section %127s %ld", got, &n) != 2 || strcmp(got, name) != 0 || n != n_expected) {
        snprintf(err, errlen, "%s: expected section '%s' of %ld values (the state belongs to another model or run setup)",
                 path, name, n_expected);
        return 0;
    }
    for (long i = 0; i < n; i++)
        if (fscanf(f, "%lf", &v[i]) != 1 || !isfinite(v[i])) {
            snprintf(err, errlen, "%s: section '%s': value %ld is missing or not finite", path, name, i + 1);
            return 0;
        }
    return 1;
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
    long nb = body_values(d), nm = muscle_values(d);
    double *v = malloc(sizeof(double) * (size_t)(nb + nm + 1)), t;
    char model[128];
    int version, n_bodies, n_muscles;
    int ok = v && fscanf(f, "occusim-state %d model %127s bodies %d muscles %d time %lf", &version, model, &n_bodies,
                         &n_muscles, &t) == 5;
    if (!ok) snprintf(err, errlen, "%s: not an occusim state file", path);
    else if (version != FORMAT_VERSION || strcmp(model, m->name) != 0 || n_bodies != m->n_bodies ||
             n_muscles != m->n_muscles) {
        snprintf(err, errlen, "%s: the state is of model '%s' (%d bodies, %d muscles, format %d), not of '%s'", path,
                 model, n_bodies, n_muscles, version, m->name);
        ok = 0;
    }
    ok = ok && read_section(f, path, "bodies", v, nb, err, errlen) &&
         read_section(f, path, "muscles", v + nb, nm, err, errlen);
    for (int s = 0; ok && s < n_extra; s++)
        ok = read_section(f, path, extra[s].name, extra[s].values, extra[s].n, err, errlen);
    if (ok) {
        unpack_bodies(d, v);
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
