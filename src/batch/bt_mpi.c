/* bt_mpi.c - a batch over MPI ranks: rank 0 hands out cases as ranks free up and gathers the
 * results; every rank runs its cases in child processes (a crash kills the child, not the rank).
 *
 * Messages (MPI_CHAR, fields separated by NUL bytes):
 *   TAG_CASE   rank 0 -> rank r: index, timeout (%a), working folder, scenario, output folder,
 *              ID, model path, number of overrides, then path and value of each
 *   TAG_RESULT rank r -> rank 0: index, status (occ_case_status), message
 *   TAG_STOP   rank 0 -> rank r: no data; the rank leaves occ_batch_mpi_serve
 * Ranks poll (MPI_Iprobe, then a 2 ms sleep) rather than block, so that an idle rank leaves
 * its core to the cases. */
#define _POSIX_C_SOURCE 200809L
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "batch/bt_internal.h"
#include "report/rp_util.h"

enum { TAG_CASE = 1, TAG_RESULT = 2, TAG_STOP = 3, SERVE_SLOTS = 256, FIELDS_MAX = 8 + 2 * 4096 };

static int g_rank = -1, g_size = 0;

int occ_batch_mpi_init(int *argc, char ***argv, int *rank, int *size, char *err, size_t errlen)
{
    int started = 0;
    MPI_Initialized(&started);
    if (!started && MPI_Init(argc, argv) != MPI_SUCCESS) return snprintf(err, errlen, "MPI_Init failed"), 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    *rank = g_rank;
    *size = g_size;
    return 0;
}

void occ_batch_mpi_finish(void)
{
    if (g_rank < 0) return;
    for (int r = 1; g_rank == 0 && r < g_size; r++) MPI_Send(NULL, 0, MPI_CHAR, r, TAG_STOP, MPI_COMM_WORLD);
    MPI_Finalize();
    g_rank = -1;
}

static void nap(void)
{
    struct timespec d = {0, 2000000};
    nanosleep(&d, NULL);
}

static void add_field(rp_buf *b, const char *s) { rp_buf_addn(b, s, strlen(s) + 1); }

/* Splits a message into its NUL-terminated fields; the count, or -1 if it is malformed. */
static int split_fields(char *data, int len, char **f, int cap)
{
    int n = 0;
    for (int i = 0; i < len && n < cap; n++) {
        f[n] = data + i;
        i += (int)strnlen(data + i, (size_t)(len - i)) + 1;
        if (i > len) return -1;
    }
    return len > 0 && data[len - 1] == 0 ? n : -1;
}

