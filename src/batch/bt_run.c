/* bt_run.c - occ_batch_run: IDs, cases already complete, the local worker pool, results. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch/bt_internal.h"
#include "report/rp_util.h"

const char *occ_case_status_name(occ_case_status s)
{
    static const char *const names[] = {"pending", "ok", "failed", "bad", "crashed", "timeout"};
    return s >= OCC_CASE_PENDING && s <= OCC_CASE_TIMEOUT ? names[s] : "?";
}

int occ_batch_default_jobs(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n >= 1 ? (int)n : 1;
}

/* Metrics (and the channels for table_fn) of a case that ran; a metric that cannot be had
 * fails the case with the reason. */
static occ_csv_table *measure(bt_batch *b, occ_case_result *r)
{
    if (r->status != OCC_CASE_OK || (!b->o->n_metrics && !b->table_fn)) return NULL;
    char path[BT_PATH + 32], err[OCC_BATCH_ERR_LEN];
    occ_batch_case_dir(b->o->out_dir, r->id, path, sizeof path - 16);
    strcat(path, "/channels.csv");
    occ_csv_table *t = occ_csv_read(path, err, sizeof err);
    if (!t) {
        r->status = OCC_CASE_FAILED;
        snprintf(r->error, sizeof r->error, "%s", err);
        return NULL;
    }
    for (int k = 0; k < b->o->n_metrics; k++) {
        const occ_batch_metric *m = &b->o->metrics[k];
        if (bt_metric_eval_table(m, t, &r->metric[k], err, sizeof err) == 0) continue;
        r->metric[k] = NAN;
        r->status = OCC_CASE_FAILED;
        snprintf(r->error, sizeof r->error, "summary '%s': %.900s", m->name, err);
        break;
    }
    return t;
}

void bt_batch_finished(bt_batch *b, int index, occ_case_status st, const char *msg, int skipped, int rank)
{
    occ_case_result *r = &b->res[index];
    r->status = st;
    r->skipped = skipped;
    r->rank = rank;
    snprintf(r->error, sizeof r->error, "%s", st == OCC_CASE_OK ? "" : msg);
    occ_csv_table *t = measure(b, r);
    if (b->table_fn) b->table_fn(index, r, t, b->table_user);
    occ_csv_free(t);
    /* the case itself, then the identical cases that share its result */
    for (int i = index; i >= 0 && i < b->n; i = b->next_same[i]) {
        if (i != index) b->res[i] = *r;
        b->done++;
        if (b->o->on_case) b->o->on_case(i, &b->res[i], b->done, b->n, b->o->user);
    }
}

/* ------------------------------------------------------------------ the local pool */

typedef struct local_ctx {
    bt_batch *b;
    const int *todo;
} local_ctx;

static int local_task(int i, void *user, char *msg, size_t msglen)
{
    const local_ctx *x = user;
    return bt_job_execute(&x->b->jobs[x->todo[i]], x->b->models, msg, msglen);
}

static void local_before(int i, void *user)
{
    const local_ctx *x = user;
    bt_models_preload(x->b->models, x->b->jobs[x->todo[i]].model_path);
    bt_models_warm(x->b->models, &x->b->jobs[x->todo[i]]);
}

static void local_done(int i, const rp_task_result *r, void *user)
{
    const local_ctx *x = user;
    occ_case_status st;
    char msg[OCC_BATCH_ERR_LEN];
    bt_job_settle(&x->b->jobs[x->todo[i]], r, &st, msg, sizeof msg);
    bt_batch_finished(x->b, x->todo[i], st, msg, 0, 0);
}

static int local_execute(bt_batch *b, const int *todo, int n_todo, char *err, size_t errlen)
{
    double *limits = calloc((size_t)n_todo + 1, sizeof *limits);
    if (!limits) return snprintf(err, errlen, "out of memory"), 1;
    for (int i = 0; i < n_todo; i++) limits[i] = b->jobs[todo[i]].timeout;
    local_ctx x = {b, todo};
    rp_pool_hooks hooks = {local_before, local_done, &x};
    int jobs = b->o->jobs > 0 ? b->o->jobs : occ_batch_default_jobs();
    int status = n_todo ? rp_pool_run_hooked(n_todo, jobs, limits, local_task, &x, &hooks, NULL, err, errlen) : 0;
    free(limits);
    return status;
}

/* ------------------------------------------------------------------ the batch */

