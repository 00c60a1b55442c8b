/* cmd_falling_head.c - occusim falling-head: the metrics of a "falling heads" run (SCIENCE.md
 * 6.6) from its channels with occ_falling_head_analyse (occusim/falling_head.h), plus the
 * first stop (the first reversal of the head's angular velocity); docs/results.md, Falling
 * heads, defines the columns. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/commands.h"
#include "occusim/falling_head.h"
#include "report/rp_run.h"
#include "report/rp_util.h"

enum { ERR_LEN = 16384, MSG_LEN = 4096 }; /* err holds a path (rp_run, 4096) and a message */

#define PI 3.14159265358979323846
#define G_STANDARD 9.81 /* the scenarios' postures (src/scenario/scenario.c) */

static const char usage_text[] =
    "usage: occusim falling-head RUN_DIR --posture supine|prone|sitting [--release S] [--window S]\n"
    "                            [--mass KG] [--inertia KG_M2] [--com-offset X,Y] [--json]\n"
    "                            [--com-x NAME] [--com-y NAME] [--phi NAME] [--joint-x NAME]\n"
    "                            [--joint-y NAME] [--angvel NAME]\n"
    "Falling-heads metrics (docs/results.md, Falling heads) from RUN_DIR/channels.csv (or a CSV file\n"
    "of that form): peak linear and rotational acceleration, maximum fall and rotation, the first\n"
    "stop, the effective stiffness S (with R^2) and S_delta; times in ms after the release.\n"
    "Gravity in the sagittal plane: supine (-9.81, 0), prone (+9.81, 0), sitting (0, -9.81) m/s^2\n"
    "(a run folder does not record it: --posture is required). Defaults: release 0.001 s, window\n"
    "0.150 s, neck_m50's head (4.3 kg, I_zz 0.022605 kg m^2 about the COM, COM offset 0.0173,0.063 m\n"
    "from the C0-C1 joint in the head frame). Channels: head_cg.pos.x/y (COM), head.rot.z (angle),\n"
    "head.pos.x/y (the joint; without them, or with --com-offset given, the joint is placed from the\n"
    "COM offset) and head.angvel.z (the first stop; without it, none is reported).\n"
    "Exit status 0, 2 on bad input.\n";

/* The channels read, with the quantity each must have (base unit and time derivative). */
typedef enum fh_col { COL_X, COL_Y, COL_PHI, COL_JX, COL_JY, COL_W, N_COLS } fh_col;

static const struct fh_col_info {
    const char *option, *fallback, *base;
    int order;
} col_info[N_COLS] = {
    {"--com-x", "head_cg.pos.x", "m", 0},   {"--com-y", "head_cg.pos.y", "m", 0},
    {"--phi", "head.rot.z", "rad", 0},      {"--joint-x", "head.pos.x", "m", 0},
    {"--joint-y", "head.pos.y", "m", 0},    {"--angvel", "head.angvel.z", "rad", 1},
};

static const struct fh_posture {
    const char *name;
    double g[2];
} postures[] = {{"supine", {-G_STANDARD, 0}}, {"prone", {G_STANDARD, 0}}, {"sitting", {0, -G_STANDARD}}};

typedef struct fh_args {
    const char *run;
    const char *col[N_COLS];
    int col_given[N_COLS];
    const struct fh_posture *posture;
    int offset_given, json;
    occ_falling_head_def def;
} fh_args;

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("occusim falling-head: ", stderr);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n%s", usage_text);
    return 2;
}

/* The whole of s as one finite number. */
static int parse_number(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && *end == 0 && isfinite(*v);
}

/* "X,Y": two finite numbers. */
static int parse_pair(const char *s, double v[2])
{
    char *end;
    v[0] = strtod(s, &end);
    if (end == s || *end != ',') return 0;
    const char *second = end + 1;
    v[1] = strtod(second, &end);
    return end != second && *end == 0 && isfinite(v[0]) && isfinite(v[1]);
}

