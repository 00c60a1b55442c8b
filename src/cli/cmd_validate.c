/* cmd_validate.c - occusim validate: runs a validation suite and writes its report;
 * docs/analysis.md, "Validation suites and reports". */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/commands.h"
#include "occusim/validate.h"

int occ_cmd_validate(int argc, char **argv); /* declared in cli/commands.h once wired */

enum { ERR_LEN = 4096, MAX_SET = 64 };

static const char usage_text[] =
    "usage: occusim validate SUITE.yaml [-o DIR] [-j N] [--set NAME=VALUE]... [--strict]\n"
    "Runs every case of the suite in worker processes (-j N at a time, default the number of\n"
    "processors), rates them and writes DIR/report.md, DIR/report.html, DIR/summary.csv and\n"
    "DIR/summary.json (default DIR: reports/<suite name>); each case's run is in DIR/cases/NAME.\n"
    "--set overrides a variable of the suite (e.g. the path of a reference file).\n"
    "Exit status: 0 the report is written and every case was rated (targets may fail: see the\n"
    "report; with --strict a failed target gives 1), 1 a case could not be run or rated or the\n"
    "report could not be written, 2 bad input.\n";

typedef struct validate_args {
    const char *suite, *out;
    int jobs, strict, n_set;
    const char *set[MAX_SET];
} validate_args;

static int usage_error(const char *fmt, const char *what)
{
    fputs("occusim validate: ", stderr);
    fprintf(stderr, fmt, what);
    fprintf(stderr, "\n%s", usage_text);
    return 2;
}

static int parse_jobs(const char *s, int *jobs)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < 1 || v > 256) return 1;
    *jobs = (int)v;
    return 0;
}

static int parse_args(int argc, char **argv, validate_args *a)
{
    memset(a, 0, sizeof *a);
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    a->jobs = cpus > 0 ? (int)(cpus < 64 ? cpus : 64) : 1;
    for (int i = 0; i < argc; i++) {
        const char *s = argv[i];
        int more = i + 1 < argc;
        if (strcmp(s, "-o") == 0 && more) a->out = argv[++i];
        else if (strcmp(s, "-j") == 0 && more) {
            if (parse_jobs(argv[++i], &a->jobs)) return usage_error("-j '%s': a number of processes from 1 to 256", argv[i]);
        } else if (strcmp(s, "--set") == 0 && more) {
            if (a->n_set == MAX_SET) return usage_error("%s", "too many --set");
            a->set[a->n_set++] = argv[++i];
        } else if (strcmp(s, "--strict") == 0) a->strict = 1;
        else if (s[0] == '-') return usage_error("unknown option or missing value '%s'", s);
        else if (a->suite) return usage_error("unexpected argument '%s'", s);
        else a->suite = s;
    }
    if (!a->suite) return usage_error("%s", "a suite file is needed");
    return 0;
}

static void log_line(const char *line, void *user)
{
    (void)user;
    fprintf(stderr, "%s\n", line);
}

int occ_cmd_validate(int argc, char **argv)
{
    if (occ_cli_help(argc, argv, usage_text)) return 0;
    validate_args a;
    int st = parse_args(argc, argv, &a);
    if (st) return st;
    char err[ERR_LEN], dir[1024];
    occ_validate_suite *s = occ_validate_suite_load(a.suite, a.set, a.n_set, err, sizeof err);
    if (!s) {
        fprintf(stderr, "occusim: %s\n", err);
        return 2;
    }
    if (!a.out) {
        snprintf(dir, sizeof dir, "reports/%s", occ_validate_suite_name(s));
        a.out = dir;
    }
    occ_validate_options o = {a.out, a.jobs, log_line, NULL};
    occ_validate_totals t;
    st = occ_validate_run(s, &o, &t, err, sizeof err);
    if (st) {
        fprintf(stderr, "occusim: %s\n", err);
    } else {
        printf("%s: %d cases: %d passed, %d failed, %d rated without criteria, %d with errors -> %s/report.html\n",
               occ_validate_suite_name(s), t.cases, t.passed, t.failed, t.rated, t.errors, a.out);
        printf("comparisons: %d, passed %d, failed %d, errors %d\n", t.comparisons, t.comparisons_passed,
               t.comparisons_failed, t.comparisons_error);
        st = t.errors > 0 || (a.strict && t.failed > 0) ? 1 : 0;
    }
    occ_validate_suite_free(s);
    return st;
}
