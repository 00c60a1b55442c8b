/* bt_id.c - case IDs: a 64-bit FNV-1a hash of the case definition and of the files it names. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "batch/bt_internal.h"
#include "occusim/occusim.h"
#include "scenario/override.h"
#include "scenario/yaml_doc.h"
#include "util/fnv.h"

/* A string and its terminating NUL, so that "ab"+"c" and "a"+"bc" differ. */
static void feed_str(uint64_t *h, const char *s) { *h = occ_fnv1a(*h, s, strlen(s) + 1); }

static void feed_u64(uint64_t *h, uint64_t v)
{
    unsigned char b[8];
    for (int i = 0; i < 8; i++) b[i] = (unsigned char)(v >> (8 * i)); /* the same on any byte order */
    *h = occ_fnv1a(*h, b, sizeof b);
}

struct bt_files {
    int n, cap;
    char **path;
    uint64_t *hash; /* FNV-1a of the bytes, or 0 for a path that is not a readable regular file */
    int *regular;
};

bt_files *bt_files_create(void) { return calloc(1, sizeof(bt_files)); }

void bt_files_free(bt_files *f)
{
    if (!f) return;
    for (int i = 0; i < f->n; i++) free(f->path[i]);
    free(f->path), free(f->hash), free(f->regular), free(f);
}

static uint64_t hash_bytes(const char *path, int *ok)
{
    uint64_t h = OCC_FNV_OFFSET;
    *ok = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp) return 0;
    char buf[65536];
    size_t k;
    while ((k = fread(buf, 1, sizeof buf, fp)) > 0) h = occ_fnv1a(h, buf, k);
    *ok = !ferror(fp);
    fclose(fp);
    return h;
}

/* 1 with the hash of the bytes when path is a readable regular file. Looked up once. */
static int file_hash(bt_files *f, const char *path, uint64_t *hash)
{
    for (int i = 0; i < f->n; i++)
        if (strcmp(f->path[i], path) == 0) return *hash = f->hash[i], f->regular[i];
    struct stat st;
    int regular = stat(path, &st) == 0 && S_ISREG(st.st_mode);
    uint64_t h = regular ? hash_bytes(path, &regular) : 0;
    if (f->n == f->cap) {
        int cap = f->cap ? 2 * f->cap : 16;
        char **p = realloc(f->path, (size_t)cap * sizeof *p);
        if (p) f->path = p;
        uint64_t *q = realloc(f->hash, (size_t)cap * sizeof *q);
        if (q) f->hash = q;
        int *r = realloc(f->regular, (size_t)cap * sizeof *r);
        if (r) f->regular = r;
        if (p && q && r) f->cap = cap;
    }
    char *copy = f->n < f->cap ? strdup(path) : NULL;
    if (copy) {
        f->path[f->n] = copy;
        f->hash[f->n] = h;
        f->regular[f->n++] = regular;
    }
    *hash = h;
    return regular;
}

typedef struct walk {
    const char *scenario;
    bt_files *files;
    uint64_t h;
} walk;

/* Every scalar that names a regular file (relative to the scenario's folder) adds the file's
 * text and bytes: the model, CSV inputs, whatever a scenario may name. */
static void walk_node(walk *w, yaml_document_t *doc, yaml_node_t *n)
{
    if (n->type == YAML_SCALAR_NODE) {
        const char *text = (const char *)n->data.scalar.value;
        char path[BT_PATH];
        uint64_t fh;
        if (!*text || strlen(text) >= BT_PATH / 2) return;
        occ_yaml_resolve_path(w->scenario, text, path, sizeof path);
        if (!file_hash(w->files, path, &fh)) return;
        feed_str(&w->h, "file");
        feed_str(&w->h, text);
        feed_u64(&w->h, fh);
    } else if (n->type == YAML_SEQUENCE_NODE) {
        for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++)
            walk_node(w, doc, yaml_document_get_node(doc, *it));
    } else if (n->type == YAML_MAPPING_NODE) {
        for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++)
            walk_node(w, doc, yaml_document_get_node(doc, p->value));
    }
}

void bt_job_identify(bt_job *job, bt_files *files)
{
    walk w = {job->scenario, files, OCC_FNV_OFFSET};
    feed_str(&w.h, "occusim batch case 1");
    feed_str(&w.h, occ_version());
    uint64_t sh;
    if (file_hash(files, job->scenario, &sh)) feed_u64(&w.h, sh);
    else feed_str(&w.h, job->scenario); /* unreadable: its child reports why */
    feed_u64(&w.h, (uint64_t)job->n_ov);
    for (int i = 0; i < job->n_ov; i++) {
        feed_str(&w.h, job->ov[i].path);
        feed_str(&w.h, job->ov[i].value);
    }
    job->model_path[0] = 0;
    char err[1024];
    occ_yaml y;
    if (occ_yaml_open(&y, job->scenario, err, sizeof err) && occ_override_apply_all(&y, job->ov, job->n_ov, err, sizeof err)) {
        yaml_node_t *root = occ_yaml_root(&y);
        walk_node(&w, &y.doc, root);
        /* a seated model is built per scenario (its rig, its adjustments): nothing to share */
        int plain = occ_yaml_is_map(root) && !occ_yaml_get(&y, root, "seat");
        yaml_node_t *model = plain ? occ_yaml_get(&y, root, "model") : NULL;
        if (model && occ_yaml_str(model))
            occ_yaml_resolve_path(job->scenario, occ_yaml_str(model), job->model_path, sizeof job->model_path);
    } else {
        feed_str(&w.h, "unreadable");
    }
    occ_yaml_close(&y);
    snprintf(job->id, sizeof job->id, "%016llx", (unsigned long long)w.h);
}

int occ_batch_case_id(const occ_batch_case *c, char id[OCC_BATCH_ID_LEN], char *err, size_t errlen)
{
    bt_files *files = bt_files_create();
    if (!files) return snprintf(err, errlen, "out of memory"), 1;
    bt_job job = {.scenario = c->scenario, .ov = c->ov, .n_ov = c->n_ov};
    bt_job_identify(&job, files);
    bt_files_free(files);
    memcpy(id, job.id, OCC_BATCH_ID_LEN);
    return 0;
}
