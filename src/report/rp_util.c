/* rp_util.c - text buffers, atomic output, escaping, folders and units; see rp_util.h. */
#define _POSIX_C_SOURCE 200809L
#include "report/rp_util.h"
#include "util/errf.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ------------------------------------------------------------------ text buffer */

void rp_buf_free(rp_buf *b)
{
    free(b->s);
    memset(b, 0, sizeof *b);
}

static int buf_reserve(rp_buf *b, size_t extra)
{
    if (b->failed) return 0;
    if (b->len + extra + 1 <= b->cap) return 1;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + extra + 1) cap *= 2;
    char *s = realloc(b->s, cap);
    if (!s) {
        b->failed = 1;
        return 0;
    }
    b->s = s;
    b->cap = cap;
    return 1;
}

void rp_buf_addn(rp_buf *b, const char *data, size_t n)
{
    if (!buf_reserve(b, n)) return;
    memcpy(b->s + b->len, data, n);
    b->len += n;
    b->s[b->len] = 0;
}

void rp_buf_add(rp_buf *b, const char *text) { rp_buf_addn(b, text, strlen(text)); }

void rp_buf_printf(rp_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (k < 0 || !buf_reserve(b, (size_t)k)) return;
    va_start(ap, fmt);
    vsnprintf(b->s + b->len, (size_t)k + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)k;
}

void rp_buf_json(rp_buf *b, const char *text)
{
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
        if (*p == '"' || *p == '\\') {
            char e[3] = {'\\', (char)*p, 0};
            rp_buf_add(b, e);
        } else if (*p == '\n') {
            rp_buf_add(b, "\\n");
        } else if (*p < 0x20) {
            rp_buf_printf(b, "\\u%04x", *p);
        } else {
            rp_buf_addn(b, (const char *)p, 1);
        }
    }
}

void rp_buf_html(rp_buf *b, const char *text)
{
    for (const char *p = text; *p; p++) {
        switch (*p) {
        case '<': rp_buf_add(b, "&lt;"); break;
        case '>': rp_buf_add(b, "&gt;"); break;
        case '&': rp_buf_add(b, "&amp;"); break;
        case '"': rp_buf_add(b, "&quot;"); break;
        default: rp_buf_addn(b, p, 1);
        }
    }
}

void rp_buf_base64(rp_buf *b, const unsigned char *d, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    if (!buf_reserve(b, (n + 2) / 3 * 4)) return;
    char *o = b->s + b->len;
    size_t i = 0;
    for (; i + 2 < n; i += 3, o += 4) {
        unsigned v = (unsigned)d[i] << 16 | (unsigned)d[i + 1] << 8 | d[i + 2];
        o[0] = tab[v >> 18], o[1] = tab[(v >> 12) & 63], o[2] = tab[(v >> 6) & 63], o[3] = tab[v & 63];
    }
    /* the last one or two bytes, padded with '=' */
    if (i < n) {
        unsigned v = (unsigned)d[i] << 16 | (i + 1 < n ? (unsigned)d[i + 1] << 8 : 0);
        o[0] = tab[v >> 18], o[1] = tab[(v >> 12) & 63];
        o[2] = i + 1 < n ? tab[(v >> 6) & 63] : '=';
        o[3] = '=';
        o += 4;
    }
    b->len = (size_t)(o - b->s);
    b->s[b->len] = 0;
}

void rp_buf_json_number(rp_buf *b, double v)
{
    if (isfinite(v)) rp_buf_printf(b, "%.10g", v);
    else rp_buf_add(b, "null");
}

/* ------------------------------------------------------------------ files */

int rp_write_atomic(const char *path, const void *data, size_t n, char *err, size_t errlen)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp-%ld", path, (long)getpid());
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) {
        occ_errf(err, errlen, 0, "%s: cannot write: %s", path, strerror(errno));
        return 1;
    }
    const char *p = data;
    size_t done = 0;
    while (done < n) {
        ssize_t k = write(fd, p + done, n - done);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        done += (size_t)k;
    }
    int ok = done == n && fsync(fd) == 0;
    int saved = errno;
    ok = close(fd) == 0 && ok;
    if (!ok || rename(tmp, path) != 0) {
        if (ok) saved = errno;
        unlink(tmp);
        occ_errf(err, errlen, 0, "%s: cannot write: %s", path, strerror(saved));
        return 1;
    }
    return 0;
}

