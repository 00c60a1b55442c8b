/* control.c - the controller set: creation, the per-step combination, channels, the postural
 * baseline; see control.h. The kinds live in reflex.c, putra.c, zheng.c, happee.c, lumbar.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/control_internal.h"
#include "math/rot.h"

static const char *const kind_names[] = {"postural", "reflex", "lambda", "putra", "zheng", "happee", "lumbar"};
enum { N_KINDS = (int)(sizeof kind_names / sizeof kind_names[0]) };

const char *occ_controller_kind_name(occ_controller_kind k)
{
    return (int)k >= 0 && (int)k < N_KINDS ? kind_names[k] : NULL;
}

int occ_controller_kind_from_name(const char *name)
{
    for (int k = 0; k < N_KINDS; k++)
        if (name && strcmp(name, kind_names[k]) == 0) return k;
    return -1;
}

occ_controller_def occ_controller_def_default(occ_controller_kind kind)
{
    occ_controller_def d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    snprintf(d.name, sizeof d.name, "%s", occ_controller_kind_name(kind) ? occ_controller_kind_name(kind) : "?");
    snprintf(d.chain.head, sizeof d.chain.head, "head");
    d.delay_mode = OCC_DELAY_LINEAR;
    d.hold_lead = kind == OCC_CTRL_LUMBAR ? 0.0 : 0.5;
    d.baseline.postural = (kind == OCC_CTRL_POSTURAL || kind == OCC_CTRL_HAPPEE || kind == OCC_CTRL_ZHENG)
                              ? OCC_POSTURAL_BALANCE
                              : OCC_POSTURAL_NONE;
    d.baseline.cocontraction = kind == OCC_CTRL_HAPPEE ? 0.01 : 0.0;
    d.reflex = (occ_reflex_def){0.05, 0.025, 1.0};
    d.lambda = (occ_lambda_def){2.0, 1.0, 0.025, 0};
    d.putra.apf = d.putra.mlf = 1;
    d.putra.apf_kp = 0.60 / 100;                /* %/rad -> 1/rad */
    d.putra.apf_kd = 412.62 / 100 * 1e-3;       /* %/(rad/ms) -> 1/(rad/s) = s/rad */
    d.putra.apf_ki = 0;
    d.putra.apf_delay = 0.015;
    d.putra.mlf_kp = 0.45 / 100 * 1e3;          /* %/mm -> 1/m */
    d.putra.mlf_kd = 6.71 / 100 * 1e3 * 1e-3;   /* %/(mm/ms) -> 1/(m/s) = s/m */
    d.putra.mlf_ki = 0;
    d.putra.mlf_delay = 0.05321;
    snprintf(d.putra.head_point, sizeof d.putra.head_point, "head_cg");
    d.zheng = (occ_zheng_def){0.65, 0.65, 1.0, 10.0, 0.013, 20.0, 0.001, 100.0, 10.0, 1.0};
    d.happee = (occ_happee_def){{2, 1, 1}, {10, 5, 5}, {0, 0, 0}, {0, 0}, 20.0, 0.5, 0.020, 0.013};
    d.lumbar = (occ_lumbar_def){"", 200, 20, 160, 20, 0, 0.025, 0, 0.013, 0, 0.25};
    return d;
}

int occ_ctrl_channel(occ_controller_set *s, ctrl *c, const char *signal, const char *unit, char *err,
                     size_t errlen)
{
    if (s->n_channels == s->cap_channels) {
        int cap = s->cap_channels ? 2 * s->cap_channels : 16;
        void *a = realloc(s->ch_name, sizeof *s->ch_name * (size_t)cap);
        if (a) s->ch_name = a;
        void *b = realloc(s->ch_unit, sizeof *s->ch_unit * (size_t)cap);
        if (b) s->ch_unit = b;
        void *v = realloc(s->ch_value, sizeof *s->ch_value * (size_t)cap);
        if (v) s->ch_value = v;
        if (!a || !b || !v) {
            snprintf(err, errlen, "out of memory");
            return -1;
        }
        s->cap_channels = cap;
    }
    int i = s->n_channels++;
    snprintf(s->ch_name[i], sizeof s->ch_name[i], "ctrl.%s.%s", c->def.name, signal);
    snprintf(s->ch_unit[i], sizeof s->ch_unit[i], "%s", unit);
    s->ch_value[i] = 0;
    return i;
}

