/* rp_eval.c - evaluating validation cases; see rp_eval.h and docs/analysis.md. */
#define _POSIX_C_SOURCE 200809L
#include "report/rp_eval.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "occusim/analysis.h"
#include "occusim/scenario.h"
#include "report/rp_run.h"
#include "report/rp_tf.h"
#include "report/rp_util.h"
#include "util/csv_table.h"
#include "util/errf.h"

/* Reference grids must be uniform within this fraction of their mean step to be rated. */
#define GRID_TOL 0.01
/* Exponent of the corridor score (as the ISO/TS 18571 corridor). */
#define CORRIDOR_EXPONENT 2.0

static double *dup_array(const double *x, int n)
{
    double *y = malloc((size_t)(n > 0 ? n : 1) * sizeof *y);
    if (y && n > 0) memcpy(y, x, (size_t)n * sizeof *y);
    return y;
}

/* ================================================================== reference data */

typedef struct ref_data {
    occ_csv_table *t;
    int n;
    double *x;             /* time (s) or frequency (Hz) */
    double *center;        /* the curve rated against */
    double *sd_lo, *sd_hi; /* distances from the centre to mean - SD and mean + SD; NULL: none */
    int k;
    double **subj;         /* k subject curves */
    char unit[32];         /* unit of the values */
    double dt;             /* uniform step, 0 if the grid is not uniform */
} ref_data;

static void ref_free(ref_data *d)
{
    occ_csv_free(d->t);
    free(d->x);
    free(d->center);
    free(d->sd_lo);
    free(d->sd_hi);
    for (int i = 0; i < d->k; i++) free(d->subj[i]);
    free(d->subj);
    memset(d, 0, sizeof *d);
}

static int column_of(const ref_data *d, const rp_ref *r, const char *name, char *err, size_t errlen)
{
    int c = occ_csv_column(d->t, name);
    if (c < 0) return -occ_errf(err, errlen, 2, "%s:%d: no column '%s'", r->file, d->t->header_line, name);
    return c;
}

/* The grid column in s (times) or Hz (frequencies). */
static int ref_grid(ref_data *d, const rp_ref *r, int is_freq, char *err, size_t errlen)
{
    const occ_csv_table *t = d->t;
    int c = r->time_column[0] ? column_of(d, r, r->time_column, err, errlen) : 0;
    if (c < 0) return 2;
    double f = 1;
    const char *u = t->units ? t->units[c] : "";
    size_t len = strlen(t->names[c]);
    if (is_freq) f = 1;
    else if (r->time_units > 0) f = r->time_units;
    else if (strcmp(u, "ms") == 0 || (!u[0] && len > 3 && strcmp(t->names[c] + len - 3, "_ms") == 0)) f = 1e-3;
    else if (u[0] && strcmp(u, "s") != 0)
        return occ_errf(err, errlen, 2, "%s:%d: time column '%s' in '%s' (expected s or ms)", r->file, t->header_line, t->names[c], u);
    d->n = t->n_rows;
    if (!(d->x = malloc((size_t)d->n * sizeof *d->x))) return occ_errf(err, errlen, 2, "out of memory");
    for (int i = 0; i < d->n; i++) {
        d->x[i] = f * t->cols[c][i];
        if (i > 0 && !(d->x[i] > d->x[i - 1]))
            return occ_errf(err, errlen, 2, "%s:%d: %s %.9g is not after the previous one", r->file, t->row_line[i],
                        is_freq ? "frequency" : "time", t->cols[c][i]);
    }
    if (d->n < 2) return occ_errf(err, errlen, 2, "%s:%d: at least 2 rows are needed", r->file, t->row_line[0]);
    double mean = (d->x[d->n - 1] - d->x[0]) / (d->n - 1);
    d->dt = mean;
    for (int i = 1; i < d->n; i++)
        if (fabs(d->x[i] - d->x[i - 1] - mean) > GRID_TOL * mean) d->dt = 0;
    return 0;
}

/* Exact integral of the piecewise-linear interpolant from zero at the first sample (the rule
 * of signal.h for velocity histories), in place. */
static void integrate_once(const double *t, double *v, int n)
{
    double prev = v[0], acc = 0;
    v[0] = 0;
    for (int i = 1; i < n; i++) {
        double cur = v[i];
        acc += (t[i] - t[i - 1]) * (prev + cur) / 2;
        v[i] = acc;
        prev = cur;
    }
}

/* Twice, from rest at zero (the rule of signal.h for acceleration histories): the position is
 * piecewise cubic, x(i+1) = x(i) + h v(i) + h^2 (2 a(i) + a(i+1)) / 6. */
static void integrate_twice(const double *t, double *a, int n)
{
    double x = 0, v = 0, prev = a[0];
    a[0] = 0;
    for (int i = 1; i < n; i++) {
        double h = t[i] - t[i - 1], cur = a[i];
        x += h * v + h * h * (2 * prev + cur) / 6;
        v += h * (prev + cur) / 2;
        a[i] = x;
        prev = cur;
    }
}

/* A value column in the display unit: as written, or in SI once integrated. */
static double *ref_values(ref_data *d, const rp_ref *r, int col, double si_factor)
{
    double *v = dup_array(d->t->cols[col], d->n);
    if (!v || !r->integrate) return v;
    for (int i = 0; i < d->n; i++) v[i] *= si_factor;
    if (r->integrate == 1) integrate_once(d->x, v, d->n);
    else integrate_twice(d->x, v, d->n);
    return v;
}

