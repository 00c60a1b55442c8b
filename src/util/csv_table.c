/* csv_table.c - numeric CSV tables; see csv_table.h. */
#include "util/csv_table.h"
#include "util/errf.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *dup_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* ---- lines and cells (in a private, writable, NUL-terminated copy of the text) ---- */

typedef struct line_cursor {
    char *p, *end;
    int line; /* number of the line last returned */
} line_cursor;

static int is_blank(const char *s)
{
    for (; *s; s++)
        if (*s != ' ' && *s != '\t')
            return 0;
    return 1;
}

/* The next non-blank line, NUL-terminated with its LF / CRLF removed; NULL at the end.
 * *has_nul is set if the line held a NUL byte (a binary file). */
static char *next_line(line_cursor *c, int *has_nul)
{
    *has_nul = 0;
    while (c->p < c->end) {
        char *s = c->p;
        char *nl = memchr(s, '\n', (size_t)(c->end - s));
        char *e = nl ? nl : c->end;
        c->p = nl ? nl + 1 : c->end;
        c->line++;
        if (e > s && e[-1] == '\r')
            e--;
        if (memchr(s, '\0', (size_t)(e - s)))
            *has_nul = 1;
        *e = '\0'; /* the copy has one spare byte past the end for the last line */
        if (*has_nul || !is_blank(s))
            return s;
    }
    return NULL;
}

static int count_cells(const char *line)
{
    int n = 1;
    for (; *line; line++)
        n += *line == ',';
    return n;
}

/* Cut the next cell off *pp (NUL-terminating it, spaces and tabs trimmed); *pp becomes NULL
 * after the last cell. */
static char *next_cell(char **pp)
{
    char *s = *pp;
    char *comma = strchr(s, ',');
    if (comma) {
        *comma = '\0';
        *pp = comma + 1;
    } else {
        *pp = NULL;
    }
    while (*s == ' ' || *s == '\t')
        s++;
    char *e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t'))
        *--e = '\0';
    return s;
}

/* 1 if the whole cell reads as a number (finite or not). */
static int read_number(const char *cell, double *v)
{
    char *end;
    if (!*cell)
        return 0;
    *v = strtod(cell, &end);
    return end != cell && *end == '\0';
}

/* 1 if every cell of the line reads as a number; does not modify the line. */
static int all_numbers(const char *s)
{
    for (;;) {
        char *end;
        while (*s == ' ' || *s == '\t')
            s++;
        if (*s == ',' || *s == '\0')
            return 0; /* empty cell */
        (void)strtod(s, &end);
        if (end == s)
            return 0;
        while (*end == ' ' || *end == '\t')
            end++;
        if (*end == '\0')
            return 1;
        if (*end != ',')
            return 0;
        s = end + 1;
    }
}

/* ---- table construction ---- */

static occ_csv_table *table_new(const char *name, int n_cols, size_t cap)
{
    occ_csv_table *t = calloc(1, sizeof *t);
    if (!t)
        return NULL;
    t->n_cols = n_cols;
    t->path = dup_string(name);
    t->names = calloc((size_t)n_cols, sizeof *t->names);
    t->cols = calloc((size_t)n_cols, sizeof *t->cols);
    t->row_line = malloc(cap * sizeof *t->row_line);
    /* one block for all columns, column c at offset c * cap */
    if (cap <= SIZE_MAX / sizeof(double) / (size_t)n_cols && t->cols)
        t->cols[0] = malloc((size_t)n_cols * cap * sizeof(double));
    if (!t->path || !t->names || !t->cols || !t->row_line || !t->cols[0]) {
        occ_csv_free(t);
        return NULL;
    }
    for (int c = 1; c < n_cols; c++)
        t->cols[c] = t->cols[0] + (size_t)c * cap;
    return t;
}

static int read_header(occ_csv_table *t, char *line, int lineno, char *err, size_t errlen)
{
    t->header_line = lineno;
    for (int c = 0; c < t->n_cols; c++) {
        char *cell = next_cell(&line);
        if (!*cell) {
            occ_errf(err, errlen, 0, "%s:%d: column %d has no name", t->path, lineno, c + 1);
            return -1;
        }
        int prev = occ_csv_column(t, cell);
        if (prev >= 0) {
            occ_errf(err, errlen, 0, "%s:%d: duplicate column name '%s' (columns %d and %d)",
                    t->path, lineno, cell, prev + 1, c + 1);
            return -1;
        }
        t->names[c] = dup_string(cell);
        if (!t->names[c]) {
            occ_errf(err, errlen, 0, "%s: out of memory", t->path);
            return -1;
        }
    }
    return 0;
}

static int read_units(occ_csv_table *t, char *line, int lineno, char *err, size_t errlen)
{
    int n = count_cells(line);
    if (n != t->n_cols) {
        occ_errf(err, errlen, 0, "%s:%d: units row: expected %d cells, found %d",
                t->path, lineno, t->n_cols, n);
        return -1;
    }
    t->units = calloc((size_t)t->n_cols, sizeof *t->units);
    if (!t->units) {
        occ_errf(err, errlen, 0, "%s: out of memory", t->path);
        return -1;
    }
    for (int c = 0; c < t->n_cols; c++) {
        t->units[c] = dup_string(next_cell(&line));
        if (!t->units[c]) {
            occ_errf(err, errlen, 0, "%s: out of memory", t->path);
            return -1;
        }
    }
    return 0;
}

