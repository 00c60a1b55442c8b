/* bt_internal.h - the parts of occusim batch shared by src/batch/ (public side: occusim/batch.h).
 *
 * A job is one case ready to run: its definition, its ID and where its folder goes. The process
 * that runs a worker pool (the batch's own process, or an MPI rank) starts each job in a child
 * (bt_job_execute there), then settles its end (bt_job_settle), which gives every job a status
 * and a message whatever the way its child ended. */
#ifndef OCC_BT_INTERNAL_H
#define OCC_BT_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "occusim/batch.h"
#include "occusim/model.h"
#include "report/rp_pool.h"
#include "util/csv_table.h"

enum { BT_PATH = 4096 };

typedef struct bt_job {
    const char *scenario;    /* base scenario file */
    const occ_override *ov;
    int n_ov;
    const char *out_dir;     /* the batch's folder */
    char id[OCC_BATCH_ID_LEN];
    char model_path[BT_PATH]; /* the model the overridden scenario names, "" if unknown or seated */
    double timeout;          /* s, <= 0 none */
} bt_job;

/* ------------------------------------------------------------------ bt_id.c */

/* Hashes of the files named by scenarios, each file read once per batch. */
typedef struct bt_files bt_files;
bt_files *bt_files_create(void);
void bt_files_free(bt_files *f);

/* The job's ID and model path from its definition (job->scenario, ov, n_ov). A scenario that
 * cannot be read or overridden still gets an ID (of what could be read); its child reports the
 * error. */
void bt_job_identify(bt_job *job, bt_files *files);

/* ------------------------------------------------------------------ bt_folder.c */

/* The folder OUT/cases/ID and its temporary twin OUT/cases/ID.tmp. */
void bt_job_dirs(const bt_job *job, char *final, char *tmp, size_t len);

/* rm -rf of a folder this batch made (a missing one is fine); 0 or 1. */
int bt_rm_rf(const char *dir);

/* A fresh temporary folder with case.yaml in it. 0, or 1 with a message. */
int bt_folder_prepare(const bt_job *job, const char *tmp, char *err, size_t errlen);
/* Writes tmp/status and renames tmp to final (replacing an older final). 0, or 1 with a message. */
int bt_folder_commit(const char *tmp, const char *final, occ_case_status st, const char *msg, char *err,
                     size_t errlen);
/* The result in FINAL/status: 1 when it holds one that needs no rerun (ok with its channels,
 * failed, bad), with the status and message; 0 otherwise. */
int bt_folder_read(const char *final, occ_case_status *st, char *msg, size_t msglen);

/* ------------------------------------------------------------------ bt_exec.c */

/* Models loaded once in the pool's process, before its children start, and shared by them. */
typedef struct bt_models bt_models;
bt_models *bt_models_create(void);
void bt_models_free(bt_models *m);
/* Loads the model at path unless it is loaded or failed before (a failure is left to the case). */
void bt_models_preload(bt_models *m, const char *path);
/* Once per loaded model, in the parent: runs a job's settling and first step (output removed)
 * so that the controllers' set-up solves are remembered (src/control/setup_memo.h) and the
 * children forked after it reuse them. Failures are left to the case. */
void bt_models_warm(bt_models *m, const bt_job *job);

/* In the child: runs the job into its folder (models may be NULL: it loads its own); the exit
 * status (0 ok, 1 failed, 2 bad). */
int bt_job_execute(const bt_job *job, bt_models *models, char *msg, size_t msglen);

/* In the pool's process after the child ended: the case status and message; for a child that
 * crashed or timed out, writes the case folder it could not write. */
void bt_job_settle(const bt_job *job, const rp_task_result *r, occ_case_status *st, char *msg, size_t msglen);

/* ------------------------------------------------------------------ bt_run.c */

/* Called with each finished case's channels (NULL when it has none), before on_case. */
typedef void (*bt_table_fn)(int index, const occ_case_result *r, const occ_csv_table *channels, void *user);

typedef struct bt_batch bt_batch;
struct bt_batch {
    const occ_batch_case *cases;
    int n;
    const occ_batch_options *o;
    occ_case_result *res;
    bt_job *jobs;
    int *same_as;   /* the first case with the same ID, or -1 */
    int *next_same; /* the next case with the same ID, or -1 */
    int done;
    bt_models *models;
    bt_table_fn table_fn;
    void *table_user;
};

int bt_batch_run(const occ_batch_case *cases, int n, const occ_batch_options *o, occ_case_result *res,
                 bt_table_fn table_fn, void *table_user, char *err, size_t errlen);

/* Records the end of case `index`, run by MPI rank `rank` (metrics, duplicates, callbacks). */
void bt_batch_finished(bt_batch *b, int index, occ_case_status st, const char *msg, int skipped, int rank);

/* ------------------------------------------------------------------ bt_mpi.c */

/* Rank 0's side of occ_batch_run with mpi: runs todo[0..n_todo-1] (case indices) on every rank. */
int bt_mpi_execute(bt_batch *b, const int *todo, int n_todo, char *err, size_t errlen);

/* ------------------------------------------------------------------ bt_metric.c */

/* The metric on a parsed channels table. 0, or 2 with a message. */
int bt_metric_eval_table(const occ_batch_metric *m, const occ_csv_table *t, double *value, char *err,
                         size_t errlen);

/* ------------------------------------------------------------------ bt_h5.c */

typedef struct bt_h5 bt_h5;
/* A new (partial) file that cases are added to as they finish. NULL with a message. */
bt_h5 *bt_h5_create(const char *path, char *err, size_t errlen);
void bt_h5_close(bt_h5 *h);
/* Case `index` (its group /cases/ID, once per ID); t its channels or NULL. 0, or 1 with a message. */
int bt_h5_add_case(bt_h5 *h, const occ_batch_case *c, int index, const occ_case_result *r, const occ_csv_table *t,
                   char *err, size_t errlen);
/* The final file at path (written to path.tmp, then renamed): the groups of h in case order. */
int bt_h5_finish(bt_h5 *h, const char *path, const char *batch, const occ_case_result *res, int n, char *err,
                 size_t errlen);

#endif