/* The unit of the values and its check against the model channel's unit (NULL for gains). */
static int ref_unit(ref_data *d, const rp_ref *r, int col, const rp_unit *mu, double *si_factor, char *err,
                    size_t errlen)
{
    const char *u = r->units[0] ? r->units : d->t->units && d->t->units[col][0] ? d->t->units[col] : "";
    *si_factor = 1;
    if (!mu) return 0;
    rp_unit ru;
    if (!u[0]) ru = *mu;
    else if (rp_unit_find(u, &ru) != 0)
        return occ_errf(err, errlen, 2, "%s:%d: unknown unit '%s' of column '%s'", r->file, d->t->header_line, u,
                    d->t->names[col]);
    if (strcmp(ru.base, mu->base) != 0 || ru.order - r->integrate != mu->order)
        return occ_errf(err, errlen, 2, "%s:%d: the reference in '%s'%s cannot be compared with the model channel in '%s'", r->file,
                    d->t->header_line, ru.name, r->integrate == 2 ? " integrated twice" : r->integrate ? " integrated" : "",
                    mu->name);
    *si_factor = ru.factor;
    snprintf(d->unit, sizeof d->unit, "%s", r->integrate ? rp_unit_si_name(mu->base, mu->order) : ru.name);
    return 0;
}

static int ref_subjects(ref_data *d, const rp_ref *r, int grid_col, double si, char *err, size_t errlen)
{
    int k = r->all_subjects ? d->t->n_cols - 1 : r->n_subjects;
    if (k < 2) return occ_errf(err, errlen, 2, "%s:%d: at least 2 subject columns are needed", r->file, d->t->header_line);
    if (!(d->subj = calloc((size_t)k, sizeof *d->subj))) return occ_errf(err, errlen, 2, "out of memory");
    for (int j = 0, c = 0; j < k; j++) {
        if (r->all_subjects) c += (c + 1 == grid_col) ? 2 : 1;
        else if ((c = column_of(d, r, r->subjects[j], err, errlen)) < 0) return 2;
        if (!(d->subj[j] = ref_values(d, r, c, si))) return occ_errf(err, errlen, 2, "out of memory");
        d->k = j + 1;
    }
    return 0;
}

/* Pointwise mean and sample SD of the subjects. */
static int ref_subject_stats(ref_data *d, char *err, size_t errlen)
{
    free(d->center), free(d->sd_lo), free(d->sd_hi);
    d->center = malloc((size_t)d->n * sizeof(double));
    d->sd_lo = malloc((size_t)d->n * sizeof(double));
    d->sd_hi = malloc((size_t)d->n * sizeof(double));
    if (!d->center || !d->sd_lo || !d->sd_hi) return occ_errf(err, errlen, 2, "out of memory");
    for (int i = 0; i < d->n; i++) {
        double m = 0, s = 0;
        for (int j = 0; j < d->k; j++) m += d->subj[j][i];
        m /= d->k;
        for (int j = 0; j < d->k; j++) s += (d->subj[j][i] - m) * (d->subj[j][i] - m);
        d->center[i] = m;
        d->sd_lo[i] = d->sd_hi[i] = sqrt(s / (d->k - 1));
    }
    return 0;
}

static int ref_load(const rp_ref *r, int is_freq, const rp_unit *mu, ref_data *d, char *err, size_t errlen)
{
    memset(d, 0, sizeof *d);
    if (!(d->t = occ_csv_read(r->file, err, errlen))) return 2;
    if (ref_grid(d, r, is_freq, err, errlen)) return 2;
    int grid_col = r->time_column[0] ? occ_csv_column(d->t, r->time_column) : 0;
    int first = r->kind == RP_REF_SUBJECTS ? (r->all_subjects ? (grid_col == 1 ? 2 : 1) : column_of(d, r, r->subjects[0], err, errlen))
                                           : column_of(d, r, r->column, err, errlen);
    if (first < 0 || first >= d->t->n_cols) return first < 0 ? 2 : occ_errf(err, errlen, 2, "%s: no subject columns", r->file);
    double si;
    if (ref_unit(d, r, first, mu, &si, err, errlen)) return 2;
    if (r->kind == RP_REF_SUBJECTS) return ref_subjects(d, r, grid_col, si, err, errlen) || ref_subject_stats(d, err, errlen);
    if (!(d->center = ref_values(d, r, first, si))) return occ_errf(err, errlen, 2, "out of memory");
    if (r->kind == RP_REF_COLUMN) return 0;
    d->sd_lo = malloc((size_t)d->n * sizeof(double));
    d->sd_hi = malloc((size_t)d->n * sizeof(double));
    if (!d->sd_lo || !d->sd_hi) return occ_errf(err, errlen, 2, "out of memory");
    /* mean with SD, or with mean - SD and mean + SD columns */
    int a = column_of(d, r, r->sd[0] ? r->sd : r->lo, err, errlen);
    int b = r->sd[0] ? a : column_of(d, r, r->hi, err, errlen);
    if (a < 0 || b < 0) return 2;
    for (int i = 0; i < d->n; i++) {
        double lo = d->t->cols[a][i], hi = d->t->cols[b][i], m = d->center[i];
        d->sd_lo[i] = r->sd[0] ? lo : m - lo;
        d->sd_hi[i] = r->sd[0] ? hi : hi - m;
        if (d->sd_lo[i] < -1e-9 * fabs(m) || d->sd_hi[i] < -1e-9 * fabs(m))
            return occ_errf(err, errlen, 2, "%s:%d: the SD band does not contain the mean", r->file, d->t->row_line[i]);
        d->sd_lo[i] = fmax(d->sd_lo[i], 0);
        d->sd_hi[i] = fmax(d->sd_hi[i], 0);
    }
    return 0;
}