static int read_row(occ_csv_table *t, char *line, int lineno, char *err, size_t errlen)
{
    int n = count_cells(line);
    if (n != t->n_cols) {
        occ_errf(err, errlen, 0, "%s:%d: expected %d numbers, found %d", t->path, lineno, t->n_cols, n);
        return -1;
    }
    int r = t->n_rows;
    for (int c = 0; c < t->n_cols; c++) {
        char *cell = next_cell(&line);
        double v;
        if (!*cell) {
            occ_errf(err, errlen, 0, "%s:%d: empty cell in column '%s'", t->path, lineno, t->names[c]);
            return -1;
        }
        if (!read_number(cell, &v)) {
            occ_errf(err, errlen, 0, "%s:%d: '%s' is not a number (column '%s')",
                    t->path, lineno, cell, t->names[c]);
            return -1;
        }
        if (!isfinite(v)) {
            occ_errf(err, errlen, 0, "%s:%d: '%s' is not a finite number (column '%s')",
                    t->path, lineno, cell, t->names[c]);
            return -1;
        }
        t->cols[c][r] = v;
    }
    t->row_line[r] = lineno;
    t->n_rows = r + 1;
    return 0;
}

/* Parse a writable copy `buf` of len bytes (buf[len] is spare). */
static occ_csv_table *parse_buffer(char *buf, size_t len, const char *name,
                                   char *err, size_t errlen)
{
    line_cursor cur = {buf, buf + len, 0};
    int has_nul;
    if (len >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
        cur.p += 3; /* UTF-8 byte-order mark */

    /* rows are at most the lines of the file */
    size_t cap = 1;
    for (size_t i = 0; i < len; i++)
        cap += buf[i] == '\n';

    char *line = next_line(&cur, &has_nul);
    if (!line) {
        occ_errf(err, errlen, 0, "%s: empty file", name);
        return NULL;
    }
    if (has_nul) {
        occ_errf(err, errlen, 0, "%s:%d: NUL byte (not a text file)", name, cur.line);
        return NULL;
    }
    occ_csv_table *t = table_new(name, count_cells(line), cap);
    if (!t) {
        occ_errf(err, errlen, 0, "%s: out of memory", name);
        return NULL;
    }
    if (read_header(t, line, cur.line, err, errlen))
        goto fail;
    int last_line = cur.line; /* of the header or units row, for "no data rows" */
    while ((line = next_line(&cur, &has_nul))) {
        if (has_nul) {
            occ_errf(err, errlen, 0, "%s:%d: NUL byte (not a text file)", name, cur.line);
            goto fail;
        }
        if (t->n_rows == 0 && !t->units && !all_numbers(line)) {
            if (read_units(t, line, cur.line, err, errlen))
                goto fail;
            last_line = cur.line;
        } else if (read_row(t, line, cur.line, err, errlen)) {
            goto fail;
        }
    }
    if (t->n_rows == 0) {
        occ_errf(err, errlen, 0, "%s:%d: no data rows", name, last_line);
        goto fail;
    }
    return t;
fail:
    occ_csv_free(t);
    return NULL;
}

occ_csv_table *occ_csv_parse(const char *text, size_t len, const char *name,
                             char *err, size_t errlen)
{
    char *buf = malloc(len + 1);
    if (!buf) {
        occ_errf(err, errlen, 0, "%s: out of memory", name);
        return NULL;
    }
    memcpy(buf, text, len);
    buf[len] = '\0';
    occ_csv_table *t = parse_buffer(buf, len, name, err, errlen);
    free(buf);
    return t;
}

/* Whole file into a malloc'ed buffer with one spare byte; NULL on error (message set). */
static char *slurp(const char *path, size_t *len, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        occ_errf(err, errlen, 0, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - 1 - n, f);
        if (n < cap - 1)
            break;
        char *bigger = cap <= SIZE_MAX / 2 ? realloc(buf, cap * 2) : NULL;
        if (!bigger) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = bigger;
        cap *= 2;
    }
    if (!buf) {
        occ_errf(err, errlen, 0, "%s: out of memory", path);
    } else if (ferror(f)) {
        occ_errf(err, errlen, 0, "%s: read error", path);
        free(buf);
        buf = NULL;
    }
    fclose(f);
    *len = n;
    return buf;
}

occ_csv_table *occ_csv_read(const char *path, char *err, size_t errlen)
{
    size_t len;
    char *buf = slurp(path, &len, err, errlen);
    if (!buf)
        return NULL;
    occ_csv_table *t = parse_buffer(buf, len, path, err, errlen);
    free(buf);
    return t;
}

int occ_csv_column(const occ_csv_table *t, const char *name)
{
    for (int c = 0; c < t->n_cols; c++)
        if (t->names[c] && strcmp(t->names[c], name) == 0)
            return c;
    return -1;
}

void occ_csv_free(occ_csv_table *t)
{
    if (!t)
        return;
    for (int c = 0; t->names && c < t->n_cols; c++)
        free(t->names[c]);
    for (int c = 0; t->units && c < t->n_cols; c++)
        free(t->units[c]);
    if (t->cols)
        free(t->cols[0]);
    free(t->cols);
    free(t->names);
    free(t->units);
    free(t->row_line);
    free(t->path);
    free(t);
}
