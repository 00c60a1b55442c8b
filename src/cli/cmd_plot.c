/* cmd_plot.c - occusim plot: draws channels of a run against time with PLplot (PNG or SVG). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/commands.h"
#include "report/rp_plot.h"
#include "report/rp_run.h"
#include "report/rp_util.h"

int occ_cmd_plot(int argc, char **argv); /* declared in cli/commands.h once wired */

enum { ERR_LEN = 4096, MAX_CHANNELS = 48, MAX_PANELS = 6 };

static const char usage_text[] =
    "usage: occusim plot RUN_DIR CHANNEL... [-o FILE.png|FILE.svg] [--title TEXT] [--size WIDTHxHEIGHT]\n"
    "Draws the channels (names or shell patterns, e.g. 'head.pos.*') of RUN_DIR/channels.csv (or of\n"
    "a CSV file given instead of the folder) against time: one panel per unit, labelled with the\n"
    "units row. Default output RUN_DIR/plot.png; 900x500 pixels (PNG) or points (SVG).\n"
    "Exit status 0, 1 if the plot could not be drawn, 2 on bad input.\n";

typedef struct plot_args {
    const char *run, *out, *title;
    const char *channels[MAX_CHANNELS];
    int n_channels, width, height;
} plot_args;

static int usage_error(const char *fmt, const char *what)
{
    fputs("occusim plot: ", stderr);
    fprintf(stderr, fmt, what);
    fprintf(stderr, "\n%s", usage_text);
    return 2;
}

static int parse_size(const char *s, int *w, int *h)
{
    char x;
    if (sscanf(s, "%d%c%d", w, &x, h) != 3 || x != 'x' || *w < 100 || *h < 100 || *w > 8000 || *h > 8000) return 1;
    return 0;
}

static int parse_args(int argc, char **argv, plot_args *a)
{
    memset(a, 0, sizeof *a);
    a->width = 900;
    a->height = 500;
    for (int i = 0; i < argc; i++) {
        const char *s = argv[i];
        int more = i + 1 < argc;
        if (strcmp(s, "-o") == 0 && more) a->out = argv[++i];
        else if (strcmp(s, "--title") == 0 && more) a->title = argv[++i];
        else if (strcmp(s, "--size") == 0 && more) {
            if (parse_size(argv[++i], &a->width, &a->height)) return usage_error("--size '%s': WIDTHxHEIGHT, 100 to 8000 each", argv[i]);
        } else if (s[0] == '-') return usage_error("unknown option or missing value '%s'", s);
        else if (!a->run) a->run = s;
        else if (a->n_channels == MAX_CHANNELS) return usage_error("%s", "too many channels");
        else a->channels[a->n_channels++] = s;
    }
    if (!a->run || !a->n_channels) return usage_error("%s", "a run folder and at least one channel are needed");
    if (a->out && !rp_plot_device(a->out)) return usage_error("'%s': the output must end in .png or .svg", a->out);
    return 0;
}

/* The columns named or matched by the arguments, each once, in the order given. */
static int select_columns(const rp_run *run, const plot_args *a, int *cols, int *n)
{
    *n = 0;
    for (int i = 0; i < a->n_channels; i++) {
        int found[MAX_CHANNELS], k = rp_run_match(run, a->channels[i], found, MAX_CHANNELS);
        if (k == 0) {
            fprintf(stderr, "occusim: %s:%d: no channel matches '%s'\n", run->path, run->table->header_line, a->channels[i]);
            return 2;
        }
        for (int j = 0; j < k; j++) {
            int dup = 0;
            for (int m = 0; m < *n; m++) dup |= cols[m] == found[j];
            if (dup) continue;
            if (*n == MAX_CHANNELS) {
                fprintf(stderr, "occusim: at most %d channels in one plot\n", MAX_CHANNELS);
                return 2;
            }
            cols[(*n)++] = found[j];
        }
    }
    return 0;
}

