/* cmd_tf.c - occusim tf: the transfer function between two channels of a run, as CSV
 * (frequency, gain, phase, coherence); or, given a TF spec (.yaml), the 6-DOF frequency
 * response of a scenario (batch/tf6.h, docs/tf.md). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "batch/tf6.h"
#include "cli/commands.h"
#include "occusim/batch.h"
#include "occusim/scenario.h"
#include "report/rp_run.h"
#include "report/rp_tf.h"
#include "report/rp_util.h"

enum { ERR_LEN = 4096 };

static const char usage_text[] =
    "usage: occusim tf SPEC.yaml [-o DIR] [-j N] [--mpi]\n"
    "6-DOF frequency response (docs/tf.md): one run a direction of the spec, N at a time (default: the\n"
    "number of cores; --mpi: over the ranks of mpirun), then the transmissibility from the input body's\n"
    "pivot to the output targets: DIR/tf.csv, DIR/tf_inputs.csv, DIR/tf_gain.svg, DIR/inputs/, DIR/cases/\n"
    "(default DIR: runs/<spec name>; a rerun reads complete runs back).\n"
    "\n"
    "usage: occusim tf RUN_DIR --in CHANNEL --out CHANNEL [-o FILE.csv]\n"
    "          [--lines FILE.csv [--period S] | --scenario FILE.yaml --input BODY.COMPONENT] [--skip N]\n"
    "          [--welch segment=N|Ts[,overlap=F][,window=hann|rect][,start=Ts]]\n"
    "Transfer function H = OUT / IN from RUN_DIR/channels.csv (or a CSV file of that form).\n"
    "Exact multisine mode at the excited lines when they are known: from a CSV of frequencies (column\n"
    "'frequency' or the first; the period defaults to the lines' fundamental period) or from the\n"
    "scenario input that drove the run (e.g. --input T1.x); the first N periods (default 1) are\n"
    "skipped as start-up. Otherwise Welch H1 (segment in samples, or seconds with 's'; default eight\n"
    "segments at 50 % overlap, Hann window; start: seconds discarded first). Output: frequency [Hz], gain [OUT unit / IN unit],\n"
    "phase [rad, wrapped; negative when OUT lags], coherence [1]; to stdout without -o.\n"
    "Exit status 0, 1 a run failed (spec mode), 2 on bad input.\n";

typedef struct tf_args {
    const char *run, *in, *out, *file, *lines, *scenario, *input, *welch;
    double period;
    int skip;
} tf_args;

static int usage_error(const char *fmt, const char *what)
{
    fputs("occusim tf: ", stderr);
    fprintf(stderr, fmt, what);
    fprintf(stderr, "\n%s", usage_text);
    return 2;
}

static const char **option_slot(tf_args *a, const char *s)
{
    static const char *const names[] = {"--in", "--out", "-o", "--lines", "--scenario", "--input", "--welch"};
    const char **slots[] = {&a->in, &a->out, &a->file, &a->lines, &a->scenario, &a->input, &a->welch};
    for (int k = 0; k < 7; k++)
        if (strcmp(s, names[k]) == 0) return slots[k];
    return NULL;
}

static int parse_args(int argc, char **argv, tf_args *a)
{
    memset(a, 0, sizeof *a);
    a->skip = 1;
    for (int i = 0; i < argc; i++) {
        const char *s = argv[i], **slot = option_slot(a, s);
        char *end;
        if (slot && i + 1 < argc) *slot = argv[++i];
        else if (strcmp(s, "--period") == 0 && i + 1 < argc) {
            a->period = strtod(argv[++i], &end);
            if (*end || !(a->period > 0)) return usage_error("--period '%s': a positive number of seconds", argv[i]);
        } else if (strcmp(s, "--skip") == 0 && i + 1 < argc) {
            long k = strtol(argv[++i], &end, 10);
            if (*end || k < 0 || k > 1000) return usage_error("--skip '%s': a number of periods from 0 to 1000", argv[i]);
            a->skip = (int)k;
        } else if (s[0] == '-') return usage_error("unknown option or missing value '%s'", s);
        else if (a->run) return usage_error("unexpected argument '%s'", s);
        else a->run = s;
    }
    if (!a->run || !a->in || !a->out) return usage_error("%s", "RUN_DIR, --in and --out are needed");
    if (!!a->scenario != !!a->input) return usage_error("%s", "--scenario and --input go together");
    if ((a->lines || a->scenario) && a->welch) return usage_error("%s", "give lines (--lines or --scenario) or --welch, not both");
    if (a->lines && a->scenario) return usage_error("%s", "give --lines or --scenario, not both");
    if (a->period > 0 && !a->lines && !a->scenario) return usage_error("%s", "--period needs --lines or --scenario");
    return 0;
}

/* segment=N (samples) or segment=Ts (seconds), overlap=F, window=hann|rect, start=Ts. */
static int parse_welch(const char *spec, double dt, occ_welch_def *w, double *start)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%s", spec);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        char *eq = strchr(tok, '='), *end;
        if (!eq) return usage_error("--welch: '%s' is not KEY=VALUE", tok);
        *eq = 0;
        const char *v = eq + 1;
        if (strcmp(tok, "segment") == 0) {
            double x = strtod(v, &end);
            if (end == v || x <= 0 || (*end && strcmp(end, "s") != 0)) return usage_error("--welch segment '%s': samples, or seconds with s", v);
            w->segment = *end ? (int)lround(x / dt) : (int)x;
            if (w->segment < 2 || (!*end && x != floor(x))) return usage_error("--welch segment '%s': at least 2 whole samples", v);
        } else if (strcmp(tok, "overlap") == 0) {
            w->overlap = strtod(v, &end);
            if (*end || !(w->overlap >= 0 && w->overlap < 1)) return usage_error("--welch overlap '%s': in [0, 1)", v);
        } else if (strcmp(tok, "start") == 0) {
            *start = strtod(v, &end);
            if (end == v || (*end && strcmp(end, "s") != 0) || !(*start >= 0)) return usage_error("--welch start '%s': seconds >= 0", v);
        } else if (strcmp(tok, "window") == 0) {
            if (strcmp(v, "hann") == 0) w->window = OCC_WINDOW_HANN;
            else if (strcmp(v, "rect") == 0) w->window = OCC_WINDOW_RECT;
            else return usage_error("--welch window '%s': hann or rect", v);
        } else {
            return usage_error("--welch: unknown key '%s' (segment, overlap, window, start)", tok);
        }
    }
    return 0;
}

