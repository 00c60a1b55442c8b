/* belt_yaml.c - reading `belts:`; see belt_yaml.h. */
#include "belt/belt_yaml.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int read_name(occ_yaml *y, yaml_node_t *v, const char *what, char *out, size_t cap)
{
    const char *s = occ_yaml_str(v);
    if (!s || !s[0]) return occ_yaml_fail(y, v, "%s must be a name", what);
    if (strlen(s) >= cap) return occ_yaml_fail(y, v, "%s is longer than %zu characters", what, cap - 1);
    snprintf(out, cap, "%s", s);
    return 1;
}

/* `law: {strain: [[x, F], ...]}` or `law: {elongation: [[m, N], ...]}`. */
static int read_law(occ_yaml *y, yaml_node_t *v, const char *what, occ_belt_law *law)
{
    static const char *const keys[] = {"strain", "elongation", NULL};
    if (!occ_yaml_check_keys(y, v, what, keys)) return 0;
    if (occ_yaml_map_len(v) != 1) return occ_yaml_fail(y, v, "%s: give one of 'strain' or 'elongation'", what);
    yaml_node_t *curve;
    const char *kind = occ_yaml_map_key(y, v, 0, &curve);
    law->kind = strcmp(kind, "strain") == 0 ? OCC_BELT_LAW_STRAIN : OCC_BELT_LAW_ELONGATION;
    int n = occ_yaml_seq_len(curve);
    if (!occ_yaml_is_seq(curve) || n < 2 || n > OCC_BELT_LAW_MAX)
        return occ_yaml_fail(y, curve, "%s: '%s' must be a list of 2 to %d points [%s, force]", what, kind,
                             OCC_BELT_LAW_MAX, kind);
    for (int k = 0; k < n; k++) {
        yaml_node_t *p = occ_yaml_seq_item(y, curve, k);
        if (occ_yaml_seq_len(p) != 2)
            return occ_yaml_fail(y, p, "%s: point %d must be a pair [%s, force]", what, k + 1, kind);
        if (!occ_yaml_number(y, occ_yaml_seq_item(y, p, 0), 1.0, &law->x[k]) ||
            !occ_yaml_number(y, occ_yaml_seq_item(y, p, 1), 1.0, &law->force[k]))
            return 0;
    }
    law->n = n;
    char why[256];
    if (!occ_belt_law_check(law, why, sizeof why)) return occ_yaml_fail(y, curve, "%s: %s", what, why);
    return 1;
}

/* A route point: `{body: NAME, at: [x, y, z]}` or `{point: NAME}`. */
static int read_point(occ_yaml *y, yaml_node_t *v, const char *belt, int k, occ_belt_point_def *p)
{
    static const char *const keys[] = {"body", "at", "point", NULL};
    char what[128];
    snprintf(what, sizeof what, "%s: route point %d", belt, k + 1);
    if (!occ_yaml_check_keys(y, v, what, keys)) return 0;
    p->line = occ_yaml_line(v);
    yaml_node_t *body = occ_yaml_get(y, v, "body"), *at = occ_yaml_get(y, v, "at"), *point = occ_yaml_get(y, v, "point");
    if (point) {
        if (body || at) return occ_yaml_fail(y, v, "%s: give either 'point' or 'body' with 'at'", what);
        return read_name(y, point, what, p->point, sizeof p->point);
    }
    if (!body || !at) return occ_yaml_fail(y, v, "%s: give 'body' with 'at' (link frame, m), or 'point'", what);
    if (!read_name(y, body, what, p->body, sizeof p->body)) return 0;
    if (occ_yaml_seq_len(at) != 3) return occ_yaml_fail(y, at, "%s: 'at' must be a list of 3 numbers", what);
    for (int i = 0; i < 3; i++)
        if (!occ_yaml_number(y, occ_yaml_seq_item(y, at, i), 1.0, &p->at[i])) return 0;
    return 1;
}

