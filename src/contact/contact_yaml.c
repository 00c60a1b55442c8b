/* contact_yaml.c - the `contact:` mapping of scenarios; see contact_yaml.h. */
#include "contact/contact_yaml.h"

#include <errno.h>
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contact/contact_law.h"

/* [[x, y], ...] with each point's line kept for the curve check. */
static int read_curve(occ_yaml *y, yaml_node_t *node, const char *law, const char *what, occ_contact_curve *c)
{
    int n = occ_yaml_seq_len(node);
    if (!occ_yaml_is_seq(node) || n < 2)
        return occ_yaml_fail(y, node, "contact law '%s': the %s curve must be a list of at least 2 [penetration, value] points",
                             law, what);
    if (n > OCC_CONTACT_CURVE_MAX)
        return occ_yaml_fail(y, node, "contact law '%s': the %s curve has %d points (at most %d)", law, what, n,
                             OCC_CONTACT_CURVE_MAX);
    c->n = n;
    for (int i = 0; i < n; i++) {
        yaml_node_t *p = occ_yaml_seq_item(y, node, i);
        if (occ_yaml_seq_len(p) != 2)
            return occ_yaml_fail(y, p, "contact law '%s': the %s curve's point %d must be [penetration, value]", law,
                                 what, i + 1);
        if (!occ_yaml_number(y, occ_yaml_seq_item(y, p, 0), 1, &c->x[i]) ||
            !occ_yaml_number(y, occ_yaml_seq_item(y, p, 1), 1, &c->y[i]))
            return 0;
    }
    char msg[256];
    int bad;
    if (!contact_curve_check(c, what, msg, sizeof msg, &bad))
        return occ_yaml_fail(y, bad >= 0 ? occ_yaml_seq_item(y, node, bad) : node, "contact law '%s': %s", law, msg);
    return 1;
}

static int read_unloading(occ_yaml *y, yaml_node_t *node, occ_contact_law_def *law)
{
    const char *s = occ_yaml_str(node);
    if (s && strcmp(s, "elastic") == 0) {
        law->unloading = OCC_CONTACT_ELASTIC;
        return 1;
    }
    static const char *const keys[] = {"energy_ratio", "curve", NULL};
    if (!occ_yaml_is_map(node))
        return occ_yaml_fail(y, node, "contact law '%s': unloading must be 'elastic', {energy_ratio: R} or {curve: [[0, 0], ...]}",
                             law->name);
    if (!occ_yaml_check_keys(y, node, "unloading", keys)) return 0;
    yaml_node_t *r = occ_yaml_get(y, node, "energy_ratio"), *c = occ_yaml_get(y, node, "curve");
    if ((r != NULL) == (c != NULL))
        return occ_yaml_fail(y, node, "contact law '%s': unloading needs exactly one of energy_ratio and curve", law->name);
    if (c) {
        law->unloading = OCC_CONTACT_UNLOAD_CURVE;
        return read_curve(y, c, law->name, "unloading", &law->unloading_curve);
    }
    law->unloading = OCC_CONTACT_ENERGY_RATIO;
    if (!occ_yaml_number(y, r, 1, &law->energy_ratio)) return 0;
    if (!(law->energy_ratio > 0 && law->energy_ratio <= 1))
        return occ_yaml_fail(y, r, "contact law '%s': energy_ratio must be in (0, 1] (got %g)", law->name, law->energy_ratio);
    return 1;
}

/* A coefficient: >= 0 (or > 0 when `positive`). */
static int read_coefficient(occ_yaml *y, yaml_node_t *map, const char *law, const char *key, int positive, double *out)
{
    yaml_node_t *n = occ_yaml_get(y, map, key);
    if (!n) return 1;
    if (!occ_yaml_number(y, n, 1, out)) return 0;
    if (positive ? !(*out > 0) : !(*out >= 0))
        return occ_yaml_fail(y, n, "contact law '%s': %s must be %s 0 (got %g)", law, key, positive ? ">" : ">=", *out);
    return 1;
}

static int read_law(occ_yaml *y, const char *name, yaml_node_t *node, occ_contact_law_def *law)
{
    static const char *const keys[] = {"model", "loading", "unloading", "damping", "friction",
                                       "stick_stiffness", "stick_damping", NULL};
    *law = occ_contact_law_def_default();
    law->line = occ_yaml_line(node);
    if (strlen(name) >= sizeof law->name) return occ_yaml_fail(y, node, "contact law name '%s' is too long", name);
    strcpy(law->name, name);
    char what[OCC_MODEL_NAME_MAX + 16];
    snprintf(what, sizeof what, "contact law '%s'", name);
    if (!occ_yaml_check_keys(y, node, what, keys)) return 0;
    yaml_node_t *model = occ_yaml_get(y, node, "model"), *loading = occ_yaml_get(y, node, "loading");
    const char *m = model ? occ_yaml_str(model) : "stress";
    if (m && strcmp(m, "stress") == 0)
        law->model = OCC_CONTACT_STRESS;
    else if (m && strcmp(m, "force") == 0)
        law->model = OCC_CONTACT_FORCE;
    else
        return occ_yaml_fail(y, model, "contact law '%s': model must be stress or force", name);
    if (!loading) return occ_yaml_fail(y, node, "contact law '%s' needs a loading curve", name);
    yaml_node_t *unloading = occ_yaml_get(y, node, "unloading"), *sd = occ_yaml_get(y, node, "stick_damping");
    if (!read_curve(y, loading, name, "loading", &law->loading)) return 0;
    if (unloading && !read_unloading(y, unloading, law)) return 0;
    if (sd) law->stick_damping = 0; /* given: no automatic critical damping */
    return read_coefficient(y, node, name, "damping", 0, &law->damping) &&
           read_coefficient(y, node, name, "friction", 0, &law->friction) &&
           read_coefficient(y, node, name, "stick_stiffness", 1, &law->stick_stiffness) &&
           read_coefficient(y, node, name, "stick_damping", 0, &law->stick_damping);
}