/* CFC filter of every reference curve: the subjects (then their statistics again), or the
 * centre and the band edges as curves (then the distances again). */
static int ref_filter(ref_data *d, double cfc, const char *file, char *err, size_t errlen)
{
    if (!(d->dt > 0)) return occ_errf(err, errlen, 2, "%s: the reference grid is not uniform: it cannot be CFC filtered", file);
    char msg[512] = "";
    int n = d->n, bad = 0;
    if (d->k) {
        for (int j = 0; j < d->k && !bad; j++) bad = occ_cfc_filter(d->subj[j], n, d->dt, cfc, d->subj[j], msg, sizeof msg);
        if (bad) return occ_errf(err, errlen, 2, "%s: CFC %g: %s", file, cfc, msg);
        return ref_subject_stats(d, err, errlen);
    }
    double *lo = malloc((size_t)n * sizeof *lo), *hi = malloc((size_t)n * sizeof *hi);
    if (!lo || !hi) {
        free(lo), free(hi);
        return occ_errf(err, errlen, 2, "out of memory");
    }
    for (int i = 0; i < n && d->sd_lo; i++) lo[i] = d->center[i] - d->sd_lo[i], hi[i] = d->center[i] + d->sd_hi[i];
    bad = occ_cfc_filter(d->center, n, d->dt, cfc, d->center, msg, sizeof msg);
    if (!bad && d->sd_lo)
        bad = occ_cfc_filter(lo, n, d->dt, cfc, lo, msg, sizeof msg) || occ_cfc_filter(hi, n, d->dt, cfc, hi, msg, sizeof msg);
    for (int i = 0; !bad && d->sd_lo && i < n; i++) {
        d->sd_lo[i] = fmax(d->center[i] - lo[i], 0);
        d->sd_hi[i] = fmax(hi[i] - d->center[i], 0);
    }
    free(lo), free(hi);
    return bad ? occ_errf(err, errlen, 2, "%s: CFC %g: %s", file, cfc, msg) : 0;
}

/* ================================================================== model channels */

/* The model channel in the display unit: scale * (channel - minus), less its first sample
 * if `zero`, plus offset, CFC filtered; n = run->n values. */
static double *model_values(const rp_run *run, const rp_map *m, const char *disp_unit, rp_unit *mu, char *err,
                            size_t errlen)
{
    int col = rp_run_column(run, m->channel, err, errlen), col2 = 0;
    if (col < 0) return NULL;
    if (m->minus[0] && (col2 = rp_run_column(run, m->minus, err, errlen)) < 0) return NULL;
    const char *u = rp_run_unit(run, col);
    if (rp_unit_find(u, mu) != 0) {
        occ_errf(err, errlen, 2, "%s: channel '%s' has an unknown unit '%s'", run->path, m->channel, u);
        return NULL;
    }
    if (col2 && strcmp(rp_run_unit(run, col2), u) != 0) {
        occ_errf(err, errlen, 2, "%s: channel '%s' (%s) cannot be subtracted from '%s' (%s)", run->path, m->minus,
             rp_run_unit(run, col2), m->channel, u);
        return NULL;
    }
    rp_unit du = *mu;
    if (disp_unit && disp_unit[0] && rp_unit_find(disp_unit, &du) != 0) du = *mu;
    if (strcmp(du.base, mu->base) != 0 || du.order != mu->order) {
        occ_errf(err, errlen, 2, "unit '%s' does not fit channel '%s' in '%s'", disp_unit, m->channel, u);
        return NULL;
    }
    double *y = malloc((size_t)run->n * sizeof *y);
    if (!y) {
        occ_errf(err, errlen, 2, "out of memory");
        return NULL;
    }
    const double *a = run->table->cols[col], *b = col2 ? run->table->cols[col2] : NULL;
    for (int i = 0; i < run->n; i++) y[i] = m->scale * mu->factor * (a[i] - (b ? b[i] : 0)) / du.factor;
    double y0 = m->zero ? y[0] : 0;
    for (int i = 0; i < run->n; i++) y[i] += m->offset - y0;
    char msg[512];
    if (m->cfc > 0 && occ_cfc_filter(y, run->n, run->dt, m->cfc, y, msg, sizeof msg)) {
        occ_errf(err, errlen, 2, "%s: channel '%s': CFC %g: %s", run->path, m->channel, m->cfc, msg);
        free(y);
        return NULL;
    }
    return y;
}

/* ================================================================== ratings */

static void describe_rating(const occ_rating *r, double dx, char *out, size_t n)
{
    switch (r->metric) {
    case OCC_METRIC_ISO18571:
        if (dx > 0)
            snprintf(out, n, "Z %.3f, EP %.3f, EM %.3f, ES %.3f, shift %.4g s", r->iso.Z, r->iso.EP, r->iso.EM,
                     r->iso.ES, r->iso.shift * dx);
        else
            snprintf(out, n, "Z %.3f, EP %.3f, EM %.3f, ES %.3f, shift %d samples", r->iso.Z, r->iso.EP, r->iso.EM,
                     r->iso.ES, r->iso.shift);
        break;
    case OCC_METRIC_CORA:
        snprintf(out, n, "corridor %.3f, phase %.3f, shape %.3f, size %.3f", r->cora.corridor, r->cora.phase,
                 r->cora.shape, r->cora.size);
        break;
    case OCC_METRIC_SPRAGUE_GEERS: snprintf(out, n, "M %.3f, P %.3f", r->sg.M, r->sg.P); break;
    case OCC_METRIC_RUSSELL: snprintf(out, n, "RM %.3f, RP %.3f", r->russell.RM, r->russell.RP); break;
    }
}

