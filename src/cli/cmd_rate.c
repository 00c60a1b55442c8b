/* cmd_rate.c - occusim rate: objective rating of a simulated time history against a
 * reference (ISO/TS 18571, CORA, Sprague-Geers, Russell); docs/analysis.md "Ratings". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/commands.h"
#include "occusim/rating.h"
#include "util/csv_table.h"

int occ_cmd_rate(int argc, char **argv); /* declared in cli/commands.h once wired */

enum { ERR_LEN = 2048 };

/* Reference grids must be uniform within this fraction of their mean step. */
#define GRID_TOL 0.01

static const char usage_text[] =
    "usage: occusim rate REF.csv SIM.csv [--metric iso18571|cora|sprague-geers|russell] [--json]\n"
    "                    [--ref-column NAME] [--sim-column NAME]\n"
    "Rates SIM against REF (default metric iso18571). The first column is time in s, or in ms if\n"
    "the units row says so or, without a units row, if its name ends in _ms; the signal is the\n"
    "second column unless chosen by name. SIM is resampled linearly onto REF's time grid over the\n"
    "overlap of the two. Exit status 0, 2 on bad input. Details: docs/analysis.md, Ratings.\n";

typedef struct rate_args {
    const char *ref_path, *sim_path, *ref_col, *sim_col;
    occ_rating_metric metric;
    int json;
} rate_args;

/* One curve read from a CSV file: time in s and the chosen column, in the file's unit. */
typedef struct curve_file {
    occ_csv_table *table;
    int col;
    double *t;        /* converted time */
    const char *unit; /* of the value column, "" if none */
} curve_file;

static void curve_file_free(curve_file *f)
{
    occ_csv_free(f->table);
    free(f->t);
}

static int usage_error(const char *fmt, const char *what)
{
    fputs("occusim rate: ", stderr);
    fprintf(stderr, fmt, what);
    fprintf(stderr, "\n%s", usage_text);
    return 2;
}

static int parse_args(int argc, char **argv, rate_args *a)
{
    memset(a, 0, sizeof *a);
    a->metric = OCC_METRIC_ISO18571;
    for (int i = 0; i < argc; i++) {
        const char *s = argv[i];
        int has_value = i + 1 < argc;
        if (strcmp(s, "--json") == 0) {
            a->json = 1;
        } else if (strcmp(s, "--metric") == 0 || strcmp(s, "--ref-column") == 0 ||
                   strcmp(s, "--sim-column") == 0) {
            if (!has_value)
                return usage_error("%s needs a value", s);
            const char *v = argv[++i];
            if (s[2] == 'r')
                a->ref_col = v;
            else if (s[2] == 's')
                a->sim_col = v;
            else if (occ_rating_metric_parse(v) < 0)
                return usage_error("unknown metric '%s' (iso18571, cora, sprague-geers, russell)", v);
            else
                a->metric = (occ_rating_metric)occ_rating_metric_parse(v);
        } else if (s[0] == '-' && s[1] != 0) {
            return usage_error("unknown option '%s'", s);
        } else if (!a->ref_path) {
            a->ref_path = s;
        } else if (!a->sim_path) {
            a->sim_path = s;
        } else {
            return usage_error("unexpected argument '%s'", s);
        }
    }
    if (!a->sim_path)
        return usage_error("%s", "two files are needed, REF.csv and SIM.csv");
    return 0;
}

/* ------------------------------------------------------------------ units */

/* Known units with their SI factor and the SI unit they convert to. */
static const struct unit_entry {
    const char *name, *si;
    double factor;
} unit_table[] = {
    {"m", "m", 1},
    {"mm", "m", 1e-3},
    {"m/s", "m/s", 1},
    {"mm/s", "m/s", 1e-3},
    {"m/s^2", "m/s^2", 1},
    {"mm/s^2", "m/s^2", 1e-3},
    {"g", "m/s^2", 9.80665},
    {"rad", "rad", 1},
    {"deg", "rad", 3.14159265358979323846 / 180},
    {"rad/s", "rad/s", 1},
    {"deg/s", "rad/s", 3.14159265358979323846 / 180},
    {"rad/s^2", "rad/s^2", 1},
    {"deg/s^2", "rad/s^2", 3.14159265358979323846 / 180},
    {"N", "N", 1},
    {"kN", "N", 1e3},
    {"N*m", "N*m", 1},
    {"Nm", "N*m", 1},
    {"1", "1", 1},
};

static const struct unit_entry *find_unit(const char *name)
{
    for (size_t i = 0; i < sizeof unit_table / sizeof unit_table[0]; i++)
        if (strcmp(name, unit_table[i].name) == 0)
            return &unit_table[i];
    return NULL;
}

/* Factors that bring both value columns to one unit: 1 and 1 when the units are equal or
 * either is absent; the SI factors when both are known units of one quantity; else an error. */
