/* setup_memo.c - the controller set-up's quadratic programs (synergies, balance activation),
 * remembered per process; see setup_memo.h.
 *
 * A batch or a fit runs one model from one posture many times with other gains, and each run
 * used to solve the same NLopt problems again (0.6 s of a 0.3 s NBDL case). The results depend
 * only on the model, the chain and the state they are computed at; a hit gives back the very
 * numbers the computation gives (it is deterministic), so the memo changes no output. */
#include "control/setup_memo.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "util/fnv.h"

enum { SLOTS = 4 };

typedef struct slot {
    uint64_t key;
    int used;
    occ_synergy_info syn;
    double *balance; /* n_muscles activations */
    double residual;
    occ_qp_report report;
} slot;

static slot synergy_slots[SLOTS], balance_slots[SLOTS];
static int synergy_next, balance_next;

uint64_t ctrl_memo_key(const occ_model *m, const occ_data *d, const occ_chain_def *chain, int what)
{
    uint64_t h = OCC_FNV_OFFSET;
    uintptr_t mp = (uintptr_t)m;
    h = occ_fnv1a(h, &mp, sizeof mp);
    h = occ_fnv1a(h, &what, sizeof what);
    h = occ_fnv1a(h, m->file, strlen(m->file) + 1); /* a model loaded where another one was */
    h = occ_fnv1a(h, &m->n_bodies, sizeof m->n_bodies);
    h = occ_fnv1a(h, &m->n_muscles, sizeof m->n_muscles);
    h = occ_fnv1a(h, chain->head, strlen(chain->head));
    h = occ_fnv1a(h, "/", 1);
    h = occ_fnv1a(h, chain->base, strlen(chain->base));
    h = occ_fnv1a(h, occ_data_gravity(d), 3 * sizeof(double));
    static const double origin[3] = {0, 0, 0};
    for (int b = 0; b < m->n_bodies; b++) {
        occ_kinematics k;
        occ_data_point_kinematics(d, b, origin, &k);
        h = occ_fnv1a(h, k.pos, sizeof k.pos);
        h = occ_fnv1a(h, k.rot, sizeof k.rot);
    }
    for (int i = 0; i < m->n_muscles; i++) {
        const occ_muscle_state *s = occ_data_muscle(d, i);
        double v[4] = {s->length, s->activation, s->fiber_length, s->out.force};
        h = occ_fnv1a(h, v, sizeof v);
    }
    return h;
}

/* Deep copy of a synergy record (n muscles); 0 when out of memory (dst then freed). */
static int copy_synergy(occ_synergy_info *dst, const occ_synergy_info *src)
{
    int n = src->n_muscles;
    size_t sz = sizeof(double) * (size_t)(n ? n : 1);
    *dst = *src;
    dst->moment = malloc(3 * sz);
    dst->translation_force = malloc(3 * sz);
    dst->cocontraction = malloc(sz);
    dst->postural = malloc(sz);
    int ok = dst->moment && dst->translation_force && dst->cocontraction && dst->postural;
    for (int k = 0; k < OCC_DIR_COUNT; k++) ok &= (dst->pattern[k] = malloc(sz)) != NULL;
    for (int k = 0; k < OCC_TDIR_COUNT; k++) ok &= (dst->translation[k] = malloc(sz)) != NULL;
    if (!ok) {
        occ_synergy_info_free(dst);
        return 0;
    }
    memcpy(dst->moment, src->moment, 3 * sz);
    memcpy(dst->translation_force, src->translation_force, 3 * sz);
    memcpy(dst->cocontraction, src->cocontraction, sz);
    memcpy(dst->postural, src->postural, sz);
    for (int k = 0; k < OCC_DIR_COUNT; k++) memcpy(dst->pattern[k], src->pattern[k], sz);
    for (int k = 0; k < OCC_TDIR_COUNT; k++) memcpy(dst->translation[k], src->translation[k], sz);
    return 1;
}

int ctrl_memo_synergy_get(uint64_t key, occ_synergy_info *out)
{
    for (int i = 0; i < SLOTS; i++)
        if (synergy_slots[i].used && synergy_slots[i].key == key) return copy_synergy(out, &synergy_slots[i].syn);
    return 0;
}

void ctrl_memo_synergy_put(uint64_t key, const occ_synergy_info *s)
{
    slot *e = &synergy_slots[synergy_next];
    if (e->used) occ_synergy_info_free(&e->syn);
    e->used = copy_synergy(&e->syn, s);
    e->key = key;
    synergy_next = (synergy_next + 1) % SLOTS;
}

int ctrl_memo_balance_get(uint64_t key, int n, double *a, double *residual, occ_qp_report *report)
{
    for (int i = 0; i < SLOTS; i++) {
        const slot *e = &balance_slots[i];
        if (!e->used || e->key != key) continue;
        memcpy(a, e->balance, sizeof(double) * (size_t)n);
        if (residual) *residual = e->residual;
        if (report) *report = e->report;
        return 1;
    }
    return 0;
}

void ctrl_memo_balance_put(uint64_t key, int n, const double *a, double residual, const occ_qp_report *report)
{
    slot *e = &balance_slots[balance_next];
    free(e->balance);
    e->balance = malloc(sizeof(double) * (size_t)(n ? n : 1));
    e->used = e->balance != NULL;
    if (e->used) memcpy(e->balance, a, sizeof(double) * (size_t)n);
    e->key = key;
    e->residual = residual;
    e->report = *report;
    balance_next = (balance_next + 1) % SLOTS;
}