/* A corridor on the rated samples from the SD distances. */
static int make_corridor(const double *x, const double *c, const double *sl, const double *sh, int n, double ki,
                         double ko, occ_corridor *cor)
{
    memset(cor, 0, sizeof *cor);
    cor->n = n;
    double **a[] = {&cor->t, &cor->center, &cor->inner_lo, &cor->inner_hi, &cor->outer_lo, &cor->outer_hi};
    for (int k = 0; k < 6; k++)
        if (!(*a[k] = malloc((size_t)n * sizeof(double)))) return 1;
    for (int i = 0; i < n; i++) {
        cor->t[i] = x[i];
        cor->center[i] = c[i];
        cor->inner_lo[i] = c[i] - ki * sl[i];
        cor->inner_hi[i] = c[i] + ki * sh[i];
        cor->outer_lo[i] = c[i] - ko * sl[i];
        cor->outer_hi[i] = c[i] + ko * sh[i];
    }
    return 0;
}

static void corridor_release(occ_corridor *c)
{
    free(c->t), free(c->center), free(c->inner_lo), free(c->inner_hi), free(c->outer_lo), free(c->outer_hi);
}

/* Rates model values y[0..n) on the reference samples x, c[...] (one slice of ref_data). */
typedef struct rating_in {
    const double *x, *c, *sl, *sh; /* sl/sh NULL without a band */
    int n;
    rp_metric metric;
    double k_inner, k_outer, threshold;
    double dx;                      /* grid step for the shift in the text */
} rating_in;

static int rate_slice(const rating_in *in, const double *y, rp_entry *e, char *err, size_t errlen)
{
    char msg[512];
    e->corridor = NAN;
    occ_corridor cor;
    int have_band = in->sl != NULL, st = 0;
    if (have_band && make_corridor(in->x, in->c, in->sl, in->sh, in->n, in->k_inner, in->k_outer, &cor)) {
        corridor_release(&cor);
        return occ_errf(err, errlen, 2, "out of memory");
    }
    if (have_band && occ_corridor_score(&cor, y, CORRIDOR_EXPONENT, &e->corridor, msg, sizeof msg))
        st = occ_errf(err, errlen, 2, "corridor score: %s", msg);
    occ_rating r;
    memset(&r, 0, sizeof r);
    if (!st && in->metric == RP_METRIC_CORA && have_band) {
        /* CORA's corridor method against the SD corridor, its cross-correlation on the mean */
        occ_cora_def d = occ_cora_def_default();
        d.k = 2;
        r.metric = OCC_METRIC_CORA;
        if (occ_cora_corridor(&cor, y, &d, &r.cora, msg, sizeof msg)) st = occ_errf(err, errlen, 2, "cora: %s", msg);
        r.value = r.cora.cora;
    } else if (!st && in->metric != RP_METRIC_CORRIDOR) {
        if (occ_rate((occ_rating_metric)in->metric, NULL, in->c, y, in->n, &r, msg, sizeof msg))
            st = occ_errf(err, errlen, 2, "%s: %s", rp_metric_name(in->metric), msg);
    }
    if (have_band) corridor_release(&cor);
    if (st) return st;
    if (in->metric == RP_METRIC_CORRIDOR) {
        e->value = e->corridor;
        snprintf(e->detail, sizeof e->detail, "inner +-%g SD, outer +-%g SD", in->k_inner, in->k_outer);
    } else {
        e->value = r.value;
        describe_rating(&r, in->dx, e->detail, sizeof e->detail);
        if (r.metric == OCC_METRIC_ISO18571) snprintf(e->grade, sizeof e->grade, "%s", occ_iso18571_grade_name(r.iso.grade));
    }
    int lower_better = in->metric == RP_METRIC_SG || in->metric == RP_METRIC_RUSSELL;
    e->pass = isnan(in->threshold) ? -1 : lower_better ? fabs(e->value) <= in->threshold : e->value >= in->threshold;
    return 0;
}

/* ================================================================== plot data */

static void plotdata_free(rp_plotdata *p)
{
    free(p->x_ref), free(p->center), free(p->in_lo), free(p->in_hi), free(p->out_lo), free(p->out_hi);
    for (int j = 0; j < p->n_subjects; j++) free(p->subjects[j]);
    free(p->subjects);
    free(p->x_model), free(p->y_model);
    memset(p, 0, sizeof *p);
}

/* Copies reference samples [first, first + n) with their bands. */
static int plot_reference(rp_plotdata *p, const ref_data *d, int first, int n, double ki, double ko)
{
    p->n_ref = n;
    p->x_ref = dup_array(d->x + first, n);
    p->center = dup_array(d->center + first, n);
    if (!p->x_ref || !p->center) return 1;
    if (d->sd_lo) {
        p->in_lo = malloc((size_t)n * sizeof(double)), p->in_hi = malloc((size_t)n * sizeof(double));
        p->out_lo = malloc((size_t)n * sizeof(double)), p->out_hi = malloc((size_t)n * sizeof(double));
        if (!p->in_lo || !p->in_hi || !p->out_lo || !p->out_hi) return 1;
        for (int i = 0; i < n; i++) {
            double c = d->center[first + i], sl = d->sd_lo[first + i], sh = d->sd_hi[first + i];
            p->in_lo[i] = c - ki * sl, p->in_hi[i] = c + ki * sh;
            p->out_lo[i] = c - ko * sl, p->out_hi[i] = c + ko * sh;
        }
    }
    if (d->k) {
        if (!(p->subjects = calloc((size_t)d->k, sizeof *p->subjects))) return 1;
        p->n_subjects = d->k;
        for (int j = 0; j < d->k; j++)
            if (!(p->subjects[j] = dup_array(d->subj[j] + first, n))) return 1;
    }
    return 0;
}