static int read_pair(occ_yaml *y, yaml_node_t *node, const occ_contact_def *def, occ_contact_pair_def *pair)
{
    static const char *const keys[] = {"name", "a", "b", "law", NULL};
    *pair = occ_contact_pair_def_default();
    pair->line = occ_yaml_line(node);
    if (!occ_yaml_check_keys(y, node, "contact pair", keys)) return 0;
    yaml_node_t *name = occ_yaml_get(y, node, "name");
    const char *const need[] = {"a", "b", "law"};
    char *dst[] = {pair->a, pair->b, pair->law};
    size_t size[] = {sizeof pair->a, sizeof pair->b, sizeof pair->law};
    for (int i = 0; i < 3; i++) {
        yaml_node_t *v = occ_yaml_get(y, node, need[i]);
        if (!v) return occ_yaml_fail(y, node, "contact pair needs '%s'", need[i]);
        if (!occ_yaml_name(y, v, dst[i], size[i], need[i])) return 0;
    }
    if (name && !occ_yaml_name(y, name, pair->name, sizeof pair->name, "name")) return 0;
    for (int i = 0; i < def->n_laws; i++)
        if (strcmp(def->laws[i].name, pair->law) == 0) return 1;
    return occ_yaml_fail(y, occ_yaml_get(y, node, "law"), "contact pair: no contact law '%s' under laws", pair->law);
}

static int read_all(occ_yaml *y, yaml_node_t *map, occ_contact_def *def)
{
    static const char *const keys[] = {"backend", "laws", "pairs", NULL};
    if (!occ_yaml_check_keys(y, map, "contact", keys)) return 0;
    def->line = occ_yaml_line(map);
    yaml_node_t *backend = occ_yaml_get(y, map, "backend"), *laws = occ_yaml_get(y, map, "laws");
    yaml_node_t *pairs = occ_yaml_get(y, map, "pairs");
    const char *b = backend ? occ_yaml_str(backend) : "ode";
    if (b && strcmp(b, "ode") == 0)
        def->backend = OCC_CONTACT_ODE;
    else if (b && strcmp(b, "bullet") == 0)
        def->backend = OCC_CONTACT_BULLET;
    else
        return occ_yaml_fail(y, backend, "contact: backend must be ode or bullet");
    if (!laws || !occ_yaml_is_map(laws)) return occ_yaml_fail(y, laws ? laws : map, "contact needs a mapping 'laws'");
    if (pairs && !occ_yaml_is_seq(pairs)) return occ_yaml_fail(y, pairs, "contact: pairs must be a list");
    int nl = occ_yaml_map_len(laws), np = occ_yaml_seq_len(pairs);
    def->laws = calloc((size_t)(nl ? nl : 1), sizeof *def->laws);
    def->pairs = calloc((size_t)(np ? np : 1), sizeof *def->pairs);
    if (!def->laws || !def->pairs) return occ_yaml_fail(y, map, "out of memory");
    for (int i = 0; i < nl; i++, def->n_laws++) {
        yaml_node_t *v;
        const char *name = occ_yaml_map_key(y, laws, i, &v);
        if (!name || !*name) return occ_yaml_fail(y, v, "contact law names must be plain names");
        if (!occ_yaml_is_map(v)) return occ_yaml_fail(y, v, "contact law '%s' must be a mapping", name);
        if (!read_law(y, name, v, &def->laws[i])) return 0;
    }
    for (int i = 0; i < np; i++, def->n_pairs++) {
        yaml_node_t *item = occ_yaml_seq_item(y, pairs, i);
        if (!occ_yaml_is_map(item)) return occ_yaml_fail(y, item, "a contact pair must be a mapping {a, b, law}");
        if (!read_pair(y, item, def, &def->pairs[i])) return 0;
    }
    return 1;
}

int occ_contact_read(occ_yaml *y, yaml_node_t *map, occ_contact_def *def)
{
    *def = occ_contact_def_default();
    if (read_all(y, map, def)) return 1;
    occ_contact_def_clear(def);
    return 0;
}
