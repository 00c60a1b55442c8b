/* fit_eval.c - the objective of a fit at one parameter vector; see fit_eval.h. */
#include "batch/fit_eval.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "occusim/rating.h"
#include "occusim/run.h"
#include "report/rp_eval.h"
#include "util/errf.h"

struct fit_evaluator {
    const fit_spec *spec;
    int reload;                         /* parameters change the model: load it every time */
    occ_model *models[FIT_MAX_CASES];   /* per case, loaded at its first evaluation */
    char dirs[FIT_MAX_CASES][FIT_PATH]; /* per case run folder */
    char values[FIT_MAX_PARAMS][32];    /* the parameters as override text */
    occ_override ov[FIT_MAX_PARAMS + FIT_MAX_SETS];
};

fit_evaluator *fit_evaluator_create(const fit_spec *spec, const char *work_dir, char *err, size_t errlen)
{
    fit_evaluator *e = calloc(1, sizeof *e);
    if (!e) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    e->spec = spec;
    for (int i = 0; i < spec->n_params; i++) {
        const char *p = spec->params[i].path;
        e->reload |= strncmp(p, "model", 5) == 0 || strncmp(p, "seat", 4) == 0;
    }
    for (int c = 0; c < spec->n_cases; c++)
        snprintf(e->dirs[c], sizeof e->dirs[c], "%.1900s/%d_%.100s", work_dir, c, spec->cases[c].name);
    return e;
}

void fit_evaluator_free(fit_evaluator *e)
{
    if (!e) return;
    for (int c = 0; c < FIT_MAX_CASES; c++) occ_model_free(e->models[c]);
    free(e);
}

/* (RMS(model - ref) / RMS(ref))^2 over the reference samples the model overlaps. */
static int rms_error(const rp_plotdata *p, double *out, char *msg, size_t msglen)
{
    double *y = malloc(sizeof(double) * (size_t)(p->n_ref > 0 ? p->n_ref : 1));
    if (!y) return occ_errf(msg, msglen, 1, "out of memory");
    occ_time_curve ref = {p->x_ref, p->center, p->n_ref}, sim = {p->x_model, p->y_model, p->n_model};
    int first = 0, count = 0;
    char why[512];
    int st = occ_rating_resample(&ref, &sim, &first, &count, y, why, sizeof why) ? occ_errf(msg, msglen, 1, "%s", why) : 0;
    double se = 0, sr = 0;
    for (int i = 0; i < count && !st; i++) {
        double r = p->center[first + i];
        se += (y[i] - r) * (y[i] - r);
        sr += r * r;
    }
    free(y);
    if (!st && !(sr > 0)) st = occ_errf(msg, msglen, 1, "the reference is zero: no normalised error");
    if (!st) *out = se / sr;
    return st;
}

/* Mean over the reference lines of ln(model gain / reference gain)^2, the model's gains
 * interpolated linearly in (ln f, ln gain). */
static int gain_error(const rp_plotdata *p, double *out, char *msg, size_t msglen)
{
    int nr = p->n_ref, nm = p->n_model, st = 0;
    double *buf = malloc(sizeof(double) * (size_t)(3 * nr + 2 * nm + 1));
    if (!buf) return occ_errf(msg, msglen, 1, "out of memory");
    double *lfr = buf, *lgr = buf + nr, *y = buf + 2 * nr, *lfm = buf + 3 * nr, *lgm = lfm + nm;
    for (int i = 0; i < nr && !st; i++) {
        if (!(p->x_ref[i] > 0 && p->center[i] > 0)) st = occ_errf(msg, msglen, 1, "reference gain %g at %g Hz: gains must be > 0", p->center[i], p->x_ref[i]);
        else lfr[i] = log(p->x_ref[i]), lgr[i] = log(p->center[i]);
    }
    for (int i = 0; i < nm && !st; i++) {
        if (!(p->x_model[i] > 0 && p->y_model[i] > 0)) st = occ_errf(msg, msglen, 1, "model gain %g at %g Hz: gains must be > 0", p->y_model[i], p->x_model[i]);
        else lfm[i] = log(p->x_model[i]), lgm[i] = log(p->y_model[i]);
    }
    occ_time_curve ref = {lfr, lgr, nr}, sim = {lfm, lgm, nm};
    int first = 0, count = 0;
    char why[512];
    if (!st && occ_rating_resample(&ref, &sim, &first, &count, y, why, sizeof why)) st = occ_errf(msg, msglen, 1, "%s", why);
    double s = 0;
    for (int i = 0; i < count && !st; i++) s += (y[i] - lgr[first + i]) * (y[i] - lgr[first + i]);
    if (!st) *out = s / count;
    free(buf);
    return st;
}