static int unit_factors(const curve_file *ref, const curve_file *sim, double *fr, double *fs)
{
    *fr = *fs = 1;
    if (!ref->unit[0] || !sim->unit[0] || strcmp(ref->unit, sim->unit) == 0)
        return 0;
    const struct unit_entry *a = find_unit(ref->unit), *b = find_unit(sim->unit);
    if (!a || !b || strcmp(a->si, b->si) != 0) {
        fprintf(stderr,
                "occusim: %s:%d: column '%s' in '%s' cannot be compared with column '%s' in '%s' of %s:%d\n",
                ref->table->path, ref->table->header_line, ref->table->names[ref->col], ref->unit,
                sim->table->names[sim->col], sim->unit, sim->table->path, sim->table->header_line);
        return 2;
    }
    *fr = a->factor;
    *fs = b->factor;
    return 0;
}

/* ------------------------------------------------------------------ reading */

/* The time column in s: its unit is that of the units row ("s" or "ms"); without one, ms if
 * the column's name ends in "_ms" (as in data/nbdl1972_15g_frontal_t1), else s. Strictly
 * increasing; with `uniform`, steps within GRID_TOL of the mean. Messages name file and line. */
static int read_time(curve_file *f, int uniform)
{
    const occ_csv_table *t = f->table;
    const char *unit = t->units ? t->units[0] : "";
    size_t len = strlen(t->names[0]);
    if (!t->units && len > 3 && strcmp(t->names[0] + len - 3, "_ms") == 0)
        unit = "ms";
    double scale = 1;
    if (strcmp(unit, "ms") == 0)
        scale = 1e-3;
    else if (unit[0] && strcmp(unit, "s") != 0) {
        fprintf(stderr, "occusim: %s:%d: time column '%s' in '%s' (expected s or ms)\n", t->path,
                t->header_line, t->names[0], unit);
        return 2;
    }
    f->t = malloc((size_t)t->n_rows * sizeof *f->t);
    if (!f->t) {
        fprintf(stderr, "occusim: out of memory\n");
        return 1;
    }
    for (int i = 0; i < t->n_rows; i++) {
        f->t[i] = scale * t->cols[0][i];
        if (i > 0 && !(f->t[i] > f->t[i - 1])) {
            fprintf(stderr, "occusim: %s:%d: time %.9g is not after the previous time %.9g\n", t->path,
                    t->row_line[i], t->cols[0][i], t->cols[0][i - 1]);
            return 2;
        }
    }
    if (t->n_rows < 2) {
        fprintf(stderr, "occusim: %s:%d: one data row (at least 2 needed)\n", t->path, t->row_line[0]);
        return 2;
    }
    double mean = (f->t[t->n_rows - 1] - f->t[0]) / (t->n_rows - 1);
    for (int i = 1; uniform && i < t->n_rows; i++)
        if (fabs(f->t[i] - f->t[i - 1] - mean) > GRID_TOL * mean) {
            fprintf(stderr,
                    "occusim: %s:%d: time step %.9g s differs from the mean step %.9g s by more than %g %% "
                    "(the reference grid must be uniform)\n",
                    t->path, t->row_line[i], f->t[i] - f->t[i - 1], mean, 100 * GRID_TOL);
            return 2;
        }
    return 0;
}

/* Reads `path` and picks the value column: `name`, or the second column. */
static int read_curve(const char *path, const char *name, int uniform, curve_file *f)
{
    char err[ERR_LEN];
    memset(f, 0, sizeof *f);
    f->table = occ_csv_read(path, err, sizeof err);
    if (!f->table) {
        fprintf(stderr, "occusim: %s\n", err);
        return 2;
    }
    const occ_csv_table *t = f->table;
    if (name) {
        f->col = occ_csv_column(t, name);
        if (f->col < 0 || f->col == 0) {
            fprintf(stderr, "occusim: %s:%d: %s '%s'\n", path, t->header_line,
                    f->col == 0 ? "the signal cannot be the time column" : "no column", name);
            return 2;
        }
    } else if (t->n_cols < 2) {
        fprintf(stderr, "occusim: %s:%d: one column (a time column and a signal column are needed)\n", path,
                t->header_line);
        return 2;
    } else {
        f->col = 1;
    }
    f->unit = t->units ? t->units[f->col] : "";
    return read_time(f, uniform);
}

/* ------------------------------------------------------------------ output */

static void print_text(const rate_args *a, const occ_rating *r, const double *t, int count, double dt)
{
    const char *m = occ_rating_metric_name(a->metric);
    switch (a->metric) {
    case OCC_METRIC_ISO18571:
        printf("%s: R %.4f (%s)\n", m, r->iso.R, occ_iso18571_grade_name(r->iso.grade));
        printf("  corridor Z %.4f, phase EP %.4f, magnitude EM %.4f, slope ES %.4f\n", r->iso.Z, r->iso.EP,
               r->iso.EM, r->iso.ES);
        printf("  shift %.6g s (%d samples; > 0: simulation later)\n", r->iso.shift * dt, r->iso.shift);
        break;
    case OCC_METRIC_CORA:
        printf("%s: %.4f\n", m, r->cora.cora);
        printf("  corridor %.4f, cross-correlation %.4f (phase %.4f, shape %.4f, size %.4f)\n",
               r->cora.corridor, r->cora.cross, r->cora.phase, r->cora.shape, r->cora.size);
        printf("  interval %.6g to %.6g s, shift %.6g s\n", t[r->cora.i_start], t[r->cora.i_end],
               r->cora.shift * dt);
        break;
    case OCC_METRIC_SPRAGUE_GEERS:
        printf("%s: C %.4f (M %.4f, P %.4f)\n", m, r->sg.C, r->sg.M, r->sg.P);
        break;
    case OCC_METRIC_RUSSELL:
        printf("%s: RC %.4f (RM %.4f, RP %.4f)\n", m, r->russell.RC, r->russell.RM, r->russell.RP);
        break;
    }
    printf("  %s vs %s: %d samples from %.6g to %.6g s\n", a->ref_path, a->sim_path, count, t[0],
           t[count - 1]);
}