static int parse_args(int argc, char **argv, fh_args *a)
{
    memset(a, 0, sizeof *a);
    a->def = occ_falling_head_def_default();
    a->def.t_release = 0.001; /* the trapdoor scenarios release at 1 ms (docs/results.md) */
    for (int c = 0; c < N_COLS; c++) a->col[c] = col_info[c].fallback;
    for (int i = 0; i < argc; i++) {
        const char *s = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int col = -1;
        for (int c = 0; c < N_COLS; c++)
            if (strcmp(s, col_info[c].option) == 0) col = c;
        double *number = strcmp(s, "--release") == 0   ? &a->def.t_release
                         : strcmp(s, "--window") == 0  ? &a->def.stiffness_window
                         : strcmp(s, "--mass") == 0    ? &a->def.mass
                         : strcmp(s, "--inertia") == 0 ? &a->def.inertia
                                                       : NULL;
        if (strcmp(s, "--json") == 0) {
            a->json = 1;
            continue;
        }
        if (s[0] != '-') {
            if (a->run) return usage_error("unexpected argument '%s'", s);
            a->run = s;
            continue;
        }
        if (col < 0 && !number && strcmp(s, "--posture") != 0 && strcmp(s, "--com-offset") != 0)
            return usage_error("unknown option '%s'", s);
        if (!v) return usage_error("%s needs a value", s);
        i++;
        if (col >= 0) {
            a->col[col] = v;
            a->col_given[col] = 1;
        } else if (number) {
            if (!parse_number(v, number)) return usage_error("%s needs a number, got '%s'", s, v);
        } else if (strcmp(s, "--com-offset") == 0) {
            if (!parse_pair(v, a->def.com_offset)) return usage_error("--com-offset needs X,Y in m, got '%s'", v);
            a->offset_given = 1;
        } else {
            a->posture = NULL;
            for (size_t k = 0; k < sizeof postures / sizeof postures[0]; k++)
                if (strcmp(v, postures[k].name) == 0) a->posture = &postures[k];
            if (!a->posture) return usage_error("unknown posture '%s' (supine, prone or sitting)", v);
        }
    }
    if (!a->run) return usage_error("a run folder is needed");
    if (!a->posture)
        return usage_error("--posture supine|prone|sitting is needed (a run folder does not record its gravity)");
    if (a->offset_given && (a->col_given[COL_JX] || a->col_given[COL_JY]))
        return usage_error("--com-offset and --joint-x/--joint-y are two ways to place the joint: give one");
    a->def.gravity[0] = a->posture->g[0];
    a->def.gravity[1] = a->posture->g[1];
    return 0;
}

/* ------------------------------------------------------------------ reading */

/* Column `c` in SI units (a malloc'd copy) after checking its unit: NULL and a message naming
 * the file, line and channel on a missing channel or a unit of another quantity. */
static double *read_column(const rp_run *r, const fh_args *a, int c, int *status, char *err, size_t errlen)
{
    const struct fh_col_info *info = &col_info[c];
    int col = rp_run_column(r, a->col[c], err, errlen);
    if (col < 0) {
        *status = 2;
        return NULL;
    }
    const char *unit = rp_run_unit(r, col);
    rp_unit u = {"", info->base, info->order, 1};
    if (unit[0] && (rp_unit_find(unit, &u) != 0 || strcmp(u.base, info->base) != 0 || u.order != info->order)) {
        snprintf(err, errlen, "%s:%d: channel '%s' is in '%s' (expected %s)", r->path, r->table->header_line,
                 a->col[c], unit, rp_unit_si_name(info->base, info->order));
        *status = 2;
        return NULL;
    }
    double *x = malloc((size_t)r->n * sizeof *x);
    if (!x) {
        snprintf(err, errlen, "out of memory");
        *status = 1;
        return NULL;
    }
    for (int i = 0; i < r->n; i++) x[i] = u.factor * r->table->cols[col][i];
    return x;
}

/* Whether column c takes part: the required ones always; the joint when both channels are
 * named or present (and --com-offset is not given); the angular velocity when named or present. */
static int column_wanted(const rp_run *r, const fh_args *a, int c)
{
    if (c <= COL_PHI) return 1;
    if (a->col_given[c]) return 1;
    if (c == COL_W) return occ_csv_column(r->table, a->col[c]) >= 1;
    if (a->offset_given) return 0;
    if (a->col_given[COL_JX] || a->col_given[COL_JY]) return 1;
    return occ_csv_column(r->table, a->col[COL_JX]) >= 1 && occ_csv_column(r->table, a->col[COL_JY]) >= 1;
}

/* ------------------------------------------------------------------ the first stop */

/* x at time tq by linear interpolation (tq inside the record). */
static double value_at(const double *t, const double *x, int n, double tq)
{
    int i = 0;
    while (i < n - 2 && t[i + 1] <= tq) i++;
    double f = (tq - t[i]) / (t[i + 1] - t[i]);
    return x[i] + (f < 0 ? 0 : f > 1 ? 1 : f) * (x[i + 1] - x[i]);
}