int rp_read_file(const char *path, char **data, size_t *n, char *err, size_t errlen)
{
    *data = NULL;
    *n = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        occ_errf(err, errlen, 0, "%s: cannot read: %s", path, strerror(errno));
        return 1;
    }
    rp_buf b = {0};
    char chunk[65536];
    size_t k;
    while ((k = fread(chunk, 1, sizeof chunk, f)) > 0) rp_buf_addn(&b, chunk, k);
    int bad = ferror(f) || b.failed;
    fclose(f);
    if (bad) {
        rp_buf_free(&b);
        occ_errf(err, errlen, 0, "%s: cannot read the file", path);
        return 1;
    }
    if (!b.s) rp_buf_add(&b, "");
    *data = b.s;
    *n = b.len;
    return 0;
}

int rp_mkdir_p(const char *path, char *err, size_t errlen)
{
    char p[4096];
    snprintf(p, sizeof p, "%s", path);
    size_t len = strlen(p);
    /* create every prefix that ends before a '/', then the whole path */
    for (size_t i = 1; i <= len; i++) {
        if (p[i] != '/' && p[i] != 0) continue;
        char c = p[i];
        p[i] = 0;
        if (mkdir(p, 0755) != 0 && errno != EEXIST) {
            occ_errf(err, errlen, 0, "%s: cannot create the folder: %s", p, strerror(errno));
            return 1;
        }
        p[i] = c;
    }
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
        occ_errf(err, errlen, 0, "%s: not a folder", path);
        return 1;
    }
    return 0;
}

void rp_path_beside(const char *file, const char *rel, char *out, size_t outlen)
{
    const char *slash = strrchr(file, '/');
    if (rel[0] == '/' || !slash) snprintf(out, outlen, "%s", rel);
    else snprintf(out, outlen, "%.*s/%s", (int)(slash - file), file, rel);
}

void rp_plplot_text(const char *in, char *out, size_t outlen)
{
    size_t k = 0;
    for (const char *p = in; *p && k + 2 < outlen; p++) {
        if (*p == '#') out[k++] = '#';
        out[k++] = *p;
    }
    out[k] = 0;
}

/* ------------------------------------------------------------------ units */

static const rp_unit unit_table[] = {
    {"m", "m", 0, 1},           {"mm", "m", 0, 1e-3},          {"cm", "m", 0, 1e-2},
    {"m/s", "m", 1, 1},         {"mm/s", "m", 1, 1e-3},        {"m/s^2", "m", 2, 1},
    {"mm/s^2", "m", 2, 1e-3},   {"g", "m", 2, 9.80665},        {"rad", "rad", 0, 1},
    {"deg", "rad", 0, 3.14159265358979323846 / 180},           {"rad/s", "rad", 1, 1},
    {"deg/s", "rad", 1, 3.14159265358979323846 / 180},         {"rad/s^2", "rad", 2, 1},
    {"deg/s^2", "rad", 2, 3.14159265358979323846 / 180},       {"N", "N", 0, 1},
    {"kN", "N", 0, 1e3},        {"N*m", "N*m", 0, 1},          {"Nm", "N*m", 0, 1},
    {"1", "1", 0, 1},
};

int rp_unit_find(const char *name, rp_unit *u)
{
    for (size_t i = 0; i < sizeof unit_table / sizeof unit_table[0]; i++)
        if (strcmp(name, unit_table[i].name) == 0) {
            *u = unit_table[i];
            return 0;
        }
    return -1;
}

const char *rp_unit_si_name(const char *base, int order)
{
    for (size_t i = 0; i < sizeof unit_table / sizeof unit_table[0]; i++)
        if (unit_table[i].factor == 1 && unit_table[i].order == order && strcmp(unit_table[i].base, base) == 0)
            return unit_table[i].name;
    return NULL;
}

int rp_times_increasing(const double *t, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) return 0;
    return 1;
}