/* The lines from --lines or from the scenario's input BODY.COMPONENT (malloc'd). */
static int load_lines(const tf_args *a, double **f, int *n, char *err, size_t errlen)
{
    if (a->lines) return rp_lines_read(a->lines, f, n, err, errlen);
    const char *dot = strrchr(a->input, '.');
    if (!dot || dot == a->input) return snprintf(err, errlen, "--input '%s': BODY.COMPONENT, e.g. T1.x", a->input), 2;
    char body[128];
    snprintf(body, sizeof body, "%.*s", (int)(dot - a->input), a->input);
    occ_scenario *s = occ_scenario_load(a->scenario, err, errlen);
    if (!s) return 2;
    const double *lines = rp_scenario_lines(s, body, dot + 1, n, err, errlen);
    *f = lines ? malloc((size_t)*n * sizeof **f) : NULL;
    if (*f) memcpy(*f, lines, (size_t)*n * sizeof **f);
    occ_scenario_free(s);
    return lines ? (*f ? 0 : 1) : 2;
}

static void gain_unit(const char *out, const char *in, char *u, size_t n)
{
    if (strcmp(out, in) == 0) snprintf(u, n, "1");
    else snprintf(u, n, "%s/%s", out[0] ? out : "1", in[0] ? in : "1");
}

static int write_result(const tf_args *a, const rp_run *run, int ci, int co, const occ_frf *h, char *err, size_t errlen)
{
    rp_buf b = {0};
    char u[80];
    gain_unit(rp_run_unit(run, co), rp_run_unit(run, ci), u, sizeof u);
    rp_buf_printf(&b, "frequency,gain,phase,coherence\nHz,%s,rad,1\n", u);
    /* 0 Hz carries no information once the segment means are removed */
    for (int k = 0; k < h->n; k++)
        if (h->f[k] > 0)
            rp_buf_printf(&b, "%.10g,%.10g,%.10g,%.10g\n", h->f[k], h->gain[k], h->phase[k], h->coherence[k]);
    int st = 0;
    if (b.failed) st = 1, snprintf(err, errlen, "out of memory");
    else if (a->file) st = rp_write_atomic(a->file, b.s, b.len, err, errlen);
    else fwrite(b.s, 1, b.len, stdout);
    rp_buf_free(&b);
    return st;
}

