/* commands.c - occusim run, check and info. */
#define _POSIX_C_SOURCE 200809L
#include "cli/commands.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "batch/fit_spec.h"
#include "batch/tf6_spec.h"
#include "occusim/batch.h"
#include "occusim/occusim.h"
#include "scenario/yaml_doc.h"

enum { ERR_LEN = 2048 };

int occ_cli_help(int argc, char **argv, const char *usage)
{
    for (int i = 0; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(usage, stdout);
            return 1;
        }
    return 0;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* A progress line on a terminal, once the run has taken about a second. */
typedef struct progress_state {
    struct timespec start;
    int shown;
} progress_state;

static double elapsed(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

static void show_progress(double t, double t_end, void *user)
{
    progress_state *p = user;
    double w = elapsed(&p->start);
    if (w < 1.0) return;
    fprintf(stderr, "\r  t = %.3f / %.3f s (%.0f s elapsed)", t, t_end, w);
    p->shown = 1;
}

static const char run_usage[] = "usage: occusim run SCENARIO [-o DIR] [--set PATH=VALUE]... [--overlay FILE]...\n";

/* The --set and --overlay options in command-line order, gathered into one list. */
static int gather_overrides(int argc, char **argv, occ_override **ov, int *n, const char **scenario_path,
                            const char **out)
{
    *ov = calloc((size_t)argc + 1, sizeof **ov);
    *n = 0;
    if (!*ov) return 0;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) {
            *out = argv[++i];
        } else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
            if (!occ_override_parse(argv[++i], &(*ov)[*n])) {
                fprintf(stderr, "occusim run: --set needs PATH=VALUE, got '%s'\n%s", argv[i], run_usage);
                return 0;
            }
            ++*n;
        } else if (strcmp(argv[i], "--overlay") == 0 && i + 1 < argc) {
            occ_override *more;
            int n_more;
            char err[ERR_LEN];
            if (!occ_overlay_read(argv[++i], &more, &n_more, err, sizeof err)) {
                fprintf(stderr, "occusim: %s\n", err);
                return 0;
            }
            /* room for these and for every --set still to come */
            occ_override *grown = realloc(*ov, ((size_t)*n + (size_t)n_more + (size_t)argc + 1) * sizeof **ov);
            if (!grown) {
                occ_overrides_free(more, n_more);
                return 0;
            }
            *ov = grown;
            memcpy(*ov + *n, more, (size_t)n_more * sizeof *more);
            *n += n_more;
            free(more); /* its strings now belong to *ov */
        } else if (argv[i][0] == '-' || *scenario_path) {
            fprintf(stderr, "occusim run: unexpected argument '%s'\n%s", argv[i], run_usage);
            return 0;
        } else {
            *scenario_path = argv[i];
        }
    }
    if (!*scenario_path) fprintf(stderr, "%s", run_usage);
    return *scenario_path != NULL;
}

int occ_cmd_run(int argc, char **argv)
{
    const char *scenario_path = NULL, *out = NULL;
    occ_override *ov;
    int n_ov;
    if (!gather_overrides(argc, argv, &ov, &n_ov, &scenario_path, &out)) {
        occ_overrides_free(ov, n_ov);
        return 2;
    }
    char err[ERR_LEN], dir[1200];
    occ_scenario *s = occ_scenario_load_with(scenario_path, ov, n_ov, err, sizeof err);
    occ_overrides_free(ov, n_ov);
    if (!s) {
        fprintf(stderr, "occusim: %s\n", err);
        return 2;
    }
    if (!out) {
        snprintf(dir, sizeof dir, "runs/%s", s->name);
        out = dir;
    }
    progress_state ps = {.shown = 0};
    clock_gettime(CLOCK_MONOTONIC, &ps.start);
    occ_run_stats st;
    int status = occ_run_scenario(s, out, isatty(2) ? show_progress : NULL, &ps, &st, err, sizeof err);
    if (ps.shown) fputc('\n', stderr);
    if (status) {
        fprintf(stderr, "occusim: %s\n", err);
    } else {
        double simulated = (double)(st.settle_steps + st.event_steps) * s->sim.step;
        printf("%s: %ld samples x %d channels -> %s/channels.csv\n", s->name, st.rows, st.channels, out);
        printf("simulated %.3f s (%.3f s settling) in %.3f s wall (%.0fx real time; the steps alone %.0fx)\n",
               simulated, (double)st.settle_steps * s->sim.step, st.wall_seconds,
               st.wall_seconds > 0 ? simulated / st.wall_seconds : 0.0,
               st.step_seconds > 0 ? simulated / st.step_seconds : 0.0);
    }
    occ_scenario_free(s);
    return status;
}