/* Receives the pending message of `st` (its source and tag) into a new buffer. */
static char *receive(const MPI_Status *probed, int *len)
{
    MPI_Get_count(probed, MPI_CHAR, len);
    char *data = malloc((size_t)*len + 1);
    MPI_Recv(data, *len, MPI_CHAR, probed->MPI_SOURCE, probed->MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return data;
}

/* ------------------------------------------------------------------ rank 0 */

static int root_task(int index, void *user, char *msg, size_t msglen)
{
    bt_batch *b = user;
    return bt_job_execute(&b->jobs[index], b->models, msg, msglen);
}

static int send_case(const bt_job *j, int index, const char *cwd, int rank, char *err, size_t errlen)
{
    rp_buf m = {0};
    char num[64];
    snprintf(num, sizeof num, "%d", index);
    add_field(&m, num);
    snprintf(num, sizeof num, "%a", j->timeout);
    add_field(&m, num);
    add_field(&m, cwd);
    add_field(&m, j->scenario);
    add_field(&m, j->out_dir);
    add_field(&m, j->id);
    add_field(&m, j->model_path);
    snprintf(num, sizeof num, "%d", j->n_ov);
    add_field(&m, num);
    for (int k = 0; k < j->n_ov; k++) {
        add_field(&m, j->ov[k].path);
        add_field(&m, j->ov[k].value);
    }
    int ok = !m.failed && MPI_Send(m.s, (int)m.len, MPI_CHAR, rank, TAG_CASE, MPI_COMM_WORLD) == MPI_SUCCESS;
    rp_buf_free(&m);
    if (!ok) snprintf(err, errlen, "cannot send a case to rank %d", rank);
    return !ok;
}

/* Rank 0's hand-out state. */
typedef struct dispatch {
    bt_batch *b;
    const int *todo;
    int n_todo, next, remote, per, status;
    int *outstanding; /* cases running on each rank */
    rp_pool *local;
    char cwd[BT_PATH];
    char *err;
    size_t errlen;
} dispatch;

/* Gives every rank with a free slot, rank 0's own pool included, its next case. */
static int refill(dispatch *d)
{
    int acted = 0;
    for (int r = 1; r < g_size && !d->status; r++)
        while (d->outstanding[r] < d->per && d->next < d->n_todo && !d->status) {
            int i = d->todo[d->next];
            if ((d->status = send_case(&d->b->jobs[i], i, d->cwd, r, d->err, d->errlen))) break;
            d->outstanding[r]++, d->remote++, d->next++, acted = 1;
        }
    while (!d->status && d->next < d->n_todo && rp_pool_idle(d->local)) {
        int i = d->todo[d->next];
        bt_models_preload(d->b->models, d->b->jobs[i].model_path);
        bt_models_warm(d->b->models, &d->b->jobs[i]);
        if ((d->status = rp_pool_start(d->local, i, d->b->jobs[i].timeout, d->err, d->errlen))) break;
        d->next++, acted = 1;
    }
    return acted;
}

/* A result message from another rank: 1 when one was there (recorded after the rank has its
 * next case), 0 otherwise. */
static int take_result(dispatch *d)
{
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return 0;
    int len;
    char *data = receive(&st, &len), *f[3];
    d->outstanding[st.MPI_SOURCE]--;
    d->remote--;
    refill(d);
    int index = -1;
    if (data && split_fields(data, len, f, 3) == 3) index = atoi(f[0]);
    if (index >= 0 && index < d->b->n) bt_batch_finished(d->b, index, (occ_case_status)atoi(f[1]), f[2], 0, st.MPI_SOURCE);
    free(data);
    return 1;
}

int bt_mpi_execute(bt_batch *b, const int *todo, int n_todo, char *err, size_t errlen)
{
    if (g_rank != 0) return snprintf(err, errlen, "an MPI batch runs on rank 0 after occ_batch_mpi_init"), 1;
    dispatch d = {.b = b, .todo = todo, .n_todo = n_todo, .per = b->o->jobs > 0 ? b->o->jobs : 1, .err = err, .errlen = errlen};
    if (!getcwd(d.cwd, sizeof d.cwd)) return snprintf(err, errlen, "cannot tell the working folder"), 1;
    d.outstanding = calloc((size_t)g_size, sizeof *d.outstanding);
    d.local = rp_pool_create(d.per, root_task, b);
    if (!d.outstanding || !d.local) {
        free(d.outstanding), rp_pool_free(d.local);
        return snprintf(err, errlen, "out of memory"), 1;
    }
    while (!d.status && (d.next < n_todo || d.remote > 0 || rp_pool_busy(d.local))) {
        int acted = refill(&d), index;
        rp_task_result tr;
        while (rp_pool_wait(d.local, 0, &index, &tr)) {
            refill(&d);
            occ_case_status st;
            char msg[OCC_BATCH_ERR_LEN];
            bt_job_settle(&b->jobs[index], &tr, &st, msg, sizeof msg);
            bt_batch_finished(b, index, st, msg, 0, 0);
            acted = 1;
        }
        while (take_result(&d)) acted = 1;
        if (!acted) nap();
    }
    rp_pool_free(d.local);
    free(d.outstanding);
    return d.status;
}

/* ------------------------------------------------------------------ ranks >= 1 */

typedef struct served {
    char *data;        /* the message; the job's strings point into it */
    const char *cwd;   /* rank 0's working folder: the cases' relative paths are relative to it */
    occ_override *ov;
    bt_job job;
    int index;         /* the case index on rank 0 */
} served;

typedef struct serve_ctx {
    served *slot[SERVE_SLOTS];
    bt_models *models;
} serve_ctx;

static int serve_task(int slot, void *user, char *msg, size_t msglen)
{
    serve_ctx *x = user;
    return bt_job_execute(&x->slot[slot]->job, x->models, msg, msglen);
}

static void free_served(served *s)
{
    if (!s) return;
    free(s->data), free(s->ov), free(s);
}

/* A TAG_CASE message into a job; NULL if malformed or out of memory. */
static served *decode_case(char *data, int len)
{
    static char *f[FIELDS_MAX];
    served *s = calloc(1, sizeof *s);
    int n = s ? split_fields(data, len, f, FIELDS_MAX) : -1;
    int n_ov = n >= 8 ? atoi(f[7]) : -1;
    if (!s || n_ov < 0 || n != 8 + 2 * n_ov || !(s->ov = calloc((size_t)n_ov + 1, sizeof *s->ov))) {
        free(s);
        free(data);
        return NULL;
    }
    s->data = data;
    s->index = atoi(f[0]);
    s->cwd = f[2];
    for (int k = 0; k < n_ov; k++) s->ov[k] = (occ_override){f[8 + 2 * k], f[9 + 2 * k]};
    s->job = (bt_job){.scenario = f[3], .ov = s->ov, .n_ov = n_ov, .out_dir = f[4], .timeout = strtod(f[1], NULL)};
    snprintf(s->job.id, sizeof s->job.id, "%s", f[5]);
    snprintf(s->job.model_path, sizeof s->job.model_path, "%s", f[6]);
    return s;
}

static void send_result(int index, occ_case_status st, const char *msg)
{
    rp_buf m = {0};
    char num[32];
    snprintf(num, sizeof num, "%d", index);
    add_field(&m, num);
    snprintf(num, sizeof num, "%d", (int)st);
    add_field(&m, num);
    add_field(&m, msg);
    if (!m.failed) MPI_Send(m.s, (int)m.len, MPI_CHAR, 0, TAG_RESULT, MPI_COMM_WORLD);
    rp_buf_free(&m);
}

/* A new case from rank 0 started in a free slot (or answered at once if it cannot start). */
static void start_served(serve_ctx *x, rp_pool *pool, char *data, int len)
{
    served *s = decode_case(data, len);
    int slot = -1;
    for (int k = 0; k < SERVE_SLOTS && slot < 0; k++)
        if (!x->slot[k]) slot = k;
    char err[512];
    if (!s || slot < 0) {
        int index = s ? s->index : -1;
        free_served(s);
        send_result(index, OCC_CASE_CRASHED, "the rank could not take the case");
        return;
    }
    if (chdir(s->cwd) != 0) {
        snprintf(err, sizeof err, "%.400s: cannot enter rank 0's working folder on this rank", s->cwd);
        send_result(s->index, OCC_CASE_BAD, err);
        free_served(s);
        return;
    }
    x->slot[slot] = s;
    bt_models_preload(x->models, s->job.model_path);
    bt_models_warm(x->models, &s->job);
    if (rp_pool_start(pool, slot, s->job.timeout, err, sizeof err)) {
        send_result(s->index, OCC_CASE_CRASHED, err);
        free_served(s);
        x->slot[slot] = NULL;
    }
}

int occ_batch_mpi_serve(char *err, size_t errlen)
{
    if (g_rank < 1) return snprintf(err, errlen, "occ_batch_mpi_serve runs on ranks >= 1 after occ_batch_mpi_init"), 1;
    serve_ctx x = {{0}, bt_models_create()};
    rp_pool *pool = rp_pool_create(SERVE_SLOTS, serve_task, &x);
    if (!pool || !x.models) {
        rp_pool_free(pool), bt_models_free(x.models);
        return snprintf(err, errlen, "out of memory"), 1;
    }
    for (int stop = 0; !stop;) {
        int acted = 0, flag = 0, len;
        MPI_Status st;
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (flag) {
            char *data = receive(&st, &len);
            acted = 1;
            if (st.MPI_TAG == TAG_CASE) start_served(&x, pool, data, len);
            else free(data), stop = st.MPI_TAG == TAG_STOP;
        }
        int slot;
        rp_task_result tr;
        while (rp_pool_wait(pool, 0, &slot, &tr)) {
            occ_case_status cs;
            char msg[OCC_BATCH_ERR_LEN];
            bt_job_settle(&x.slot[slot]->job, &tr, &cs, msg, sizeof msg);
            send_result(x.slot[slot]->index, cs, msg);
            free_served(x.slot[slot]);
            x.slot[slot] = NULL;
            acted = 1;
        }
        if (!acted) nap();
    }
    rp_pool_free(pool);
    for (int k = 0; k < SERVE_SLOTS; k++) free_served(x.slot[k]);
    bt_models_free(x.models);
    return 0;
}