int occ_ctrl_need_synergy(ctrl *c, const occ_model *m, const occ_data *d, char *err, size_t errlen)
{
    if (c->has_synergy) return 1;
    if (occ_synergy_compute(m, d, &c->def.chain, &c->syn, err, errlen)) return 0;
    c->has_synergy = 1;
    for (int k = 0; k < OCC_DIR_COUNT; k++) {
        c->tuning[k] = calloc((size_t)m->n_muscles, sizeof(double));
        if (!c->tuning[k]) {
            snprintf(err, errlen, "out of memory");
            return 0;
        }
        double mx = 0;
        for (int i = 0; i < m->n_muscles; i++) mx = fmax(mx, c->syn.pattern[k][i]);
        for (int i = 0; i < m->n_muscles; i++) c->tuning[k][i] = mx > 0 ? c->syn.pattern[k][i] / mx : 0;
    }
    return 1;
}

/* Axis k's positive and negative directions. */
static const int dir_pos[3] = {OCC_DIR_RIGHT_BEND, OCC_DIR_LEFT_TWIST, OCC_DIR_EXTENSION};
static const int dir_neg[3] = {OCC_DIR_LEFT_BEND, OCC_DIR_RIGHT_TWIST, OCC_DIR_FLEXION};

void occ_ctrl_moment_to_u(const ctrl *c, int n, const double M[3], double *u)
{
    for (int k = 0; k < 3; k++) {
        if (M[k] == 0) continue;
        const double *p = c->syn.pattern[M[k] > 0 ? dir_pos[k] : dir_neg[k]];
        double s = fabs(M[k]);
        for (int i = 0; i < n; i++) u[i] += s * p[i];
    }
}

void occ_ctrl_tuning_to_u(const ctrl *c, int n, const double S[3], double *u)
{
    for (int k = 0; k < 3; k++) {
        if (S[k] == 0) continue;
        const double *p = c->tuning[S[k] > 0 ? dir_pos[k] : dir_neg[k]];
        double s = fabs(S[k]);
        for (int i = 0; i < n; i++) u[i] += s * p[i];
    }
}

occ_delay *occ_ctrl_delay(const ctrl *c, double delay, double h, int channels, char *err, size_t errlen)
{
    if (!(c->def.hold_lead >= 0) || !isfinite(c->def.hold_lead)) {
        snprintf(err, errlen, "hold_lead must be a finite number >= 0 (steps)");
        return NULL;
    }
    occ_delay_def dd = occ_delay_def_default();
    dd.delay = fmax(delay - c->def.hold_lead * h, 0.0);
    dd.step = h;
    dd.channels = channels;
    dd.mode = c->def.delay_mode;
    return occ_delay_create(&dd, err, errlen);
}

void occ_ctrl_rotation_error(const double R0[9], const double R[9], double rv[3])
{
    double D[9];
    occ_mat_mult(R, R0, D); /* R R0^T: the rotation since the reference, world axes */
    occ_mat_to_rotvec(D, rv);
}

int occ_ctrl_settled(const occ_data *d) { return occ_data_time(d) >= -1e-9; }

/* The baseline excitation of a controller: postural pattern plus cocontraction. */
static int make_baseline(ctrl *c, const occ_model *m, const occ_data *d, char *err, size_t errlen)
{
    int n = m->n_muscles;
    c->baseline = calloc((size_t)(n ? n : 1), sizeof(double));
    if (!c->baseline) {
        snprintf(err, errlen, "out of memory");
        return 0;
    }
    const occ_baseline_def *b = &c->def.baseline;
    if (b->cocontraction < 0 || b->cocontraction > 1) {
        snprintf(err, errlen, "cocontraction %g is outside [0, 1]", b->cocontraction);
        return 0;
    }
    if (b->postural == OCC_POSTURAL_NONE && b->cocontraction == 0) return 1;
    if (n == 0) {
        snprintf(err, errlen, "a postural or cocontraction baseline needs muscles: the model has none");
        return 0;
    }
    if (b->postural == OCC_POSTURAL_BALANCE) {
        double res;
        if (occ_balance_activation(m, d, &c->def.chain, c->baseline, &res, NULL, err, errlen)) return 0;
    } else if (b->postural == OCC_POSTURAL_SYNERGY) {
        if (!occ_ctrl_need_synergy(c, m, d, err, errlen)) return 0;
        memcpy(c->baseline, c->syn.postural, sizeof(double) * (size_t)n);
    }
    if (b->cocontraction > 0) {
        if (!occ_ctrl_need_synergy(c, m, d, err, errlen)) return 0;
        for (int i = 0; i < n; i++) c->baseline[i] += b->cocontraction * c->syn.cocontraction[i];
    }
    return 1;
}