/* A scenario is checked down to its bindings: model, names, channels. */
static int check_scenario(const char *path)
{
    char err[ERR_LEN];
    occ_scenario *s = occ_scenario_load(path, err, sizeof err);
    if (!s) {
        fprintf(stderr, "occusim: %s\n", err);
        return 2;
    }
    occ_model *m = occ_scenario_load_model(s, err, sizeof err);
    int status = 2;
    if (!m) {
        fprintf(stderr, "occusim: %s\n", err);
    } else if ((status = occ_run_check(s, m, err, sizeof err)) != 0) {
        fprintf(stderr, "occusim: %s\n", err);
    } else {
        printf("%s: ok (model %s: %d bodies, %d joints; %d inputs; %d channel patterns)\n", path,
               m->name, m->n_bodies, m->n_joints, s->n_inputs, s->n_channels);
    }
    occ_model_free(m);
    occ_scenario_free(s);
    return status;
}

/* What a YAML file is, from its top-level keys: a batch spec has `variants`, a fit spec
 * `parameters`, a frequency-response spec `directions` or `input` next to `scenario`; anything
 * else is read as a scenario. */
typedef enum yaml_kind { YAML_SCENARIO, YAML_BATCH, YAML_FIT, YAML_TF } yaml_kind;

static yaml_kind classify_yaml(const char *path)
{
    char err[ERR_LEN];
    occ_yaml y;
    yaml_kind kind = YAML_SCENARIO;
    if (occ_yaml_open(&y, path, err, sizeof err) && occ_yaml_is_map(occ_yaml_root(&y))) {
        yaml_node_t *root = occ_yaml_root(&y);
        if (occ_yaml_get(&y, root, "variants")) kind = YAML_BATCH;
        else if (occ_yaml_get(&y, root, "parameters")) kind = YAML_FIT;
        else if (occ_yaml_get(&y, root, "scenario") &&
                 (occ_yaml_get(&y, root, "directions") || occ_yaml_get(&y, root, "input")))
            kind = YAML_TF;
    }
    occ_yaml_close(&y);
    return kind;
}

/* A batch, fit or tf spec is checked by its own reader (its scenarios when they are run). */
static int check_spec(const char *path, yaml_kind kind)
{
    char err[ERR_LEN];
    int ok = 0;
    if (kind == YAML_BATCH) {
        occ_batch_spec *b = occ_batch_spec_load(path, err, sizeof err);
        ok = b != NULL;
        occ_batch_spec_free(b);
    } else if (kind == YAML_FIT) {
        fit_spec *f = calloc(1, sizeof *f);
        ok = f && fit_spec_load(path, f, err, sizeof err) == 0;
        if (f) fit_spec_free(f);
        free(f);
    } else {
        tf6_spec *t = calloc(1, sizeof *t);
        ok = t && tf6_spec_load(path, t, err, sizeof err) == 0;
        free(t);
    }
    static const char *const names[] = {"scenario", "batch spec", "fit spec", "frequency-response spec"};
    if (!ok) fprintf(stderr, "occusim: %s\n", err);
    else printf("%s: ok (%s)\n", path, names[kind]);
    return ok ? 0 : 2;
}

