/* control_yaml.c - reading `controllers:`; see control_yaml.h. Table-driven: each kind lists
 * its numeric keys (offsets into occ_controller_def), and the keys every kind shares. */
#include "control/control_yaml.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct num_key {
    const char *key;
    size_t offset; /* of the first double in occ_controller_def */
    int count;     /* 1, or 3 (AP, lateral, twist) or 2 (AP, lateral) for the per-axis Happee
                      gains (a list of that length, or one number for all) */
} num_key;

#define K(name, field) {name, offsetof(occ_controller_def, field), 1}
#define K3(name, field) {name, offsetof(occ_controller_def, field), 3}
#define K2(name, field) {name, offsetof(occ_controller_def, field), 2}

static const num_key reflex_keys[] = {K("threshold", reflex.threshold), K("delay", reflex.delay),
                                      K("on_level", reflex.on_level), {NULL, 0, 0}};
static const num_key lambda_keys[] = {K("kp", lambda.kp), K("lambda_scale", lambda.lambda_scale),
                                      K("delay", lambda.delay), {NULL, 0, 0}};
static const num_key putra_keys[] = {K("apf_kp", putra.apf_kp), K("apf_kd", putra.apf_kd), K("apf_ki", putra.apf_ki),
                                     K("apf_delay", putra.apf_delay), K("mlf_kp", putra.mlf_kp),
                                     K("mlf_kd", putra.mlf_kd), K("mlf_ki", putra.mlf_ki),
                                     K("mlf_delay", putra.mlf_delay), {NULL, 0, 0}};
static const num_key zheng_keys[] = {K("G_s", zheng.G_s), K("G_o", zheng.G_o), K("canal_scale", zheng.canal_scale),
                                     K("otolith_scale", zheng.otolith_scale), K("delay", zheng.delay),
                                     K("ia_gain", zheng.ia_gain), K("ib_gain", zheng.ib_gain), K("gto_p", zheng.gto_p),
                                     K("integration_time", zheng.integration_time),
                                     K("proportional", zheng.proportional), {NULL, 0, 0}};
static const num_key happee_keys[] = {K3("G_sc", happee.G_sc), K3("G_ton", happee.G_ton), K3("G_phas", happee.G_phas),
                                      K2("G_trans", happee.G_trans),
                                      K("kp", happee.kp), K("kv", happee.kv), K("tau_vcr", happee.tau_vcr),
                                      K("tau_ccr", happee.tau_ccr), {NULL, 0, 0}};
static const num_key lumbar_keys[] = {K("K", lumbar.K), K("B", lumbar.B), K("kp", lumbar.kp), K("kv", lumbar.kv),
                                      K("ka", lumbar.ka), K("tau_r", lumbar.tau_r), K("k_vest", lumbar.k_vest),
                                      K("tau_vest", lumbar.tau_vest), K("k_vis", lumbar.k_vis),
                                      K("tau_vis", lumbar.tau_vis), {NULL, 0, 0}};
static const num_key no_keys[] = {{NULL, 0, 0}};

/* Keys other than the numeric ones, per kind (NULL-terminated, after the common keys). */
static const char *const common_keys[] = {"kind", "name", "head", "base", "delay_mode", "hold_lead", "postural", "cocontraction", NULL};
static const char *const extra_lambda[] = {"reference", NULL};
static const char *const extra_putra[] = {"apf", "mlf", "head_point", NULL};
static const char *const extra_zheng[] = {"condition", NULL};
static const char *const extra_lumbar[] = {"joint", NULL};
static const char *const extra_none[] = {NULL};

static const num_key *kind_keys(occ_controller_kind k, const char *const **extra)
{
    *extra = extra_none;
    switch (k) {
    case OCC_CTRL_REFLEX: return reflex_keys;
    case OCC_CTRL_LAMBDA: *extra = extra_lambda; return lambda_keys;
    case OCC_CTRL_PUTRA: *extra = extra_putra; return putra_keys;
    case OCC_CTRL_ZHENG: *extra = extra_zheng; return zheng_keys;
    case OCC_CTRL_HAPPEE: return happee_keys;
    case OCC_CTRL_LUMBAR: *extra = extra_lumbar; return lumbar_keys;
    case OCC_CTRL_POSTURAL: break;
    }
    return no_keys;
}