/* ================================================================== channels */

/* Reference samples inside [t0, t1] and inside the model's record. */
static int interval_slice(const ref_data *d, const rp_run *run, double t0, double t1, int *first, int *count)
{
    double lo = fmax(t0, run->t[0]), hi = fmin(t1, run->t[run->n - 1]);
    double eps = 1e-9 * (d->n > 1 ? d->x[1] - d->x[0] : 1);
    *first = -1;
    *count = 0;
    for (int i = 0; i < d->n; i++)
        if (d->x[i] >= lo - eps && d->x[i] <= hi + eps) {
            if (*first < 0) *first = i;
            (*count)++;
        }
    return *count >= 3 ? 0 : 2;
}

/* Ratings against each subject over the slice. */
static int rate_each_subject(const rp_channel_def *def, const ref_data *d, int first, int count, const double *ys,
                             rp_entry *e, char *err, size_t errlen)
{
    occ_time_curve sim = {d->x + first, ys, count};
    occ_time_curve *subj = calloc((size_t)d->k, sizeof *subj);
    if (!subj) return occ_errf(err, errlen, 2, "out of memory");
    for (int j = 0; j < d->k; j++) subj[j] = (occ_time_curve){d->x + first, d->subj[j] + first, count};
    char msg[512];
    int st = occ_rate_subjects((occ_rating_metric)def->metric, NULL, &sim, subj, d->k, NULL, &e->subjects, msg, sizeof msg);
    free(subj);
    if (st) return occ_errf(err, errlen, 2, "ratings against the subjects: %s", msg);
    e->has_subjects = 1;
    return 0;
}

static int eval_channel(const rp_channel_def *def, const rp_run *run, rp_entry *e, char *err, size_t errlen)
{
    rp_unit mu;
    double *probe = model_values(run, &def->map, NULL, &mu, err, errlen); /* checks channel and unit */
    if (!probe) return 2;
    free(probe);
    ref_data d;
    int st = ref_load(&def->ref, 0, &mu, &d, err, errlen);
    if (!st && def->map.cfc > 0) st = ref_filter(&d, def->map.cfc, def->ref.file, err, errlen);
    if (!st && !(d.dt > 0)) st = occ_errf(err, errlen, 2, "%s: the reference grid must be uniform within %g %% to be rated", def->ref.file, 100 * GRID_TOL);
    double *y = st ? NULL : model_values(run, &def->map, d.unit, &mu, err, errlen);
    if (!st && !y) st = 2;
    int first = 0, count = 0;
    if (!st && interval_slice(&d, run, def->map.t0, def->map.t1, &first, &count))
        st = occ_errf(err, errlen, 2, "the interval [%g, %g] s holds %d reference samples inside the run (at least 3 needed)",
                  def->map.t0, def->map.t1, count);
    double *ys = st ? NULL : malloc((size_t)count * sizeof *ys);
    if (!st && !ys) st = occ_errf(err, errlen, 2, "out of memory");
    if (!st) {
        char msg[512];
        occ_time_curve rc = {d.x + first, d.center + first, count}, sc = {run->t, y, run->n};
        int f2 = 0, c2 = 0;
        if (occ_rating_resample(&rc, &sc, &f2, &c2, ys, msg, sizeof msg) || c2 != count)
            st = occ_errf(err, errlen, 2, "resampling the model onto the reference grid: %s", c2 != count ? "partial overlap" : msg);
    }
    if (!st) {
        rating_in in = {d.x + first, d.center + first, d.sd_lo ? d.sd_lo + first : NULL, d.sd_hi ? d.sd_hi + first : NULL,
                        count, def->metric, def->k_inner, def->k_outer, def->threshold, d.dt};
        st = rate_slice(&in, ys, e, err, errlen);
    }
    if (!st && d.k && def->metric != RP_METRIC_CORRIDOR) st = rate_each_subject(def, &d, first, count, ys, e, err, errlen);
    if (!st) {
        snprintf(e->unit, sizeof e->unit, "%s", d.unit);
        e->n_used = count;
        e->x0 = d.x[first];
        e->x1 = d.x[first + count - 1];
        if (plot_reference(&e->pd, &d, first, count, def->k_inner, def->k_outer)) st = occ_errf(err, errlen, 2, "out of memory");
    }
    /* the model at its own samples over the interval, for the plot */
    if (!st) {
        int a = 0, n = 0;
        while (a < run->n && run->t[a] < e->x0 - 1e-12) a++;
        while (a + n < run->n && run->t[a + n] <= e->x1 + 1e-12) n++;
        e->pd.n_model = n;
        e->pd.x_model = dup_array(run->t + a, n);
        e->pd.y_model = dup_array(y + a, n);
        if (!e->pd.x_model || !e->pd.y_model) st = occ_errf(err, errlen, 2, "out of memory");
    }
    free(y);
    free(ys);
    ref_free(&d);
    return st;
}

/* ================================================================== transfer functions */

typedef struct tf_result {
    int n;
    double *f, *gain, *coh; /* the lines used (coherence >= min) */
} tf_result;

static void tf_free(tf_result *t) { free(t->f), free(t->gain), free(t->coh), memset(t, 0, sizeof *t); }