int occ_cmd_check(int argc, char **argv)
{
    if (argc != 1) {
        fprintf(stderr, "usage: occusim check FILE (.urdf or .yaml)\n");
        return 2;
    }
    if (ends_with(argv[0], ".yaml") || ends_with(argv[0], ".yml")) {
        yaml_kind kind = classify_yaml(argv[0]);
        return kind == YAML_SCENARIO ? check_scenario(argv[0]) : check_spec(argv[0], kind);
    }
    if (!ends_with(argv[0], ".urdf") && !ends_with(argv[0], ".xml")) {
        fprintf(stderr, "occusim: %s: unknown file type (expected a .urdf model or a .yaml scenario)\n", argv[0]);
        return 2;
    }
    char err[ERR_LEN];
    occ_model *m = occ_model_load(argv[0], err, sizeof err);
    if (!m) {
        fprintf(stderr, "occusim: %s\n", err);
        return 2;
    }
    printf("%s: ok (%d bodies, %d joints, %d degrees of freedom)\n", argv[0], m->n_bodies, m->n_joints, m->n_dof);
    occ_model_free(m);
    return 0;
}

static const char *kind_name(occ_joint_kind_public k)
{
    static const char *const names[] = {"fixed", "revolute", "continuous", "prismatic",
                                        "spherical", "bushing", "floating"};
    return names[k];
}

int occ_cmd_info(int argc, char **argv)
{
    if (argc != 1) {
        fprintf(stderr, "usage: occusim info MODEL.urdf | SCENARIO.yaml\n");
        return 2;
    }
    char err[ERR_LEN];
    /* a scenario shows its model as it runs: seated in its rig when it has one */
    size_t len = strlen(argv[0]);
    int is_scenario = len > 5 && (strcmp(argv[0] + len - 5, ".yaml") == 0 || strcmp(argv[0] + len - 4, ".yml") == 0);
    occ_model *m = NULL;
    if (is_scenario) {
        occ_scenario *s = occ_scenario_load(argv[0], err, sizeof err);
        if (s) m = occ_scenario_load_model(s, err, sizeof err);
        occ_scenario_free(s);
    } else {
        m = occ_model_load(argv[0], err, sizeof err);
    }
    if (!m) {
        fprintf(stderr, "occusim: %s\n", err);
        return 2;
    }
    printf("model %s (%s)\n", m->name, m->file);
    printf("bodies %d, joints %d, degrees of freedom %d, root %s\n", m->n_bodies, m->n_joints, m->n_dof,
           m->bodies[m->root].name);
    printf("\n%-12s %10s  %-28s %s\n", "body", "mass [kg]", "COM in link frame [m]", "parent joint");
    for (int b = 0; b < m->n_bodies; b++) {
        const occ_body *ob = &m->bodies[b];
        printf("%-12s %10.4f  %8.4f %8.4f %8.4f   %s\n", ob->name, ob->mass, ob->com[0], ob->com[1],
               ob->com[2], ob->parent_joint >= 0 ? m->joints[ob->parent_joint].name : "-");
    }
    printf("\n%-12s %-10s %-12s %-12s %3s %s\n", "joint", "kind", "parent", "child", "dof", "passive laws");
    for (int j = 0; j < m->n_joints; j++) {
        const occ_joint *jt = &m->joints[j];
        printf("%-12s %-10s %-12s %-12s %3d %d\n", jt->name, kind_name(jt->kind), m->bodies[jt->parent].name,
               m->bodies[jt->child].name, jt->n_dof, jt->n_laws);
    }
    if (m->n_points) {
        printf("\npoints:");
        for (int p = 0; p < m->n_points; p++) printf(" %s (%s)", m->points[p].name, m->bodies[m->points[p].body].name);
        printf("\n");
    }
    printf("\ntotal mass %.4f kg\n", m->total_mass);
    occ_model_free(m);
    return 0;
}
