/* contact.c - contact definitions' defaults, and occ_contact_create / occ_contact_free: names,
 * meshes, slots, candidate geom pairs and the back end; see contact.h. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact/contact_internal.h"
#include "contact/contact_mesh.h"

occ_contact_def occ_contact_def_default(void)
{
    occ_contact_def d;
    memset(&d, 0, sizeof d);
    d.backend = OCC_CONTACT_ODE;
    return d;
}

occ_contact_law_def occ_contact_law_def_default(void)
{
    occ_contact_law_def d;
    memset(&d, 0, sizeof d);
    d.model = OCC_CONTACT_STRESS;
    d.unloading = OCC_CONTACT_ELASTIC;
    d.energy_ratio = 1;
    d.stick_stiffness = 1e5;
    d.stick_damping = -1;
    return d;
}

occ_contact_pair_def occ_contact_pair_def_default(void)
{
    occ_contact_pair_def d;
    memset(&d, 0, sizeof d);
    return d;
}

void occ_contact_def_clear(occ_contact_def *def)
{
    free(def->laws);
    free(def->pairs);
    *def = occ_contact_def_default();
}

/* "WHERE:LINE: " then the message; returns NULL for `return fail(...)`. */
static void *fail(char *err, size_t errlen, const char *where, int line, const char *fmt, ...)
{
    int k = line > 0 ? snprintf(err, errlen, "%s:%d: ", where, line) : snprintf(err, errlen, "%s: ", where);
    if (k > 0 && (size_t)k < errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err + k, errlen - (size_t)k, fmt, ap);
        va_end(ap);
    }
    return NULL;
}

/* The geoms of a side "BODY" or "BODY/GEOM": first geom and count (one for a named geom). */
typedef struct side {
    int body, first, n;
} side;

static int resolve_side(const occ_model *m, const char *text, const char *which, side *s, char *msg, size_t msglen)
{
    char body[OCC_CONTACT_NAME_MAX];
    snprintf(body, sizeof body, "%s", text);
    char *slash = strchr(body, '/');
    if (slash) *slash = 0;
    s->body = occ_model_body(m, body);
    if (s->body < 0) {
        snprintf(msg, msglen, "side %s '%s': no body '%s' in model '%s'", which, text, body, m->name);
        return 0;
    }
    const occ_body *b = &m->bodies[s->body];
    s->first = b->first_geom;
    s->n = b->n_geoms;
    if (!slash && b->n_geoms == 0) {
        snprintf(msg, msglen, "side %s '%s': body '%s' has no collision geometry", which, text, body);
        return 0;
    }
    if (!slash) return 1;
    for (int g = b->first_geom; g < b->first_geom + b->n_geoms; g++)
        if (strcmp(m->geoms[g].name, slash + 1) == 0) {
            s->first = g;
            s->n = 1;
            return 1;
        }
    int k = snprintf(msg, msglen, "side %s '%s': body '%s' has no geom '%s' (its geoms:", which, text, body, slash + 1);
    for (int g = b->first_geom; g < b->first_geom + b->n_geoms && k > 0 && (size_t)k < msglen; g++)
        k += snprintf(msg + k, msglen - (size_t)k, " %s", m->geoms[g].name);
    if (k > 0 && (size_t)k < msglen) snprintf(msg + k, msglen - (size_t)k, "%s)", b->n_geoms ? "" : " none");
    return 0;
}

static int find_law(const occ_contact_def *def, const char *name)
{
    for (int i = 0; i < def->n_laws; i++)
        if (strcmp(def->laws[i].name, name) == 0) return i;
    return -1;
}

static void *check_laws(const occ_contact_def *def, const char *where, char *err, size_t errlen)
{
    char msg[512];
    for (int i = 0; i < def->n_laws; i++) {
        const occ_contact_law_def *l = &def->laws[i];
        if (!l->name[0]) return fail(err, errlen, where, l->line, "contact law %d has no name", i + 1);
        if (find_law(def, l->name) != i)
            return fail(err, errlen, where, l->line, "contact law '%s' is defined twice", l->name);
        if (!contact_law_check(l, msg, sizeof msg))
            return fail(err, errlen, where, l->line, "contact law '%s': %s", l->name, msg);
    }
    return err; /* any non-NULL: the laws are fine */
}

/* A body welded to the root by fixed joints only (a rig link): it does not move with the
 * contact. */
static int welded_to_root(const occ_model *m, int b)
{
    while (b != m->root) {
        const occ_joint *j = &m->joints[m->bodies[b].parent_joint];
        if (j->kind != OCC_JOINTKIND_FIXED) return 0;
        b = j->parent;
    }
    return 1;
}

/* Critical damping of the stick spring on the pair's lighter moving body (a body welded to
 * the root counts only if both are). */
static double critical_stick_damping(const occ_model *m, const occ_contact_law_def *law, int body_a, int body_b)
{
    if (law->stick_damping >= 0) return law->stick_damping;
    double ma = m->bodies[body_a].mass, mb = m->bodies[body_b].mass;
    int wa = welded_to_root(m, body_a), wb = welded_to_root(m, body_b);
    double mass = wa && !wb ? mb : wb && !wa ? ma : fmin(ma, mb);
    return 2 * sqrt(law->stick_stiffness * mass);
}