static int tf_lines(const rp_xfer_def *x, const char *scenario, double **lines, int *n, char *err, size_t errlen)
{
    if (x->lines_file[0]) return rp_lines_read(x->lines_file, lines, n, err, errlen);
    occ_scenario *s = occ_scenario_load(scenario, err, errlen);
    if (!s) return 2;
    const double *f = rp_scenario_lines(s, x->lines_body, x->lines_component, n, err, errlen);
    *lines = f ? dup_array(f, *n) : NULL;
    occ_scenario_free(s);
    if (!f) return 2;
    return *lines ? 0 : occ_errf(err, errlen, 2, "out of memory");
}

static int eval_tf(const rp_xfer_def *x, const char *scenario, const rp_run *run, tf_result *out, char *err,
                   size_t errlen)
{
    memset(out, 0, sizeof *out);
    int ci = rp_run_column(run, x->in, err, errlen);
    if (ci < 0) return 2;
    int co = rp_run_column(run, x->out, err, errlen);
    if (co < 0) return 2;
    rp_tf_def d = rp_tf_def_default();
    d.method = x->method;
    d.skip_periods = x->skip_periods;
    d.welch = x->welch;
    if (x->welch_segment_s > 0) d.welch.segment = (int)lround(x->welch_segment_s / run->dt);
    d.start = x->welch_start;
    double *lines = NULL;
    int st = 0;
    if (x->method == RP_TF_MULTISINE) st = tf_lines(x, scenario, &lines, &d.n_lines, err, errlen);
    d.lines = lines;
    occ_frf h;
    memset(&h, 0, sizeof h);
    if (!st) st = rp_tf_compute(run->table->cols[ci], run->table->cols[co], run->n, run->dt, &d, &h, err, errlen);
    free(lines);
    if (st) return st;
    out->f = malloc((size_t)h.n * sizeof(double));
    out->gain = malloc((size_t)h.n * sizeof(double));
    out->coh = malloc((size_t)h.n * sizeof(double));
    if (!out->f || !out->gain || !out->coh) st = occ_errf(err, errlen, 2, "out of memory");
    /* keep the lines with a usable estimate, in increasing frequency (multisine lines are sorted by the signal) */
    for (int i = 0; i < h.n && !st; i++) {
        if (!(h.f[i] > 0) || !isfinite(h.gain[i]) || h.coherence[i] < x->min_coherence) continue;
        out->f[out->n] = h.f[i];
        out->gain[out->n] = x->scale * h.gain[i];
        out->coh[out->n] = h.coherence[i];
        out->n++;
    }
    occ_frf_free(&h);
    if (!st && out->n < 1) st = occ_errf(err, errlen, 2, "no usable line (coherence >= %g)", x->min_coherence);
    return st;
}

/* log-log interpolation of the gain at f; NaN outside the lines. */
static double gain_at(const tf_result *t, double f)
{
    if (t->n == 1) return fabs(f - t->f[0]) <= 1e-9 * f ? t->gain[0] : NAN;
    for (int i = 0; i + 1 < t->n; i++) {
        double a = t->f[i], b = t->f[i + 1];
        if (f < a * (1 - 1e-9) || f > b * (1 + 1e-9)) continue;
        if (fabs(f - a) <= 1e-9 * a) return t->gain[i];
        if (fabs(f - b) <= 1e-9 * b) return t->gain[i + 1];
        double ga = t->gain[i], gb = t->gain[i + 1];
        if (!(ga > 0) || !(gb > 0)) return ga + (gb - ga) * (f - a) / (b - a);
        double u = log(f / a) / log(b / a);
        return exp(log(ga) + u * (log(gb) - log(ga)));
    }
    return NAN;
}

static int plot_tf_model(rp_plotdata *p, const tf_result *t)
{
    p->n_model = t->n;
    p->x_model = dup_array(t->f, t->n);
    p->y_model = dup_array(t->gain, t->n);
    return p->x_model && p->y_model ? 0 : 1;
}

static int eval_transfer(const rp_transfer_def *def, const char *scenario, const rp_run *run, rp_entry *e, char *err,
                         size_t errlen)
{
    tf_result t;
    int st = eval_tf(&def->xfer, scenario, run, &t, err, errlen);
    if (st) return st;
    ref_data d;
    st = ref_load(&def->ref, 1, NULL, &d, err, errlen);
    /* the reference frequencies inside the model's lines */
    int first = -1, count = 0;
    double *ym = st ? NULL : malloc((size_t)d.n * sizeof *ym);
    if (!st && !ym) st = occ_errf(err, errlen, 2, "out of memory");
    for (int i = 0; !st && i < d.n; i++) {
        double g = gain_at(&t, d.x[i]);
        if (!isfinite(g)) {
            if (count) break;
            continue;
        }
        if (first < 0) first = i;
        ym[count++] = g;
    }
    if (!st && count < 3)
        st = occ_errf(err, errlen, 2, "%d reference frequencies lie within the model's lines %g .. %g Hz (at least 3 needed)",
                  count, t.f[0], t.f[t.n - 1]);
    if (!st) {
        rating_in in = {d.x + first, d.center + first, d.sd_lo ? d.sd_lo + first : NULL, d.sd_hi ? d.sd_hi + first : NULL,
                        count, def->metric, def->k_inner, def->k_outer, def->threshold, 0};
        st = rate_slice(&in, ym, e, err, errlen);
    }
    if (!st) {
        snprintf(e->unit, sizeof e->unit, "1");
        e->n_used = count;
        e->x0 = d.x[first];
        e->x1 = d.x[first + count - 1];
        if (plot_reference(&e->pd, &d, first, count, def->k_inner, def->k_outer) || plot_tf_model(&e->pd, &t))
            st = occ_errf(err, errlen, 2, "out of memory");
    }
    free(ym);
    ref_free(&d);
    tf_free(&t);
    return st;
}

