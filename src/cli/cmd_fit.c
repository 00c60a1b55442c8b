/* cmd_fit.c - occusim fit: parameter identification over validation cases (batch/fit.h,
 * docs/fit.md). */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch/fit.h"
#include "cli/commands.h"
#include "occusim/batch.h"

static const char usage_text[] =
    "usage: occusim fit SPEC.yaml [-o DIR] [-j N] [--mpi]\n"
    "Identifies the spec's parameters (scenario values by path, within bounds) by minimising the\n"
    "weighted sum of its cases' terms (validation-suite cases: rms, rating or tf_gain) with NLopt,\n"
    "from the spec's starts: one NLopt run a start, N starts at a time in worker processes (default:\n"
    "the number of cores); with --mpi (under mpirun) the starts are dealt to the ranks.\n"
    "Writes DIR/evaluations.csv, DIR/starts.csv, DIR/best_overlay.yaml (for occusim run SCENARIO\n"
    "--overlay) and DIR/work/ (default DIR: fits/<spec name>). docs/fit.md gives the schema.\n"
    "Exit status 0, 1 no evaluation succeeded or an output failed, 2 bad input.\n";

static int usage_error(const char *cmd, const char *usage, const char *fmt, const char *what)
{
    fprintf(stderr, "occusim %s: ", cmd);
    fprintf(stderr, fmt, what);
    fprintf(stderr, "\n%s", usage);
    return 2;
}

int occ_spec_args_parse(int argc, char **argv, const char *cmd, const char *usage, occ_spec_args *a)
{
    memset(a, 0, sizeof *a);
    for (int i = 0; i < argc; i++) {
        char *end;
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) a->out = argv[++i];
        else if (strcmp(argv[i], "--mpi") == 0) a->mpi = 1;
        else if (strcmp(argv[i], "-j") == 0 && i + 1 < argc) {
            long j = strtol(argv[++i], &end, 10);
            if (*end || j < 1 || j > 1024) return usage_error(cmd, usage, "-j '%s': a number of workers from 1 to 1024", argv[i]);
            a->jobs = (int)j;
        } else if (argv[i][0] == '-') return usage_error(cmd, usage, "unknown option or missing value '%s'", argv[i]);
        else if (a->spec) return usage_error(cmd, usage, "unexpected argument '%s'", argv[i]);
        else a->spec = argv[i];
    }
    return a->spec ? 0 : usage_error(cmd, usage, "%s", "SPEC is needed");
}

static void on_start(int start, const char *result, int evaluations, double best, const char *msg, void *user)
{
    printf("fit: start %d: %s, %d evaluations, best objective %.6g\n", start, result, evaluations, best);
    if (strcmp(result, "failed") == 0) printf("fit: start %d: %s\n", start, msg);
}

static void report(const fit_spec *s, const fit_result *r, const char *dir)
{
    printf("fit: best objective %.10g (start %d, evaluation %d of %ld; %d starts failed)\n", r->objective, r->best_start,
           r->best_eval, r->evaluations, r->failed_starts);
    for (int i = 0; i < s->n_params; i++) printf("  %s = %.10g\n", s->params[i].name, r->best[i]);
    printf("fit: %s/best_overlay.yaml, %s/evaluations.csv\n", dir, dir);
}

int occ_cmd_fit(int argc, char **argv)
{
    if (occ_cli_help(argc, argv, usage_text)) return 0;
    occ_spec_args a;
    if (occ_spec_args_parse(argc, argv, "fit", usage_text, &a)) return 2;
    if (a.mpi && MPI_Init(&argc, &argv) != MPI_SUCCESS) return fputs("occusim: MPI_Init failed\n", stderr), 1;
    char err[4096], dir[4096];
    fit_spec *s = calloc(1, sizeof *s);
    int st = s ? fit_spec_load(a.spec, s, err, sizeof err) : (snprintf(err, sizeof err, "out of memory"), 1);
    if (st) fprintf(stderr, "occusim: %s\n", err);
    else {
        snprintf(dir, sizeof dir, "%s", a.out ? a.out : "");
        if (!a.out) snprintf(dir, sizeof dir, "fits/%s", s->name);
        fit_options o = {dir, a.jobs > 0 ? a.jobs : a.mpi ? 1 : occ_batch_default_jobs(), a.mpi, on_start, NULL};
        fit_result r;
        st = fit_run(s, &o, &r, err, sizeof err);
        if (st) fprintf(stderr, "occusim: %s: %s\n", a.spec, err);
        else if (r.rank == 0) report(s, &r, dir);
    }
    if (s) fit_spec_free(s);
    free(s);
    if (a.mpi) MPI_Finalize();
    return st;
}