/* The allowed-key list of a kind: common, numeric, extra. */
static void allowed_keys(const num_key *nk, const char *const *extra, const char **out, int cap)
{
    int n = 0;
    for (const char *const *c = common_keys; *c && n < cap - 1; c++) out[n++] = *c;
    for (const num_key *k = nk; k->key && n < cap - 1; k++) out[n++] = k->key;
    for (const char *const *c = extra; *c && n < cap - 1; c++) out[n++] = *c;
    out[n] = NULL;
}

static int read_name(occ_yaml *y, yaml_node_t *v, const char *key, char *out, size_t cap)
{
    const char *s = occ_yaml_str(v);
    if (!s || !s[0]) return occ_yaml_fail(y, v, "controller: '%s' must be a name", key);
    if (strlen(s) >= cap) return occ_yaml_fail(y, v, "controller: '%s' is longer than %zu characters", key, cap - 1);
    snprintf(out, cap, "%s", s);
    return 1;
}

/* A number, or for count 2 or 3 a list of that many numbers or one number for all. */
static int read_numbers(occ_yaml *y, yaml_node_t *v, const num_key *k, occ_controller_def *d)
{
    double *p = (double *)((char *)d + k->offset);
    if (k->count == 1 || occ_yaml_is_scalar(v)) {
        double x;
        if (!occ_yaml_number(y, v, 1.0, &x)) return 0;
        for (int i = 0; i < k->count; i++) p[i] = x;
        return 1;
    }
    if (occ_yaml_seq_len(v) != k->count)
        return occ_yaml_fail(y, v, "controller: '%s' must be a number or a list of %d (%s)", k->key, k->count,
                             k->count == 3 ? "AP, lateral, twist" : "AP, lateral");
    for (int i = 0; i < k->count; i++)
        if (!occ_yaml_number(y, occ_yaml_seq_item(y, v, i), 1.0, &p[i])) return 0;
    return 1;
}

static int read_enum(occ_yaml *y, yaml_node_t *v, const char *key, const char *const *names, int *out)
{
    const char *s = occ_yaml_str(v);
    for (int i = 0; s && names[i]; i++)
        if (strcmp(s, names[i]) == 0) {
            *out = i;
            return 1;
        }
    char list[200] = "";
    for (int i = 0; names[i]; i++) {
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, names[i], sizeof list - strlen(list) - 1);
    }
    return occ_yaml_fail(y, v, "controller: '%s' must be one of %s", key, list);
}

/* The keys that are neither numbers nor common. */
static int read_extra(occ_yaml *y, yaml_node_t *map, occ_controller_def *d)
{
    yaml_node_t *v;
    if ((v = occ_yaml_get(y, map, "reference"))) {
        static const char *const refs[] = {"settled", "creation", NULL};
        if (!read_enum(y, v, "reference", refs, &d->lambda.reference_at_creation)) return 0;
    }
    if ((v = occ_yaml_get(y, map, "apf")) && !occ_yaml_bool(y, v, &d->putra.apf)) return 0;
    if ((v = occ_yaml_get(y, map, "mlf")) && !occ_yaml_bool(y, v, &d->putra.mlf)) return 0;
    if ((v = occ_yaml_get(y, map, "head_point")) &&
        !read_name(y, v, "head_point", d->putra.head_point, sizeof d->putra.head_point))
        return 0;
    if ((v = occ_yaml_get(y, map, "joint")) && !read_name(y, v, "joint", d->lumbar.joint, sizeof d->lumbar.joint))
        return 0;
    if ((v = occ_yaml_get(y, map, "condition"))) {
        double G;
        if (occ_zheng_sensitivity(occ_yaml_str(v), &G))
            return occ_yaml_fail(y, v, "controller: condition '%s' is not one of sitting, prone, supine, frontal_2g, "
                                 "frontal_3g, frontal_8g, frontal_15g", occ_yaml_str(v) ? occ_yaml_str(v) : "?");
        /* explicit G_s / G_o (read after this) override the condition's */
        d->zheng.G_s = d->zheng.G_o = G;
    }
    return 1;
}