/* ================================================================== scalars */

static int reduce_channel(rp_reduce r, const double *y, int n, double *v)
{
    double s = 0, mx = -INFINITY, mn = INFINITY, pk = 0;
    for (int i = 0; i < n; i++) {
        s += r == RP_RED_RMS ? y[i] * y[i] : y[i];
        mx = fmax(mx, y[i]);
        mn = fmin(mn, y[i]);
        pk = fmax(pk, fabs(y[i]));
    }
    switch (r) {
    case RP_RED_MEAN: *v = s / n; break;
    case RP_RED_FINAL: *v = y[n - 1]; break;
    case RP_RED_INITIAL: *v = y[0]; break;
    case RP_RED_MAX: *v = mx; break;
    case RP_RED_MIN: *v = mn; break;
    case RP_RED_PEAK_ABS: *v = pk; break;
    case RP_RED_RMS: *v = sqrt(s / n); break;
    case RP_RED_RANGE: *v = mx - mn; break;
    default: return 2;
    }
    return 0;
}

static int scalar_of_channel(const rp_scalar_def *def, const rp_run *run, rp_entry *e, char *err, size_t errlen)
{
    rp_unit mu;
    double *y = model_values(run, &def->map, def->units, &mu, err, errlen);
    if (!y) return 2;
    int a = 0, n = 0;
    while (a < run->n && run->t[a] < def->map.t0 - 1e-9) a++;
    while (a + n < run->n && run->t[a + n] <= def->map.t1 + 1e-9) n++;
    int st = 0;
    if (n < 1) st = occ_errf(err, errlen, 2, "no sample of the run in the interval [%g, %g] s", def->map.t0, def->map.t1);
    if (!st) {
        reduce_channel(def->reduce, y + a, n, &e->value);
        e->n_used = n;
        e->x0 = run->t[a];
        e->x1 = run->t[a + n - 1];
        snprintf(e->unit, sizeof e->unit, "%s", def->units[0] ? def->units : mu.name);
    }
    free(y);
    return st;
}

static int reduce_tf(const rp_scalar_def *def, const tf_result *t, rp_entry *e, char *err, size_t errlen)
{
    if (def->reduce == RP_RED_GAIN_AT) {
        e->value = gain_at(t, def->frequency);
        e->x0 = e->x1 = def->frequency;
        snprintf(e->unit, sizeof e->unit, "1");
        if (!isfinite(e->value))
            return occ_errf(err, errlen, 2, "%g Hz is outside the estimated lines %g .. %g Hz", def->frequency, t->f[0], t->f[t->n - 1]);
        return 0;
    }
    int best = -1, n = 0;
    for (int i = 0; i < t->n; i++) {
        if (t->f[i] < def->f0 * (1 - 1e-9) || t->f[i] > def->f1 * (1 + 1e-9)) continue;
        n++;
        int better = best < 0 || (def->reduce == RP_RED_MIN_GAIN ? t->gain[i] < t->gain[best] : t->gain[i] > t->gain[best]);
        if (better) best = i;
    }
    if (best < 0) return occ_errf(err, errlen, 2, "no estimated line in the band %g .. %g Hz", def->f0, def->f1);
    e->value = def->reduce == RP_RED_PEAK_FREQUENCY ? t->f[best] : t->gain[best];
    snprintf(e->unit, sizeof e->unit, "%s", def->reduce == RP_RED_PEAK_FREQUENCY ? "Hz" : "1");
    e->n_used = n;
    e->x0 = def->f0;
    e->x1 = def->f1;
    return 0;
}

/* The target region of a transfer scalar in the (frequency, gain) plane. */
static void scalar_box(const rp_scalar_def *def, double box[4])
{
    const rp_target *t = &def->target;
    if (def->reduce == RP_RED_GAIN_AT) {
        box[0] = def->frequency / 1.06, box[1] = def->frequency * 1.06, box[2] = t->min, box[3] = t->max;
    } else if (def->reduce == RP_RED_PEAK_FREQUENCY) {
        box[0] = t->min, box[1] = t->max, box[2] = -INFINITY, box[3] = INFINITY;
    } else {
        box[0] = def->f0, box[1] = def->f1, box[2] = t->min, box[3] = t->max;
    }
}

static void judge_scalar(const rp_scalar_def *def, rp_entry *e)
{
    const rp_target *t = &def->target;
    e->pass = e->value >= t->min && e->value <= t->max;
    e->z = t->has_mean ? (e->value - t->mean) / t->sd : NAN;
    e->corridor = NAN;
    if (t->has_mean) snprintf(e->detail, sizeof e->detail, "%+.2f SD from the mean", e->z);
}

/* ================================================================== the case */

static void entry_init(rp_entry *e, rp_entry_kind kind, int index, int self)
{
    memset(e, 0, sizeof *e);
    e->kind = kind;
    e->index = index;
    e->pass = -1;
    e->value = e->corridor = e->z = NAN;
    e->plot_group = self;
}

/* The key that groups transfer scalars sharing one transfer function (and one plot). */
static void xfer_key(const rp_xfer_def *x, char *out, size_t n)
{
    snprintf(out, n, "%s|%s|%d|%s|%s|%.2047s|%d|%g|%g|%g|%g|%g|%d", x->in, x->out, (int)x->method, x->lines_body,
             x->lines_component, x->lines_file, x->skip_periods, x->welch_segment_s, x->min_coherence, x->scale,
             x->welch_start, x->welch.overlap, (int)x->welch.window);
}

