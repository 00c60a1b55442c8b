/* bt_exec.c - one case in its child process, the models its children share, and the end of a
 * child turned into a case status. */
#define _XOPEN_SOURCE 700
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch/bt_internal.h"
#include "occusim/run.h"

typedef struct bt_model_entry {
    char *path;       /* realpath */
    occ_model *model; /* NULL: it did not load here; the case loads it and reports why */
    int warmed;       /* a first case's set-up ran in this process (bt_models_warm) */
} bt_model_entry;

struct bt_models {
    int n, cap;
    bt_model_entry *e;
};

bt_models *bt_models_create(void) { return calloc(1, sizeof(bt_models)); }

void bt_models_free(bt_models *m)
{
    if (!m) return;
    for (int i = 0; i < m->n; i++) {
        free(m->e[i].path);
        occ_model_free(m->e[i].model);
    }
    free(m->e);
    free(m);
}

static bt_model_entry *find(bt_models *m, const char *path, char *real)
{
    if (!m || !realpath(path, real)) return NULL;
    for (int i = 0; i < m->n; i++)
        if (strcmp(m->e[i].path, real) == 0) return &m->e[i];
    return NULL;
}

void bt_models_preload(bt_models *m, const char *path)
{
    char real[PATH_MAX];
    if (!path[0] || find(m, path, real) || !realpath(path, real)) return;
    if (m->n == m->cap) {
        int cap = m->cap ? 2 * m->cap : 4;
        bt_model_entry *e = realloc(m->e, (size_t)cap * sizeof *e);
        if (!e) return;
        m->e = e;
        m->cap = cap;
    }
    char err[1024];
    bt_model_entry *e = &m->e[m->n];
    if (!(e->path = strdup(real))) return;
    e->model = occ_model_load(real, err, sizeof err);
    e->warmed = 0;
    m->n++;
}

void bt_models_warm(bt_models *m, const bt_job *job)
{
    char real[PATH_MAX], final[BT_PATH], tmp[BT_PATH], dir[BT_PATH + 8], msg[1024];
    bt_model_entry *e = find(m, job->model_path, real);
    if (!e || !e->model || e->warmed) return;
    e->warmed = 1;
    occ_scenario *sc = occ_scenario_load_with(job->scenario, job->ov, job->n_ov, msg, sizeof msg);
    if (!sc || sc->seat.present) {
        occ_scenario_free(sc);
        return;
    }
    /* its settling and one step: what the controllers set up is then remembered here
     * (src/control/setup_memo.h), and every child forked after it starts with that */
    sc->duration = sc->sim.step;
    bt_job_dirs(job, final, tmp, sizeof final);
    snprintf(dir, sizeof dir, "%s.warm", tmp);
    occ_run_with_model(sc, e->model, dir, NULL, NULL, NULL, msg, sizeof msg);
    bt_rm_rf(dir);
    occ_scenario_free(sc);
}

static occ_case_status status_of_exit(int code)
{
    return code == 0 ? OCC_CASE_OK : code == 2 ? OCC_CASE_BAD : OCC_CASE_FAILED;
}

int bt_job_execute(const bt_job *job, bt_models *models, char *msg, size_t msglen)
{
    char final[BT_PATH], tmp[BT_PATH], why[BT_PATH];
    bt_job_dirs(job, final, tmp, sizeof final);
    if (bt_folder_prepare(job, tmp, msg, msglen)) return 1;
    int status = 2;
    msg[0] = 0;
    occ_scenario *sc = occ_scenario_load_with(job->scenario, job->ov, job->n_ov, msg, msglen);
    if (sc) {
        char real[PATH_MAX];
        bt_model_entry *e = sc->seat.present ? NULL : find(models, sc->model_path, real);
        occ_run_stats stats;
        status = e && e->model ? occ_run_with_model(sc, e->model, tmp, NULL, NULL, &stats, msg, msglen)
                               : occ_run_scenario(sc, tmp, NULL, NULL, &stats, msg, msglen);
        if (status == 0) msg[0] = 0;
        occ_scenario_free(sc);
    }
    if (bt_folder_commit(tmp, final, status_of_exit(status), msg, why, sizeof why)) {
        snprintf(msg, msglen, "%s", why);
        return 1;
    }
    return status;
}

void bt_job_settle(const bt_job *job, const rp_task_result *r, occ_case_status *st, char *msg, size_t msglen)
{
    if (r->status >= 0 && r->status <= 2) {
        *st = status_of_exit(r->status);
        snprintf(msg, msglen, "%s", r->msg);
        return;
    }
    /* the child could not finish its folder: write it here, with the reason */
    *st = r->timed_out ? OCC_CASE_TIMEOUT : OCC_CASE_CRASHED;
    if (r->status > 2) snprintf(msg, msglen, "the worker process exited with status %d", r->status);
    else snprintf(msg, msglen, "%s", r->msg);
    char final[BT_PATH], tmp[BT_PATH], why[BT_PATH];
    bt_job_dirs(job, final, tmp, sizeof final);
    if (bt_folder_prepare(job, tmp, why, sizeof why) || bt_folder_commit(tmp, final, *st, msg, why, sizeof why)) {
        size_t len = strlen(msg);
        snprintf(msg + len, msglen - len, "; %s", why);
    }
}