/* The first sample from the release on whose angular velocity has the sign opposite to that of
 * the last non-zero one before it (the first reversal of the rotation), or -1. */
static int first_reversal(const double *t, const double *w, int n, double t_release, double tol)
{
    int sign = 0;
    for (int i = 0; i < n; i++) {
        if (t[i] < t_release - tol || w[i] == 0) continue;
        int s = w[i] > 0 ? 1 : -1;
        if (sign && s != sign) return i;
        sign = s;
    }
    return -1;
}

/* ------------------------------------------------------------------ output */

typedef struct fh_report {
    occ_falling_head_result r;
    double phi_release, t_record_end; /* rad; s after the release */
    int has_angvel, i_stop;
    double stop, t_stop; /* rad from the release angle; s after the release */
    int joint_from_channels;
} fh_report;

static const char *at_end(const fh_report *p, double t)
{
    return fabs(t - p->t_record_end) < 1e-9 ? " (record end)" : "";
}

static void print_text(const char *path, const fh_args *a, const fh_report *p)
{
    const occ_falling_head_def *d = &a->def;
    const occ_falling_head_result *r = &p->r;
    printf("%s: falling head, %s gravity (%g, %g) m/s^2, release at %g ms, record to %.4g ms after it\n", path,
           a->posture->name, d->gravity[0], d->gravity[1], 1e3 * d->t_release, 1e3 * p->t_record_end);
    printf("head %g kg, I %g kg m^2; joint: ", d->mass, d->inertia);
    if (p->joint_from_channels) printf("%s, %s\n", a->col[COL_JX], a->col[COL_JY]);
    else printf("COM - R(%s) (%g, %g) m\n", a->col[COL_PHI], d->com_offset[0], d->com_offset[1]);
    printf("%s at release %+.2f deg; rotations below are from it\n\n", a->col[COL_PHI], p->phi_release * 180 / PI);
    printf("%-38s %10s  %s\n", "quantity", "value", "t after release [ms]");
    printf("%-38s %10.2f  %.4g%s\n", "peak linear acceleration [m/s^2]", r->peak_lin_acc, 1e3 * r->t_peak_lin_acc,
           at_end(p, r->t_peak_lin_acc));
    printf("%-38s %10.1f  %.4g%s\n", "peak rotational acceleration [rad/s^2]", r->peak_rot_acc,
           1e3 * r->t_peak_rot_acc, at_end(p, r->t_peak_rot_acc));
    printf("%-38s %10.2f  %.4g%s\n", "maximum fall [mm]", 1e3 * r->max_fall, 1e3 * r->t_max_fall,
           at_end(p, r->t_max_fall));
    printf("%-38s %+10.2f  %.4g%s\n", "maximum rotation [deg]", r->max_dphi * 180 / PI, 1e3 * r->t_max_dphi,
           at_end(p, r->t_max_dphi));
    if (!p->has_angvel) printf("%-38s %10s  (no channel %s)\n", "first stop [deg]", "n/a", a->col[COL_W]);
    else if (p->i_stop < 0) printf("%-38s %10s  (%s does not reverse)\n", "first stop [deg]", "none", a->col[COL_W]);
    else printf("%-38s %+10.2f  %.4g\n", "first stop [deg]", p->stop * 180 / PI, 1e3 * p->t_stop);
    printf("%-38s %10.2f  R^2 %.3f, %d samples over 0-%.4g ms\n", "stiffness S [N m/rad]", r->S, r->S_r2, r->n_fit,
           1e3 * d->stiffness_window);
    printf("%-38s %10.2f\n", "S_delta [N m/rad]", r->S_delta);
}

static void json_number(rp_buf *b, const char *key, double v)
{
    rp_buf_printf(b, ", \"%s\": ", key);
    rp_buf_json_number(b, v);
}