static void print_json(const rate_args *a, const occ_rating *r)
{
    const char *m = occ_rating_metric_name(a->metric);
    switch (a->metric) {
    case OCC_METRIC_ISO18571:
        printf(
            "{\"metric\": \"%s\", \"R\": %.10g, \"Z\": %.10g, \"EP\": %.10g, \"EM\": %.10g, \"ES\": %.10g, "
            "\"grade\": \"%s\"}\n",
            m, r->iso.R, r->iso.Z, r->iso.EP, r->iso.EM, r->iso.ES, occ_iso18571_grade_name(r->iso.grade));
        break;
    case OCC_METRIC_CORA:
        printf("{\"metric\": \"%s\", \"CORA\": %.10g, \"corridor\": %.10g, \"cross_correlation\": %.10g, "
               "\"phase\": %.10g, \"shape\": %.10g, \"size\": %.10g}\n",
               m, r->cora.cora, r->cora.corridor, r->cora.cross, r->cora.phase, r->cora.shape, r->cora.size);
        break;
    case OCC_METRIC_SPRAGUE_GEERS:
        printf("{\"metric\": \"%s\", \"M\": %.10g, \"P\": %.10g, \"C\": %.10g}\n", m, r->sg.M, r->sg.P,
               r->sg.C);
        break;
    case OCC_METRIC_RUSSELL:
        printf("{\"metric\": \"%s\", \"RM\": %.10g, \"RP\": %.10g, \"RC\": %.10g}\n", m, r->russell.RM,
               r->russell.RP, r->russell.RC);
        break;
    }
}

/* ------------------------------------------------------------------ the command */

/* Resamples, converts units and rates; prints the result. */
static int rate_files(const rate_args *a, curve_file *ref, curve_file *sim)
{
    double fr, fs;
    int st = unit_factors(ref, sim, &fr, &fs);
    if (st)
        return st;
    int n_ref = ref->table->n_rows, n_sim = sim->table->n_rows;
    double *yr = malloc((size_t)n_ref * sizeof *yr), *ys = malloc((size_t)n_sim * sizeof *ys);
    double *out = malloc((size_t)n_ref * sizeof *out);
    if (!yr || !ys || !out) {
        free(yr);
        free(ys);
        free(out);
        fprintf(stderr, "occusim: out of memory\n");
        return 1;
    }
    for (int i = 0; i < n_ref; i++)
        yr[i] = fr * ref->table->cols[ref->col][i];
    for (int i = 0; i < n_sim; i++)
        ys[i] = fs * sim->table->cols[sim->col][i];
    occ_time_curve cr = {ref->t, yr, n_ref}, cs = {sim->t, ys, n_sim};
    char err[ERR_LEN];
    int first = 0, count = 0;
    occ_rating r;
    st = occ_rating_resample(&cr, &cs, &first, &count, out, err, sizeof err);
    if (!st && count < 3) {
        snprintf(err, sizeof err, "the curves overlap in %d reference samples (at least 3 needed)", count);
        st = OCC_RATING_EINVAL;
    }
    if (!st)
        st = occ_rate(a->metric, NULL, yr + first, out, count, &r, err, sizeof err);
    if (st) {
        fprintf(stderr, "occusim: %s vs %s: %s\n", a->ref_path, a->sim_path, err);
        st = st == OCC_RATING_ENOMEM ? 1 : 2;
    } else if (a->json) {
        print_json(a, &r);
    } else {
        print_text(a, &r, ref->t + first, count, (ref->t[n_ref - 1] - ref->t[0]) / (n_ref - 1));
    }
    free(yr);
    free(ys);
    free(out);
    return st;
}

int occ_cmd_rate(int argc, char **argv)
{
    if (occ_cli_help(argc, argv, usage_text)) return 0;
    rate_args a;
    int st = parse_args(argc, argv, &a);
    if (st)
        return st;
    curve_file ref, sim;
    st = read_curve(a.ref_path, a.ref_col, 1, &ref);
    memset(&sim, 0, sizeof sim);
    if (!st)
        st = read_curve(a.sim_path, a.sim_col, 0, &sim);
    if (!st)
        st = rate_files(&a, &ref, &sim);
    curve_file_free(&ref);
    curve_file_free(&sim);
    return st;
}