static void eval_transfer_scalars(const rp_case *c, const rp_run *run, rp_case_result *out, int base)
{
    for (int i = 0; i < c->n_scalars; i++) {
        const rp_scalar_def *s = &c->scalars[i];
        rp_entry *e = &out->entries[base + i];
        if (!s->is_transfer || e->plot_group != base + i) continue;
        char key[4500], other[4500];
        xfer_key(&s->xfer, key, sizeof key);
        /* scalars after this one on the same transfer join its group */
        for (int j = i + 1; j < c->n_scalars; j++) {
            if (!c->scalars[j].is_transfer) continue;
            xfer_key(&c->scalars[j].xfer, other, sizeof other);
            if (strcmp(key, other) == 0) out->entries[base + j].plot_group = base + i;
        }
        tf_result t;
        char msg[1024];
        int st = eval_tf(&s->xfer, c->scenario, run, &t, msg, sizeof msg);
        for (int j = i; j < c->n_scalars; j++) {
            rp_entry *ej = &out->entries[base + j];
            if (ej->plot_group != base + i) continue;
            if (st) {
                snprintf(ej->err, sizeof ej->err, "%s", msg);
                continue;
            }
            ej->ok = reduce_tf(&c->scalars[j], &t, ej, ej->err, sizeof ej->err) == 0;
            if (ej->ok) judge_scalar(&c->scalars[j], ej);
            if (e->pd.n_boxes < 16) scalar_box(&c->scalars[j], e->pd.boxes[e->pd.n_boxes++]);
        }
        if (!st && plot_tf_model(&e->pd, &t)) snprintf(e->err, sizeof e->err, "out of memory"), e->ok = 0;
        tf_free(&t);
    }
}

/* Prefixes an entry's error with the suite file and the line of its definition. */
static void locate_error(const rp_case *c, rp_entry *e)
{
    if (e->ok || !e->err[0]) return;
    int line = e->kind == RP_ENTRY_CHANNEL ? c->channels[e->index].line
             : e->kind == RP_ENTRY_SCALAR ? c->scalars[e->index].line : c->transfers[e->index].line;
    char msg[sizeof e->err];
    snprintf(msg, sizeof msg, "%s", e->err);
    snprintf(e->err, sizeof e->err, "%.400s:%d: %.600s", c->suite_file, line, msg);
}

int rp_eval_case(const rp_case *c, const char *run_path, rp_case_result *out, char *err, size_t errlen)
{
    int n = c->n_channels + c->n_scalars + c->n_transfers;
    out->entries = calloc((size_t)n, sizeof *out->entries);
    if (!out->entries) return occ_errf(err, errlen, 2, "out of memory"), 1;
    out->n_entries = n;
    for (int i = 0; i < n; i++) {
        rp_entry_kind k = i < c->n_channels ? RP_ENTRY_CHANNEL : i < c->n_channels + c->n_scalars ? RP_ENTRY_SCALAR : RP_ENTRY_TRANSFER;
        int idx = k == RP_ENTRY_CHANNEL ? i : k == RP_ENTRY_SCALAR ? i - c->n_channels : i - c->n_channels - c->n_scalars;
        entry_init(&out->entries[i], k, idx, i);
    }
    rp_run run;
    char msg[1024];
    if (rp_run_open(run_path, &run, msg, sizeof msg)) {
        for (int i = 0; i < n; i++) snprintf(out->entries[i].err, sizeof out->entries[i].err, "%s", msg);
        return 0;
    }
    for (int i = 0; i < c->n_channels; i++) {
        rp_entry *e = &out->entries[i];
        e->ok = eval_channel(&c->channels[i], &run, e, e->err, sizeof e->err) == 0;
    }
    int base = c->n_channels;
    for (int i = 0; i < c->n_scalars; i++) {
        rp_entry *e = &out->entries[base + i];
        if (c->scalars[i].is_transfer) continue;
        e->ok = scalar_of_channel(&c->scalars[i], &run, e, e->err, sizeof e->err) == 0;
        if (e->ok) judge_scalar(&c->scalars[i], e);
    }
    eval_transfer_scalars(c, &run, out, base);
    base += c->n_scalars;
    for (int i = 0; i < c->n_transfers; i++) {
        rp_entry *e = &out->entries[base + i];
        e->ok = eval_transfer(&c->transfers[i], c->scenario, &run, e, e->err, sizeof e->err) == 0;
    }
    rp_run_close(&run);
    for (int i = 0; i < n; i++) locate_error(c, &out->entries[i]);
    return 0;
}

void rp_eval_status(rp_case_result *r)
{
    if (r->run_status != 0) {
        r->status = RP_CASE_ERROR;
        return;
    }
    int any_err = 0, any_fail = 0, any_crit = 0;
    for (int i = 0; i < r->n_entries; i++) {
        const rp_entry *e = &r->entries[i];
        if (!e->ok) any_err = 1;
        else if (e->pass == 0) any_fail = 1;
        if (e->ok && e->pass >= 0) any_crit = 1;
    }
    r->status = any_err ? RP_CASE_ERROR : any_fail ? RP_CASE_FAILED : any_crit ? RP_CASE_PASSED : RP_CASE_RATED;
}

void rp_case_result_free(rp_case_result *r)
{
    for (int i = 0; i < r->n_entries; i++) plotdata_free(&r->entries[i].pd);
    free(r->entries);
    memset(r, 0, sizeof *r);
}

const char *rp_case_status_name(rp_case_status s)
{
    static const char *const names[] = {"passed", "failed", "rated", "error"};
    return names[s];
}