/* Storage sized from the def (before slots are known: slots <= geoms). */
static occ_contact_set *allocate(const occ_model *m, const occ_contact_def *def, int n_cand)
{
    occ_contact_set *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    int nc = n_cand ? n_cand : 1, nv = 0;
    for (int g = 0; g < m->n_geoms; g++) nv += m->geoms[g].type == OCC_GEOMTYPE_MESH ? m->geoms[g].n_vertices : 0;
    s->laws = malloc(sizeof *s->laws * (size_t)(def->n_laws ? def->n_laws : 1));
    s->pairs = calloc((size_t)(def->n_pairs ? def->n_pairs : 1), sizeof *s->pairs);
    s->slots = calloc((size_t)(m->n_geoms ? m->n_geoms : 1), sizeof *s->slots);
    s->cand = calloc((size_t)nc, sizeof *s->cand);
    s->points = calloc((size_t)nc * CONTACT_MAX_POINTS, sizeof *s->points);
    s->n_points = calloc((size_t)nc, sizeof *s->n_points);
    s->mesh_world = malloc(sizeof(double) * 3 * (size_t)(nv ? nv : 1));
    s->motion = calloc((size_t)(m->n_bodies ? m->n_bodies : 1), sizeof *s->motion);
    s->channel_names = calloc((size_t)(def->n_pairs ? def->n_pairs : 1) * 7, CONTACT_CHANNEL_LEN);
    if (!s->laws || !s->pairs || !s->slots || !s->cand || !s->points || !s->n_points || !s->mesh_world ||
        !s->motion || !s->channel_names) {
        occ_contact_free(s);
        return NULL;
    }
    return s;
}

/* The slot of model geom g, created (and its mesh checked) on first use; -1 on a bad mesh. */
static int slot_of(occ_contact_set *s, int *slot_of_geom, int *mesh_used, int g, char *msg, size_t msglen)
{
    if (slot_of_geom[g] >= 0) return slot_of_geom[g];
    const occ_geom *og = &s->model->geoms[g];
    contact_slot *sl = &s->slots[s->n_slots];
    sl->geom = g;
    sl->shape.geom = og;
    sl->shape.orientation = 1;
    if (og->type == OCC_GEOMTYPE_MESH) {
        if (!contact_mesh_check(og, &sl->shape.orientation, msg, msglen)) return -1;
        sl->shape.world = s->mesh_world + 3 * (size_t)*mesh_used;
        *mesh_used += og->n_vertices;
    }
    return slot_of_geom[g] = s->n_slots++;
}

static int count_candidates(const occ_model *m, const occ_contact_def *def)
{
    int n = 0;
    for (int p = 0; p < def->n_pairs; p++) {
        side a, b;
        char msg[8];
        /* a side that does not resolve is reported by build_pairs, which stops there */
        if (resolve_side(m, def->pairs[p].a, "a", &a, msg, sizeof msg) &&
            resolve_side(m, def->pairs[p].b, "b", &b, msg, sizeof msg))
            n += a.n * b.n;
    }
    return n;
}