static void print_json(const char *path, const fh_args *a, const fh_report *p)
{
    const occ_falling_head_def *d = &a->def;
    const occ_falling_head_result *r = &p->r;
    rp_buf b = {0};
    rp_buf_add(&b, "{\"run\": \"");
    rp_buf_json(&b, path);
    rp_buf_printf(&b, "\", \"posture\": \"%s\", \"gravity\": [%.10g, %.10g]", a->posture->name, d->gravity[0],
                  d->gravity[1]);
    json_number(&b, "release_s", d->t_release);
    json_number(&b, "window_s", d->stiffness_window);
    json_number(&b, "mass_kg", d->mass);
    json_number(&b, "inertia_kg_m2", d->inertia);
    if (p->joint_from_channels) {
        rp_buf_add(&b, ", \"joint\": {\"x\": \"");
        rp_buf_json(&b, a->col[COL_JX]);
        rp_buf_add(&b, "\", \"y\": \"");
        rp_buf_json(&b, a->col[COL_JY]);
        rp_buf_add(&b, "\"}");
    } else {
        rp_buf_printf(&b, ", \"joint\": {\"com_offset_m\": [%.10g, %.10g]}", d->com_offset[0], d->com_offset[1]);
    }
    json_number(&b, "release_angle_deg", p->phi_release * 180 / PI);
    json_number(&b, "record_end_ms", 1e3 * p->t_record_end);
    json_number(&b, "peak_lin_acc", r->peak_lin_acc);
    json_number(&b, "t_peak_lin_acc_ms", 1e3 * r->t_peak_lin_acc);
    json_number(&b, "peak_rot_acc", r->peak_rot_acc);
    json_number(&b, "t_peak_rot_acc_ms", 1e3 * r->t_peak_rot_acc);
    json_number(&b, "max_fall_mm", 1e3 * r->max_fall);
    json_number(&b, "t_max_fall_ms", 1e3 * r->t_max_fall);
    json_number(&b, "max_rotation_deg", r->max_dphi * 180 / PI);
    json_number(&b, "t_max_rotation_ms", 1e3 * r->t_max_dphi);
    int stop = p->has_angvel && p->i_stop >= 0;
    json_number(&b, "first_stop_deg", stop ? p->stop * 180 / PI : NAN);
    json_number(&b, "t_first_stop_ms", stop ? 1e3 * p->t_stop : NAN);
    json_number(&b, "S", r->S);
    json_number(&b, "S_r2", r->S_r2);
    json_number(&b, "S_delta", r->S_delta);
    rp_buf_printf(&b, ", \"n_fit\": %d}\n", r->n_fit);
    if (b.failed) fprintf(stderr, "occusim: out of memory\n");
    else fputs(b.s, stdout);
    rp_buf_free(&b);
}

/* ------------------------------------------------------------------ the command */

static int analyse(const rp_run *run, const fh_args *a, double *const *x, fh_report *p, char *err, size_t errlen)
{
    memset(p, 0, sizeof *p);
    occ_falling_head_input in = {run->t, x[COL_X], x[COL_Y], x[COL_PHI], NULL, NULL, NULL,
                                 x[COL_JX], x[COL_JY], run->n};
    char msg[MSG_LEN];
    if (occ_falling_head_analyse(&in, &a->def, NULL, NULL, NULL, &p->r, msg, sizeof msg)) {
        snprintf(err, errlen, "%s: %s", run->path, msg);
        return 2;
    }
    p->joint_from_channels = x[COL_JX] != NULL;
    p->t_record_end = run->t[run->n - 1] - a->def.t_release;
    double phi0 = value_at(run->t, x[COL_PHI], run->n, a->def.t_release);
    p->phi_release = phi0;
    p->has_angvel = x[COL_W] != NULL;
    p->i_stop = p->has_angvel ? first_reversal(run->t, x[COL_W], run->n, a->def.t_release, 1e-9 * run->dt) : -1;
    if (p->i_stop >= 0) {
        p->stop = x[COL_PHI][p->i_stop] - phi0;
        p->t_stop = run->t[p->i_stop] - a->def.t_release;
    }
    return 0;
}

int occ_cmd_falling_head(int argc, char **argv)
{
    if (occ_cli_help(argc, argv, usage_text)) return 0;
    fh_args a;
    int st = parse_args(argc, argv, &a);
    if (st) return st;
    char err[ERR_LEN];
    rp_run run;
    st = rp_run_open(a.run, &run, err, sizeof err);
    double *x[N_COLS] = {0};
    for (int c = 0; c < N_COLS && !st; c++)
        if (column_wanted(&run, &a, c)) x[c] = read_column(&run, &a, c, &st, err, sizeof err);
    fh_report p;
    if (!st) st = analyse(&run, &a, x, &p, err, sizeof err);
    if (st) fprintf(stderr, "occusim: %s\n", err);
    else if (a.json) print_json(run.path, &a, &p);
    else print_text(run.path, &a, &p);
    for (int c = 0; c < N_COLS; c++) free(x[c]);
    rp_run_close(&run);
    return st;
}