typedef struct id_index {
    const char *id;
    int index;
} id_index;

static int by_id(const void *a, const void *b)
{
    const id_index *x = a, *y = b;
    int c = strcmp(x->id, y->id);
    return c ? c : (x->index > y->index) - (x->index < y->index);
}

/* same_as / next_same: identical cases point at the first of them, which chains to the others. */
static int link_identical(bt_batch *b)
{
    id_index *order = malloc(((size_t)b->n + 1) * sizeof *order);
    if (!order) return 1;
    for (int i = 0; i < b->n; i++) {
        order[i] = (id_index){b->jobs[i].id, i};
        b->same_as[i] = b->next_same[i] = -1;
    }
    qsort(order, (size_t)b->n, sizeof *order, by_id); /* by (ID, index): the first comes first */
    for (int k = 1; k < b->n; k++) {
        int prev = order[k - 1].index, cur = order[k].index;
        if (strcmp(order[k - 1].id, order[k].id) != 0) continue;
        b->same_as[cur] = b->same_as[prev] >= 0 ? b->same_as[prev] : prev;
        b->next_same[prev] = cur;
    }
    free(order);
    return 0;
}

int bt_batch_run(const occ_batch_case *cases, int n, const occ_batch_options *o, occ_case_result *res,
                 bt_table_fn table_fn, void *table_user, char *err, size_t errlen)
{
    if (!o->out_dir || !o->out_dir[0]) return snprintf(err, errlen, "the batch needs an output folder"), 1;
    if (o->n_metrics < 0 || o->n_metrics > OCC_BATCH_METRICS_MAX)
        return snprintf(err, errlen, "at most %d summary metrics, got %d", OCC_BATCH_METRICS_MAX, o->n_metrics), 1;
    char cases_dir[BT_PATH];
    snprintf(cases_dir, sizeof cases_dir, "%s/cases", o->out_dir);
    if (rp_mkdir_p(cases_dir, err, errlen)) return 1;

    bt_batch b = {.cases = cases, .n = n, .o = o, .res = res, .table_fn = table_fn, .table_user = table_user};
    b.jobs = calloc((size_t)n + 1, sizeof *b.jobs);
    b.same_as = calloc((size_t)n + 1, sizeof *b.same_as);
    b.next_same = calloc((size_t)n + 1, sizeof *b.next_same);
    int *todo = calloc((size_t)n + 1, sizeof *todo);
    bt_files *files = bt_files_create();
    b.models = bt_models_create();
    int status = 1;
    if (!b.jobs || !b.same_as || !b.next_same || !todo || !files || !b.models) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    for (int i = 0; i < n; i++) {
        bt_job *j = &b.jobs[i];
        *j = (bt_job){.scenario = cases[i].scenario, .ov = cases[i].ov, .n_ov = cases[i].n_ov,
                      .out_dir = o->out_dir, .timeout = o->timeout};
        bt_job_identify(j, files);
        memset(&res[i], 0, sizeof res[i]);
        memcpy(res[i].id, j->id, sizeof res[i].id);
        for (int k = 0; k < OCC_BATCH_METRICS_MAX; k++) res[i].metric[k] = NAN;
    }
    if (link_identical(&b)) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    /* cases complete from an earlier run first, in case order; the rest is to run */
    int n_todo = 0;
    for (int i = 0; i < n; i++) {
        if (b.same_as[i] >= 0) continue;
        char final[BT_PATH], msg[OCC_BATCH_ERR_LEN];
        occ_case_status st;
        occ_batch_case_dir(o->out_dir, b.jobs[i].id, final, sizeof final);
        if (!o->rerun && bt_folder_read(final, &st, msg, sizeof msg)) bt_batch_finished(&b, i, st, msg, 1, 0);
        else todo[n_todo++] = i;
    }
    status = o->mpi ? bt_mpi_execute(&b, todo, n_todo, err, errlen) : local_execute(&b, todo, n_todo, err, errlen);
done:
    bt_models_free(b.models);
    bt_files_free(files);
    free(todo), free(b.jobs), free(b.same_as), free(b.next_same);
    return status;
}

int occ_batch_run(const occ_batch_case *cases, int n, const occ_batch_options *o, occ_case_result *res,
                  char *err, size_t errlen)
{
    return bt_batch_run(cases, n, o, res, NULL, NULL, err, errlen);
}