/* An error from a rating: 1 - R for ratings where 1 is best, |value| for error metrics. */
static double rating_error(rp_metric m, double value)
{
    return (m == RP_METRIC_SG || m == RP_METRIC_RUSSELL) ? fabs(value) : 1 - value;
}

/* The case's term from its evaluated entries (the mean over the entries the term uses). */
static int case_term(const fit_case *c, const rp_case_result *r, double *term, char *msg, size_t msglen)
{
    double sum = 0;
    int n = 0;
    for (int i = 0; i < r->n_entries; i++) {
        const rp_entry *e = &r->entries[i];
        int channel = e->kind == RP_ENTRY_CHANNEL, transfer = e->kind == RP_ENTRY_TRANSFER;
        int used = c->term == FIT_TERM_RMS ? channel : c->term == FIT_TERM_TF_GAIN ? transfer : channel || transfer;
        if (!used) continue;
        if (!e->ok) return occ_errf(msg, msglen, 1, "%s", e->err);
        double v = 0;
        if (c->term == FIT_TERM_RATING)
            v = rating_error(channel ? c->rc.channels[e->index].metric : c->rc.transfers[e->index].metric, e->value);
        else if ((c->term == FIT_TERM_RMS ? rms_error : gain_error)(&e->pd, &v, msg, msglen))
            return 1;
        sum += v;
        n++;
    }
    *term = sum / n;
    return 0;
}

/* Runs case c with the parameter overrides and its own, and evaluates it. */
static int run_case(fit_evaluator *e, int c, int n_ov, double *term, char *msg, size_t msglen)
{
    const fit_case *fc = &e->spec->cases[c];
    for (int k = 0; k < fc->n_set; k++) e->ov[n_ov + k] = fc->set[k];
    char why[2048] = "";
    occ_scenario *s = occ_scenario_load_with(fc->rc.scenario, e->ov, n_ov + fc->n_set, why, sizeof why);
    int st = s ? 0 : 2;
    if (!st && (e->reload || !e->models[c])) {
        occ_model_free(e->models[c]);
        if (!(e->models[c] = occ_scenario_load_model(s, why, sizeof why))) st = 2;
    }
    if (!st) st = occ_run_with_model(s, e->models[c], e->dirs[c], NULL, NULL, NULL, why, sizeof why);
    occ_scenario_free(s);
    if (st) return occ_errf(msg, msglen, 1, "%s", why);
    rp_case_result r;
    memset(&r, 0, sizeof r);
    st = rp_eval_case(&fc->rc, e->dirs[c], &r, why, sizeof why) ? occ_errf(msg, msglen, 1, "%s", why) : case_term(fc, &r, term, msg, msglen);
    rp_case_result_free(&r);
    return st;
}

int fit_check(const fit_spec *s, const double *x, char *err, size_t errlen)
{
    char values[FIT_MAX_PARAMS][32], why[2048];
    occ_override ov[FIT_MAX_PARAMS + FIT_MAX_SETS];
    for (int i = 0; i < s->n_params; i++) {
        snprintf(values[i], sizeof values[i], "%.17g", x[i]);
        ov[i] = (occ_override){s->params[i].path, values[i]};
    }
    for (int c = 0; c < s->n_cases; c++) {
        const fit_case *fc = &s->cases[c];
        for (int k = 0; k < fc->n_set; k++) ov[s->n_params + k] = fc->set[k];
        occ_scenario *sc = occ_scenario_load_with(fc->rc.scenario, ov, s->n_params + fc->n_set, why, sizeof why);
        if (!sc) return snprintf(err, errlen, "case %s: %s", fc->name, why), 2;
        occ_scenario_free(sc);
    }
    return 0;
}

double fit_evaluate(fit_evaluator *e, const double *x, double *terms, char *msg, size_t msglen)
{
    const fit_spec *s = e->spec;
    msg[0] = 0;
    for (int i = 0; i < s->n_params; i++) {
        snprintf(e->values[i], sizeof e->values[i], "%.17g", x[i]);
        e->ov[i] = (occ_override){s->params[i].path, e->values[i]};
    }
    double f = 0;
    int failed = 0;
    for (int c = 0; c < s->n_cases; c++) {
        char why[2048];
        terms[c] = NAN;
        if (run_case(e, c, s->n_params, &terms[c], why, sizeof why)) {
            terms[c] = NAN;
            if (!failed) snprintf(msg, msglen, "case %s: %s", s->cases[c].name, why);
            failed = 1;
            continue;
        }
        f += s->cases[c].weight * terms[c];
    }
    return failed ? s->penalty : f;
}