typedef struct figure_store {
    rp_figure fig;
    rp_panel panels[MAX_PANELS];
    rp_series series[MAX_CHANNELS];
    char units[MAX_PANELS][32], ylabel[MAX_PANELS][300], title[512];
} figure_store;

static int first_of(const int *order, int n, int p)
{
    for (int i = 0; i < n; i++)
        if (order[i] == p) return i;
    return 0;
}

/* One panel per distinct unit, in the order the units first appear. */
static int build_figure(const rp_run *run, const plot_args *a, const int *cols, int n, figure_store *f)
{
    memset(f, 0, sizeof *f);
    int n_panels = 0, per_panel[MAX_PANELS] = {0}, order[MAX_CHANNELS];
    for (int i = 0; i < n; i++) {
        const char *u = rp_run_unit(run, cols[i]);
        int p = 0;
        while (p < n_panels && strcmp(f->units[p], u) != 0) p++;
        if (p == n_panels) {
            if (n_panels == MAX_PANELS) {
                fprintf(stderr, "occusim: the channels have more than %d units (one panel each)\n", MAX_PANELS);
                return 2;
            }
            snprintf(f->units[n_panels++], 32, "%s", u);
        }
        order[i] = p;
        per_panel[p]++;
    }
    int used = 0;
    for (int p = 0; p < n_panels; p++) {
        rp_panel *P = &f->panels[p];
        P->series = &f->series[used];
        for (int i = 0; i < n; i++) {
            if (order[i] != p) continue;
            f->series[used++] = (rp_series){run->t, run->table->cols[cols[i]], run->n,
                                            RP_COL_SERIES + P->n_series % RP_N_SERIES_COLORS, RP_SOLID, 1.5, 0,
                                            per_panel[p] > 1 ? run->table->names[cols[i]] : NULL};
            P->n_series++;
        }
        /* a single channel names its axis; several share a legend */
        const char *u = f->units[p][0] ? f->units[p] : "no unit";
        if (per_panel[p] == 1) snprintf(f->ylabel[p], sizeof f->ylabel[p], "%s [%s]", run->table->names[cols[first_of(order, n, p)]], u);
        else snprintf(f->ylabel[p], sizeof f->ylabel[p], "[%s]", u);
        P->ylabel = f->ylabel[p];
        P->xlabel = p == n_panels - 1 ? "time [s]" : "";
    }
    snprintf(f->title, sizeof f->title, "%.500s", a->title ? a->title : run->path);
    f->panels[0].title = f->title;
    f->fig = (rp_figure){a->width, a->height, f->panels, n_panels};
    return 0;
}

static void default_output(const char *run, char *out, size_t n)
{
    struct stat st;
    if (stat(run, &st) == 0 && S_ISDIR(st.st_mode)) snprintf(out, n, "%s/plot.png", run);
    else rp_path_beside(run, "plot.png", out, n);
}

int occ_cmd_plot(int argc, char **argv)
{
    if (occ_cli_help(argc, argv, usage_text)) return 0;
    plot_args a;
    int st = parse_args(argc, argv, &a);
    if (st) return st;
    char err[ERR_LEN], out[4200];
    rp_run run;
    if ((st = rp_run_open(a.run, &run, err, sizeof err))) {
        fprintf(stderr, "occusim: %s\n", err);
        return st;
    }
    int cols[MAX_CHANNELS], n = 0;
    figure_store *f = malloc(sizeof *f);
    if (!f) st = 1, fprintf(stderr, "occusim: out of memory\n");
    if (!st) st = select_columns(&run, &a, cols, &n);
    if (!st) st = build_figure(&run, &a, cols, n, f);
    if (!st) {
        if (a.out) snprintf(out, sizeof out, "%s", a.out);
        else default_output(a.run, out, sizeof out);
        if ((st = rp_plot_render(&f->fig, out, err, sizeof err))) fprintf(stderr, "occusim: %s\n", err);
        else printf("%d channel%s -> %s\n", n, n == 1 ? "" : "s", out);
    }
    free(f);
    rp_run_close(&run);
    return st;
}
