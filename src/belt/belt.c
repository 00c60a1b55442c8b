/* belt.c - belt sets: resolving definitions, unstretched lengths, the force producer and the
 * belt state; see belt.h. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "belt/belt_internal.h"
#include "belt/belt_law.h"
#include "muscle/path.h"

/* "WHERE:LINE: belt 'NAME': ..." into err; returns 0. */
static int fail(char *err, size_t errlen, const char *where, int line, const char *name, const char *fmt, ...)
{
    int k = snprintf(err, errlen, "%s:%d: belt '%s': ", where ? where : "belts", line, name);
    if (k > 0 && (size_t)k < errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err + k, errlen - (size_t)k, fmt, ap);
        va_end(ap);
    }
    return 0;
}

/* Route point k of a definition as a via on the model. */
static int resolve_point(const occ_model *m, const occ_belt_def *def, int k, occ_via *via, const char *where,
                         char *err, size_t errlen)
{
    const occ_belt_point_def *p = &def->route[k];
    int line = p->line ? p->line : def->line;
    if (p->body[0]) {
        via->body = occ_model_body(m, p->body);
        if (via->body < 0)
            return fail(err, errlen, where, line, def->name, "route point %d: body '%s' does not exist in model '%s'",
                        k + 1, p->body, m->name);
        for (int i = 0; i < 3; i++) {
            if (!isfinite(p->at[i]))
                return fail(err, errlen, where, line, def->name, "route point %d: 'at' is not finite", k + 1);
            via->pos[i] = p->at[i];
        }
        return 1;
    }
    int pt = occ_model_point(m, p->point);
    if (pt < 0)
        return fail(err, errlen, where, line, def->name, "route point %d: point '%s' does not exist in model '%s'",
                    k + 1, p->point, m->name);
    via->body = m->points[pt].body;
    memcpy(via->pos, m->points[pt].pos, sizeof via->pos);
    return 1;
}

/* The unstretched length from the initial length L: T(L) = pretension, or L + slack. */
static int rest_length(const occ_belt_def *def, double L, double *L0, const char *where, char *err, size_t errlen)
{
    if (def->initial == OCC_BELT_SLACK) {
        if (!(isfinite(def->slack) && def->slack >= 0))
            return fail(err, errlen, where, def->line, def->name, "slack must be >= 0 m (got %g)", def->slack);
        *L0 = L + def->slack;
        return 1;
    }
    if (!(isfinite(def->pretension) && def->pretension >= 0))
        return fail(err, errlen, where, def->line, def->name, "pretension must be >= 0 N (got %g)", def->pretension);
    double x = occ_belt_law_inverse(&def->law, def->pretension);
    *L0 = def->law.kind == OCC_BELT_LAW_STRAIN ? L / (1 + x) : L - x;
    if (!(*L0 > 0))
        return fail(err, errlen, where, def->line, def->name,
                    "a pretension of %g N needs an elongation of %g m, more than the initial length %g m",
                    def->pretension, x, L);
    return 1;
}

/* One definition into a belt at the data's current state. */
static int build(const occ_model *m, const occ_data *d, const occ_belt_def *def, occ_belt *b, const char *where,
                 char *err, size_t errlen)
{
    char why[256];
    if (def->n_route < 2 || def->n_route > OCC_BELT_ROUTE_MAX)
        return fail(err, errlen, where, def->line, def->name, "the route needs 2 to %d points (got %d)",
                    OCC_BELT_ROUTE_MAX, def->n_route);
    if (!occ_belt_law_check(&def->law, why, sizeof why))
        return fail(err, errlen, where, def->line, def->name, "%s", why);
    if (!(isfinite(def->damping) && def->damping >= 0))
        return fail(err, errlen, where, def->line, def->name, "damping must be >= 0 N s/m (got %g)", def->damping);
    memset(b, 0, sizeof *b);
    snprintf(b->name, sizeof b->name, "%s", def->name);
    b->n_via = def->n_route;
    for (int k = 0; k < def->n_route; k++)
        if (!resolve_point(m, def, k, &b->via[k], where, err, errlen)) return 0;
    b->law = def->law;
    b->damping = def->damping;
    double L, rate;
    occ_path_eval_vias(d, b->via, b->n_via, &L, &rate, NULL, NULL);
    if (!(L > 0))
        return fail(err, errlen, where, def->line, def->name, "the route has zero length at the initial posture");
    return rest_length(def, L, &b->rest_length, where, err, errlen);
}