static int read_route(occ_yaml *y, yaml_node_t *v, const char *belt, occ_belt_def *d)
{
    int n = occ_yaml_seq_len(v);
    if (!occ_yaml_is_seq(v) || n < 2 || n > OCC_BELT_ROUTE_MAX)
        return occ_yaml_fail(y, v, "%s: 'route' must be a list of 2 to %d points", belt, OCC_BELT_ROUTE_MAX);
    for (int k = 0; k < n; k++)
        if (!read_point(y, occ_yaml_seq_item(y, v, k), belt, k, &d->route[k])) return 0;
    d->n_route = n;
    return 1;
}

/* A value read into x must not be negative. */
static int nonnegative(occ_yaml *y, yaml_node_t *v, const char *belt, const char *key, const char *unit, double x)
{
    return x >= 0 ? 1 : occ_yaml_fail(y, v, "%s: '%s' must be >= 0 %s (got %g)", belt, key, unit, x);
}

static int read_one(occ_yaml *y, yaml_node_t *map, occ_belt_def *d)
{
    static const char *const keys[] = {"name", "route", "law", "pretension", "slack", "damping", NULL};
    *d = occ_belt_def_default();
    if (!occ_yaml_is_map(map)) return occ_yaml_fail(y, map, "belts: each belt must be a mapping");
    d->line = occ_yaml_line(map);
    yaml_node_t *v = occ_yaml_get(y, map, "name");
    if (!v) return occ_yaml_fail(y, map, "belt: 'name' is required");
    if (!read_name(y, v, "belt: 'name'", d->name, sizeof d->name)) return 0;
    char belt[96];
    snprintf(belt, sizeof belt, "belt '%s'", d->name);
    if (!occ_yaml_check_keys(y, map, belt, keys)) return 0;
    if (!(v = occ_yaml_get(y, map, "route"))) return occ_yaml_fail(y, map, "%s: 'route' is required", belt);
    if (!read_route(y, v, belt, d)) return 0;
    if (!(v = occ_yaml_get(y, map, "law")))
        return occ_yaml_fail(y, map, "%s: 'law' is required ({strain: [[0, 0], ...]} or {elongation: ...})", belt);
    char law[112];
    snprintf(law, sizeof law, "%s: law", belt);
    if (!read_law(y, v, law, &d->law)) return 0;
    yaml_node_t *pre = occ_yaml_get(y, map, "pretension"), *slack = occ_yaml_get(y, map, "slack");
    if (pre && slack) return occ_yaml_fail(y, slack, "%s: give 'pretension' or 'slack', not both", belt);
    if (pre && !(occ_yaml_number(y, pre, 1.0, &d->pretension) &&
                 nonnegative(y, pre, belt, "pretension", "N", d->pretension)))
        return 0;
    if (slack) {
        d->initial = OCC_BELT_SLACK;
        if (!(occ_yaml_number(y, slack, 1.0, &d->slack) && nonnegative(y, slack, belt, "slack", "m", d->slack)))
            return 0;
    }
    if ((v = occ_yaml_get(y, map, "damping")) &&
        !(occ_yaml_number(y, v, 1.0, &d->damping) && nonnegative(y, v, belt, "damping", "N s/m", d->damping)))
        return 0;
    return 1;
}

int occ_belts_read(occ_yaml *y, yaml_node_t *list, occ_belt_def **defs, int *n)
{
    *defs = NULL;
    *n = 0;
    if (!occ_yaml_is_seq(list)) return occ_yaml_fail(y, list, "belts: must be a list");
    int count = occ_yaml_seq_len(list);
    if (count == 0) return 1;
    occ_belt_def *d = calloc((size_t)count, sizeof *d);
    if (!d) return occ_yaml_fail(y, list, "belts: out of memory");
    for (int i = 0; i < count; i++) {
        if (!read_one(y, occ_yaml_seq_item(y, list, i), &d[i])) {
            free(d);
            return 0;
        }
    }
    *defs = d;
    *n = count;
    return 1;
}