static void *build_pairs(occ_contact_set *s, const occ_contact_def *def, const char *where, char *err, size_t errlen)
{
    const occ_model *m = s->model;
    int ng = m->n_geoms ? m->n_geoms : 1, mesh_used = 0;
    int *slot_of_geom = malloc(sizeof(int) * (size_t)ng);
    int *owner = calloc((size_t)ng * (size_t)ng, sizeof(int)); /* geom pair -> its pair + 1 */
    if (!slot_of_geom || !owner) {
        free(slot_of_geom), free(owner);
        return fail(err, errlen, where, def->line, "out of memory");
    }
    for (int g = 0; g < ng; g++) slot_of_geom[g] = -1;
    void *ok = err;
    char msg[512];
    for (int p = 0; p < def->n_pairs && ok; p++) {
        const occ_contact_pair_def *pd = &def->pairs[p];
        contact_pair *cp = &s->pairs[p];
        side a, b;
        if (pd->name[0])
            snprintf(cp->name, sizeof cp->name, "%s", pd->name);
        else
            snprintf(cp->name, sizeof cp->name, "%.*s-%.*s", OCC_MODEL_NAME_MAX, pd->a, OCC_MODEL_NAME_MAX, pd->b);
        for (int q = 0; q < p && ok; q++)
            if (strcmp(s->pairs[q].name, cp->name) == 0)
                ok = fail(err, errlen, where, pd->line, "contact pair '%s' is defined twice", cp->name);
        if (ok && (!resolve_side(m, pd->a, "a", &a, msg, sizeof msg) || !resolve_side(m, pd->b, "b", &b, msg, sizeof msg)))
            ok = fail(err, errlen, where, pd->line, "contact pair '%s': %s", cp->name, msg);
        if (ok && a.body == b.body)
            ok = fail(err, errlen, where, pd->line, "contact pair '%s': sides a and b are the same body '%s'", cp->name,
                      m->bodies[a.body].name);
        if (ok && (cp->law = find_law(def, pd->law)) < 0)
            ok = fail(err, errlen, where, pd->line, "contact pair '%s': no contact law '%s'", cp->name, pd->law);
        if (!ok) break;
        cp->body_a = a.body, cp->body_b = b.body;
        cp->first = s->n_candidates;
        for (int ga = a.first; ga < a.first + a.n && ok; ga++)
            for (int gb = b.first; gb < b.first + b.n && ok; gb++) {
                int sa = slot_of(s, slot_of_geom, &mesh_used, ga, msg, sizeof msg);
                int sb = sa < 0 ? -1 : slot_of(s, slot_of_geom, &mesh_used, gb, msg, sizeof msg);
                if (sb < 0) {
                    int bad = sa < 0 ? ga : gb;
                    ok = fail(err, errlen, where, pd->line, "contact pair '%s': geom '%s' of body '%s': %s", cp->name,
                              m->geoms[bad].name, m->bodies[m->geoms[bad].body].name, msg);
                    break;
                }
                int *o = &owner[(size_t)(ga < gb ? ga : gb) * ng + (ga < gb ? gb : ga)];
                if (*o) {
                    ok = fail(err, errlen, where, pd->line, "contact pair '%s': geoms '%s' and '%s' already collide in pair '%s'",
                              cp->name, m->geoms[ga].name, m->geoms[gb].name, s->pairs[*o - 1].name);
                    break;
                }
                *o = p + 1;
                contact_candidate *c = &s->cand[s->n_candidates];
                c->pair = p, c->slot_a = sa, c->slot_b = sb;
                c->points = s->points + (size_t)s->n_candidates * CONTACT_MAX_POINTS;
                c->stick_damping = critical_stick_damping(m, &def->laws[cp->law], a.body, b.body);
                if (def->laws[cp->law].model == OCC_CONTACT_STRESS) {
                    s->slots[sa].needs_world |= m->geoms[ga].type == OCC_GEOMTYPE_MESH;
                    s->slots[sb].needs_world |= m->geoms[gb].type == OCC_GEOMTYPE_MESH;
                }
                s->n_candidates++;
            }
        cp->n = s->n_candidates - cp->first;
    }
    free(slot_of_geom);
    free(owner);
    return ok;
}

static void *create_backend(occ_contact_set *s, const char *where, int line, char *err, size_t errlen)
{
    const occ_geom **geoms = malloc(sizeof *geoms * (size_t)(s->n_slots ? s->n_slots : 1));
    contact_candidate_slots *cs = malloc(sizeof *cs * (size_t)(s->n_candidates ? s->n_candidates : 1));
    char msg[512] = "out of memory";
    if (geoms && cs) {
        for (int i = 0; i < s->n_slots; i++) geoms[i] = s->slots[i].shape.geom;
        for (int c = 0; c < s->n_candidates; c++) cs[c].a = s->cand[c].slot_a, cs[c].b = s->cand[c].slot_b;
        if (s->backend == OCC_CONTACT_BULLET)
            s->bullet = contact_bullet_create(geoms, s->n_slots, cs, s->n_candidates, msg, sizeof msg);
        else
            s->ode = contact_ode_create(geoms, s->n_slots, cs, s->n_candidates, msg, sizeof msg);
    }
    free(geoms);
    free(cs);
    if (!s->ode && !s->bullet) return fail(err, errlen, where, line, "contact: %s", msg);
    return err;
}

occ_contact_set *occ_contact_create(const occ_model *model, occ_data *data, const occ_contact_def *def,
                                    const char *where, char *err, size_t errlen)
{
    if (!where) where = model->file;
    if (def->backend != OCC_CONTACT_ODE && def->backend != OCC_CONTACT_BULLET)
        return fail(err, errlen, where, def->line, "contact: unknown back end %d", (int)def->backend);
    if (!check_laws(def, where, err, errlen)) return NULL;
    occ_contact_set *s = allocate(model, def, count_candidates(model, def));
    if (!s) return fail(err, errlen, where, def->line, "contact: out of memory");
    s->model = model;
    s->data = data;
    s->backend = def->backend;
    s->profile = def->profile;
    s->n_laws = def->n_laws;
    s->n_pairs = def->n_pairs;
    for (int i = 0; i < def->n_laws; i++) s->laws[i] = def->laws[i];
    if (!build_pairs(s, def, where, err, errlen) || !create_backend(s, where, def->line, err, errlen)) {
        occ_contact_free(s);
        return NULL;
    }
    contact_name_channels(s);
    if (occ_data_add_force_producer(data, contact_producer, s)) {
        fail(err, errlen, where, def->line, "contact: %s", occ_data_error(data));
        occ_contact_free(s);
        return NULL;
    }
    return s;
}

void occ_contact_free(occ_contact_set *s)
{
    if (!s) return;
    contact_ode_free(s->ode);
    contact_bullet_free(s->bullet);
    free(s->laws);
    free(s->pairs);
    free(s->slots);
    free(s->cand);
    free(s->points);
    free(s->n_points);
    free(s->mesh_world);
    free(s->motion);
    free(s->channel_names);
    free(s);
}