/* The belt at the current state; pos receives the route's world positions (3 per point). */
static void evaluate(const occ_belt_set *s, const occ_belt *b, double *pos, occ_belt_state *out)
{
    occ_path_eval_vias(s->data, b->via, b->n_via, &out->length, &out->rate, pos, NULL);
    double elongation = out->length - b->rest_length;
    out->strain = elongation / b->rest_length;
    out->tension = 0;
    if (elongation > 0) {
        double x = b->law.kind == OCC_BELT_LAW_STRAIN ? out->strain : elongation;
        out->tension = fmax(0, occ_belt_law_force(&b->law, x) + b->damping * out->rate);
    }
}

/* The force producer: each belt's tension along its route. */
static void apply_belts(const occ_model *m, occ_data *d, void *user)
{
    const occ_belt_set *s = user;
    double pos[3 * OCC_BELT_ROUTE_MAX];
    for (int i = 0; i < s->n; i++) {
        occ_belt_state st;
        evaluate(s, &s->belts[i], pos, &st);
        if (st.tension > 0) occ_path_apply_vias(d, s->belts[i].via, s->belts[i].n_via, st.tension, pos);
    }
}

occ_belt_set *occ_belt_create(const occ_model *m, occ_data *d, const occ_belt_def *defs, int n, const char *where,
                              char *err, size_t errlen)
{
    occ_belt_set *s = calloc(1, sizeof *s);
    if (s) s->belts = calloc(n > 0 ? (size_t)n : 1, sizeof *s->belts);
    if (!s || !s->belts) {
        snprintf(err, errlen, "%s: out of memory for %d belts", where ? where : "belts", n);
        occ_belt_free(s);
        return NULL;
    }
    s->data = d;
    for (int i = 0; i < n; i++) {
        if (!defs[i].name[0]) {
            char label[16];
            snprintf(label, sizeof label, "#%d", i + 1);
            fail(err, errlen, where, defs[i].line, label, "a belt needs a name");
            goto fail;
        }
        for (int j = 0; j < i; j++)
            if (strcmp(defs[j].name, defs[i].name) == 0) {
                fail(err, errlen, where, defs[i].line, defs[i].name, "the name is given twice (line %d)", defs[j].line);
                goto fail;
            }
        if (!build(m, d, &defs[i], &s->belts[i], where, err, errlen)) goto fail;
        s->n++;
    }
    if (!occ_belt_name_channels(s)) {
        snprintf(err, errlen, "%s: out of memory for the belt channels", where ? where : "belts");
        goto fail;
    }
    if (occ_data_add_force_producer(d, apply_belts, s) != 0) {
        snprintf(err, errlen, "%s: belts: %s", where ? where : "belts", occ_data_error(d));
        goto fail;
    }
    return s;
fail:
    occ_belt_free(s);
    return NULL;
}

void occ_belt_free(occ_belt_set *s)
{
    if (!s) return;
    free(s->channel_names);
    free(s->belts);
    free(s);
}

int occ_belt_count(const occ_belt_set *s) { return s->n; }
const char *occ_belt_name(const occ_belt_set *s, int i) { return s->belts[i].name; }
double occ_belt_rest_length(const occ_belt_set *s, int i) { return s->belts[i].rest_length; }

int occ_belt_index(const occ_belt_set *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (strcmp(s->belts[i].name, name) == 0) return i;
    return -1;
}

void occ_belt_state_get(const occ_belt_set *s, int i, occ_belt_state *out)
{
    const occ_belt *b = &s->belts[i];
    double pos[3 * OCC_BELT_ROUTE_MAX], e[3];
    evaluate(s, b, pos, out);
    /* the anchors are pulled along the first and the last segment, towards the route */
    const double *ends[2][2] = {{pos, pos + 3}, {pos + 3 * (b->n_via - 1), pos + 3 * (b->n_via - 2)}};
    for (int a = 0; a < 2; a++) {
        occ_path_segment(ends[a][0], ends[a][1], e);
        for (int k = 0; k < 3; k++) out->anchor[a][k] = out->tension * e[k];
    }
}