static int postural_step(ctrl *c, occ_controller_set *s, const occ_model *m, occ_data *d, double *u)
{
    return 0; /* the baseline alone (added by the set) */
}

static void free_ctrl(ctrl *c)
{
    if (c->free_state) c->free_state(c->state);
    for (int k = 0; k < OCC_DIR_COUNT; k++) free(c->tuning[k]);
    if (c->has_synergy) occ_synergy_info_free(&c->syn);
    free(c->baseline);
}

void occ_controller_set_free(occ_controller_set *s)
{
    if (!s) return;
    for (int i = 0; i < s->n; i++) free_ctrl(&s->c[i]);
    free(s->c);
    free(s->u);
    free(s->ch_name);
    free(s->ch_unit);
    free(s->ch_value);
    free(s);
}

/* Whether a controller refers to the head-base chain (synergies, head sensing, baseline). */
static int needs_chain(const occ_controller_def *d)
{
    if (d->kind == OCC_CTRL_LUMBAR) return 0;
    if (d->baseline.postural != OCC_POSTURAL_NONE || d->baseline.cocontraction != 0) return 1;
    return d->kind == OCC_CTRL_POSTURAL || d->kind == OCC_CTRL_ZHENG || d->kind == OCC_CTRL_HAPPEE ||
           (d->kind == OCC_CTRL_PUTRA && d->putra.apf);
}

static int init_kind(ctrl *c, occ_controller_set *s, char *err, size_t errlen)
{
    switch (c->def.kind) {
    case OCC_CTRL_POSTURAL: c->step = postural_step; return 1;
    case OCC_CTRL_REFLEX: return occ_ctrl_reflex_init(c, s, err, errlen);
    case OCC_CTRL_LAMBDA: return occ_ctrl_lambda_init(c, s, err, errlen);
    case OCC_CTRL_PUTRA: return occ_ctrl_putra_init(c, s, err, errlen);
    case OCC_CTRL_ZHENG: return occ_ctrl_zheng_init(c, s, err, errlen);
    case OCC_CTRL_HAPPEE: return occ_ctrl_happee_init(c, s, err, errlen);
    case OCC_CTRL_LUMBAR: return occ_ctrl_lumbar_init(c, s, err, errlen);
    }
    snprintf(err, errlen, "unknown controller kind %d", (int)c->def.kind);
    return 0;
}

/* With a baseline, the activations start at it (and so do the excitations): the run starts
 * balanced instead of with a transient while the activations rise to it. */
static int start_in_balance(occ_controller_set *s, char *err, size_t errlen)
{
    int any = 0;
    for (int k = 0; k < s->n; k++) {
        const occ_baseline_def *b = &s->c[k].def.baseline;
        any |= s->c[k].def.kind != OCC_CTRL_LUMBAR && (b->postural != OCC_POSTURAL_NONE || b->cocontraction > 0);
    }
    if (!any) return 1;
    occ_controller_set_initial_excitation(s, s->u, s->model->n_muscles);
    for (int i = 0; i < s->model->n_muscles; i++)
        if (occ_data_set_activation(s->data, i, s->u[i])) {
            snprintf(err, errlen, "controllers: %s", occ_data_error(s->data));
            return 0;
        }
    return 1;
}

occ_controller_set *occ_controller_set_create(const occ_model *m, occ_data *d, const occ_controller_def *defs,
                                              int n, double h, char *err, size_t errlen)
{
    if (!(h > 0) || !isfinite(h) || n < 0 || (n > 0 && !defs)) {
        snprintf(err, errlen, "controllers: invalid step %g or list", h);
        return NULL;
    }
    occ_controller_set *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    s->model = m;
    s->data = d;
    s->h = h;
    s->c = calloc((size_t)(n ? n : 1), sizeof *s->c);
    s->u = calloc((size_t)(m->n_muscles ? m->n_muscles : 1), sizeof *s->u);
    if (!s->c || !s->u) {
        snprintf(err, errlen, "out of memory");
        occ_controller_set_free(s);
        return NULL;
    }
    char msg[400];
    for (int i = 0; i < n; i++) {
        ctrl *c = &s->c[i];
        c->def = defs[i];
        s->n = i + 1;
        c->channel0 = s->n_channels;
        msg[0] = 0;
        int ok = !needs_chain(&c->def) || occ_chain_resolve(m, &c->def.chain, &c->chain, msg, sizeof msg);
        ok = ok && (c->def.kind == OCC_CTRL_LUMBAR || make_baseline(c, m, d, msg, sizeof msg));
        ok = ok && init_kind(c, s, msg, sizeof msg);
        if (!ok) {
            if (c->def.line > 0) snprintf(err, errlen, "line %d: controller '%s': %s", c->def.line, c->def.name, msg);
            else snprintf(err, errlen, "controller '%s': %s", c->def.name, msg);
            occ_controller_set_free(s);
            return NULL;
        }
    }
    if (!start_in_balance(s, err, errlen)) {
        occ_controller_set_free(s);
        return NULL;
    }
    return s;
}