/* A TF spec: an existing regular file named *.yaml or *.yml. */
static int is_spec(const char *path)
{
    size_t n = strlen(path);
    struct stat st;
    int yaml = (n > 5 && strcmp(path + n - 5, ".yaml") == 0) || (n > 4 && strcmp(path + n - 4, ".yml") == 0);
    return yaml && stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static int tf_spec_main(int argc, char **argv)
{
    occ_spec_args a;
    if (occ_spec_args_parse(argc, argv, "tf", usage_text, &a)) return 2;
    char err[ERR_LEN], dir[4096];
    int rank = 0, size = 1;
    if (a.mpi && occ_batch_mpi_init(&argc, &argv, &rank, &size, err, sizeof err)) {
        fprintf(stderr, "occusim: %s\n", err);
        return 1;
    }
    /* ranks other than 0 run the cases rank 0 hands out */
    if (a.mpi && rank > 0) {
        int st = occ_batch_mpi_serve(err, sizeof err);
        if (st) fprintf(stderr, "occusim: rank %d: %s\n", rank, err);
        occ_batch_mpi_finish();
        return st ? 1 : 0;
    }
    tf6_spec spec;
    int st = tf6_spec_load(a.spec, &spec, err, sizeof err);
    if (st) fprintf(stderr, "occusim: %s\n", err);
    snprintf(dir, sizeof dir, "%s", a.out ? a.out : "");
    if (!a.out) snprintf(dir, sizeof dir, "runs/%s", spec.name);
    tf6_options opt = {dir, a.jobs > 0 ? a.jobs : a.mpi ? 1 : occ_batch_default_jobs(), a.mpi};
    tf6_result res;
    if (!st && (st = tf6_run(&spec, &opt, &res, err, sizeof err))) fprintf(stderr, "occusim: %s: %s\n", a.spec, err);
    if (a.mpi) occ_batch_mpi_finish();
    if (st) return st;
    for (int j = 0; j < spec.n_dirs; j++)
        printf("tf: direction %s: crest factor %.3f, %s\n", tf6_dir_names[spec.dirs[j]], res.crest[j],
               res.read_back[j] ? "run read back from an earlier call" : "run");
    printf("tf: %d directions x %d outputs at %d lines: %s/tf.csv, %s/tf_gain.svg\n", res.h.n_in, res.h.n_out,
           res.h.n_freq, dir, dir);
    tf6_result_free(&res);
    return 0;
}

int occ_cmd_tf(int argc, char **argv)
{
    if (occ_cli_help(argc, argv, usage_text)) return 0;
    for (int i = 0; i < argc; i++)
        if (argv[i][0] != '-' && (i == 0 || argv[i - 1][0] != '-' || strcmp(argv[i - 1], "--") == 0) && is_spec(argv[i]))
            return tf_spec_main(argc, argv);
    tf_args a;
    int st = parse_args(argc, argv, &a);
    if (st) return st;
    char err[ERR_LEN];
    rp_run run;
    if ((st = rp_run_open(a.run, &run, err, sizeof err))) {
        fprintf(stderr, "occusim: %s\n", err);
        return st;
    }
    int ci = rp_run_column(&run, a.in, err, sizeof err), co = ci < 0 ? -1 : rp_run_column(&run, a.out, err, sizeof err);
    rp_tf_def d = rp_tf_def_default();
    d.skip_periods = a.skip;
    d.period = a.period;
    double *lines = NULL;
    if (ci < 0 || co < 0) st = 2;
    else if (a.welch) st = parse_welch(a.welch, run.dt, &d.welch, &d.start), err[0] = 0;
    else if (a.lines || a.scenario) st = load_lines(&a, &lines, &d.n_lines, err, sizeof err), d.method = RP_TF_MULTISINE;
    d.lines = lines;
    occ_frf h;
    memset(&h, 0, sizeof h);
    if (!st) st = rp_tf_compute(run.table->cols[ci], run.table->cols[co], run.n, run.dt, &d, &h, err, sizeof err);
    if (!st) st = write_result(&a, &run, ci, co, &h, err, sizeof err);
    if (st && err[0]) fprintf(stderr, "occusim: %s: %s\n", run.path, err);
    occ_frf_free(&h);
    free(lines);
    rp_run_close(&run);
    return st;
}