static int read_common(occ_yaml *y, yaml_node_t *map, occ_controller_def *d)
{
    yaml_node_t *v;
    if ((v = occ_yaml_get(y, map, "name")) && !read_name(y, v, "name", d->name, sizeof d->name)) return 0;
    if ((v = occ_yaml_get(y, map, "head")) && !read_name(y, v, "head", d->chain.head, sizeof d->chain.head)) return 0;
    if ((v = occ_yaml_get(y, map, "base")) && !read_name(y, v, "base", d->chain.base, sizeof d->chain.base)) return 0;
    if ((v = occ_yaml_get(y, map, "delay_mode"))) {
        static const char *const modes[] = {"linear", "nearest", NULL};
        int mode;
        if (!read_enum(y, v, "delay_mode", modes, &mode)) return 0;
        d->delay_mode = mode ? OCC_DELAY_NEAREST : OCC_DELAY_LINEAR;
    }
    if ((v = occ_yaml_get(y, map, "hold_lead"))) {
        if (!occ_yaml_number(y, v, 1.0, &d->hold_lead)) return 0;
        if (!(d->hold_lead >= 0)) return occ_yaml_fail(y, v, "controller: hold_lead must be >= 0 (steps)");
    }
    if ((v = occ_yaml_get(y, map, "postural"))) {
        static const char *const modes[] = {"none", "balance", "synergy", NULL};
        int mode;
        if (!read_enum(y, v, "postural", modes, &mode)) return 0;
        d->baseline.postural = (occ_postural_mode)mode;
    }
    if ((v = occ_yaml_get(y, map, "cocontraction"))) {
        if (!occ_yaml_number(y, v, 1.0, &d->baseline.cocontraction)) return 0;
        if (d->baseline.cocontraction < 0 || d->baseline.cocontraction > 1)
            return occ_yaml_fail(y, v, "controller: cocontraction must be in [0, 1]");
    }
    return 1;
}

static int read_one(occ_yaml *y, yaml_node_t *map, occ_controller_def *d)
{
    if (!occ_yaml_is_map(map)) return occ_yaml_fail(y, map, "controllers: each item must be a mapping");
    yaml_node_t *kn = occ_yaml_get(y, map, "kind");
    if (!kn) return occ_yaml_fail(y, map, "controller: 'kind' is required (postural, reflex, lambda, putra, zheng, happee, lumbar)");
    int kind = occ_controller_kind_from_name(occ_yaml_str(kn));
    if (kind < 0)
        return occ_yaml_fail(y, kn, "controller: unknown kind '%s' (postural, reflex, lambda, putra, zheng, happee, lumbar)",
                             occ_yaml_str(kn) ? occ_yaml_str(kn) : "?");
    *d = occ_controller_def_default((occ_controller_kind)kind);
    d->line = occ_yaml_line(map);
    const char *const *extra;
    const num_key *nk = kind_keys((occ_controller_kind)kind, &extra);
    const char *allowed[64];
    allowed_keys(nk, extra, allowed, 64);
    char what[96];
    snprintf(what, sizeof what, "controller '%s'", occ_controller_kind_name((occ_controller_kind)kind));
    if (!occ_yaml_check_keys(y, map, what, allowed)) return 0;
    if (!read_common(y, map, d) || !read_extra(y, map, d)) return 0;
    for (const num_key *k = nk; k->key; k++) {
        yaml_node_t *v = occ_yaml_get(y, map, k->key);
        if (v && !read_numbers(y, v, k, d)) return 0;
    }
    if (kind == OCC_CTRL_LUMBAR && !d->lumbar.joint[0])
        return occ_yaml_fail(y, map, "controller 'lumbar': 'joint' is required");
    return 1;
}

int occ_controllers_read(occ_yaml *y, yaml_node_t *list, occ_controller_def **defs, int *n)
{
    *defs = NULL;
    *n = 0;
    if (!occ_yaml_is_seq(list)) return occ_yaml_fail(y, list, "controllers: must be a list");
    int count = occ_yaml_seq_len(list);
    if (count == 0) return 1;
    occ_controller_def *d = calloc((size_t)count, sizeof *d);
    if (!d) return occ_yaml_fail(y, list, "controllers: out of memory");
    for (int i = 0; i < count; i++) {
        if (!read_one(y, occ_yaml_seq_item(y, list, i), &d[i])) {
            free(d);
            return 0;
        }
        for (int j = 0; j < i; j++)
            if (strcmp(d[j].name, d[i].name) == 0) {
                occ_yaml_fail(y, occ_yaml_seq_item(y, list, i),
                              "controllers: two controllers are named '%s' (set 'name' to tell their channels apart)",
                              d[i].name);
                free(d);
                return 0;
            }
    }
    *defs = d;
    *n = count;
    return 1;
}