int occ_controller_step(occ_controller_set *s, const occ_model *m, occ_data *d)
{
    int nm = m->n_muscles;
    int has_muscle_ctrl = 0;
    for (int i = 0; i < nm; i++) s->u[i] = 0;
    for (int k = 0; k < s->n; k++) {
        ctrl *c = &s->c[k];
        if (c->def.kind != OCC_CTRL_LUMBAR) {
            has_muscle_ctrl = 1;
            for (int i = 0; i < nm; i++) s->u[i] += c->baseline[i];
        }
        if (c->step(c, s, m, d, s->u)) return 1;
    }
    if (!has_muscle_ctrl) return 0; /* torque controllers only: the excitations are left alone */
    for (int i = 0; i < nm; i++) {
        if (!isfinite(s->u[i])) {
            snprintf(s->err, sizeof s->err, "t = %.6f s: muscle '%s': the controllers' excitation is not finite",
                     occ_data_time(d), m->muscles[i].name);
            return 1;
        }
        /* comparisons rather than fmin/fmax, which are library calls here; equal for finite u */
        double a_min = m->muscles[i].mech.p.minimum_activation, v = s->u[i];
        v = v < a_min ? a_min : v;
        s->u[i] = v > 1.0 ? 1.0 : v;
        if (occ_data_set_excitation(d, i, s->u[i])) {
            snprintf(s->err, sizeof s->err, "%s", occ_data_error(d));
            return 1;
        }
    }
    return 0;
}

const char *occ_controller_set_error(const occ_controller_set *s) { return s->err; }
int occ_controller_set_n_channels(const occ_controller_set *s) { return s->n_channels; }

const char *occ_controller_set_channel_name(const occ_controller_set *s, int i)
{
    return i >= 0 && i < s->n_channels ? s->ch_name[i] : NULL;
}

const char *occ_controller_set_channel_unit(const occ_controller_set *s, int i)
{
    return i >= 0 && i < s->n_channels ? s->ch_unit[i] : NULL;
}

double occ_controller_set_channel_value(const occ_controller_set *s, int i)
{
    return i >= 0 && i < s->n_channels ? s->ch_value[i] : NAN;
}

double occ_controller_set_excitation(const occ_controller_set *s, int i)
{
    return i >= 0 && i < s->model->n_muscles ? s->u[i] : NAN;
}

int occ_controller_set_initial_excitation(const occ_controller_set *s, double *out, int n)
{
    const occ_model *m = s->model;
    if (n != m->n_muscles) return 1;
    for (int i = 0; i < n; i++) {
        double u = 0;
        for (int k = 0; k < s->n; k++)
            if (s->c[k].baseline) u += s->c[k].baseline[i];
        out[i] = fmin(1.0, fmax(m->muscles[i].mech.p.minimum_activation, u));
    }
    return 0;
}

void occ_ctrl_head_point(const occ_model *m, int head, double out[3])
{
    int pt = occ_model_point(m, "head_cg");
    const double *src = (pt >= 0 && m->points[pt].body == head) ? m->points[pt].pos : m->bodies[head].com;
    memcpy(out, src, 3 * sizeof(double));
}

int occ_ctrl_vestibular_init(occ_vestibular *v, double h, double *canal_gain, char *err, size_t errlen)
{
    occ_vestibular_def vd = occ_vestibular_def_default(OCC_AFFERENT_REGULAR);
    vd.disc.step = h;
    if (occ_vestibular_init(v, &vd, err, errlen)) return 0;
    *canal_gain = occ_canal_midband_gain(&vd.canal) * 180.0 / 3.14159265358979323846;
    return 1;
}
