/* signal.c - input signals; see occusim/signal.h.
 *
 * Every signal compiles to one of two evaluators:
 *  - a closed form (constant, step, ramp, half_sine, multisine, noise at position level);
 *  - a piecewise cubic table: knots t_i with, per interval, x(t) = c0 + c1 u + c2 u^2 + c3 u^3
 *    (u = t - t_i), plus the value held before the first knot and the value and velocity
 *    continued after the last. The natural spline through a position history, the once
 *    integrated linear velocity and the twice integrated linear acceleration all have this
 *    form, so one evaluator serves all histories; a generated signal declared as a velocity or
 *    an acceleration is first sampled into a history (table_sample) and then built exactly
 *    like a CSV history.
 *
 * Choices the header leaves open, made here:
 *  - units and time_units apply to CSV values only; a generated signal's amplitude is in SI;
 *    scale multiplies every kind (for multisine / noise the r.m.s.).
 *  - occ_signal_def_default sets column_index = 1: the column after the default time column.
 *  - a CSV history needs at least 2 data rows.
 *  - the sampled horizon of an integrated generated signal is [start, start + duration] for
 *    constant, step, ramp and half_sine (so constant and step need duration > 0 then), and
 *    [start, start + period] for multisine and noise; sample_dt is an upper bound, the step
 *    is shortened so that a whole number of steps spans the horizon exactly. An integrated
 *    multisine or noise repeats its period after it: the acceleration (or velocity) is
 *    periodic like the closed form, the velocity of an integrated acceleration too (its lines
 *    integrate to zero over a period), and the position advances by its value at the end of
 *    the first period each period, as integrating from rest continues to give.
 *  - ramp and half_sine are "inside" on [start, start + duration): at the end the ramp holds
 *    amplitude with zero slope, the half-sine is 0.
 *  - multisine and noise are periodic for all t: sum of A_k sin(2 pi k t / period + phi_k).
 *  - band edges: line k is in the band if f_min <= k / period <= f_max within a relative 1e-12.
 *  - multisine with n_lines > 0: target frequencies f_j = f_min (f_max / f_min)^(j / (n - 1)),
 *    j = 0..n-1 (the geometric mean for n = 1), each rounded to the nearest line (halves away
 *    from zero) and clamped into the band, duplicates removed.
 *  - random numbers: splitmix64 (Steele, Lea, Flood 2014) seeded with `seed`, doubles in [0, 1)
 *    from the top 53 bits. Multisine: one draw a line, phi = 2 pi u. Noise: two draws a line,
 *    first the Rayleigh amplitude r = sqrt(-2 ln(1 - u)), then the phase. Phases are purely
 *    random (no crest-factor search). The bit stream is the same everywhere; the phases and
 *    amplitudes then go through libm (log, sqrt, sin, cos).
 *  - noise is scaled so that the r.m.s. of this realisation over a period is `amplitude`
 *    exactly (not only in expectation).
 *  - a NaN time gives NaN outputs.
 */
#include "occusim/signal.h"

#include "util/csv_table.h"
#include "util/errf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define OCC_PI 3.14159265358979323846

enum {
    MAX_LINES = 1000000,   /* lines of a multisine / noise */
    MAX_SAMPLES = 10000000 /* samples of an integrated generated signal (400 MB of table) */
};

/* ---- compiled representation ---- */

typedef struct ptable {
    int n;                 /* knots, >= 2 */
    double *t;             /* n knot times, strictly increasing */
    double *c;             /* 4 (n - 1) coefficients */
    double h;              /* > 0 if the knots are uniform with this spacing (indexing by division) */
    double head;           /* value before t[0] (derivatives 0) */
    double tail_x, tail_v; /* value and velocity at t[n - 1], continued linearly after it */
} ptable;

typedef struct sines {
    int n;
    double period;
    double *freq;  /* Hz, for occ_signal_lines */
    double *omega; /* rad/s */
    double *amp;
    double *phase;
} sines;

struct occ_signal {
    occ_signal_kind kind;
    int tabulated;      /* evaluate `tab` instead of the closed form */
    double offset;      /* time_offset */
    double amp, start, dur; /* closed forms; amp includes scale */
    sines s;
    ptable tab;
    double repeat;      /* integrated multisine / noise: the table spans one period, repeated
                           after it (its position gains `drift` a period); 0 otherwise */
    double drift;
};

/* ---- messages ---- */

/* The final message: "WHERE: MSG", or MSG alone without a where (NULL or ""). */
static void report(char *err, size_t errlen, const char *where, const char *msg)
{
    if (!err || errlen == 0)
        return;
    if (where && *where)
        snprintf(err, errlen, "%s: %s", where, msg);
    else
        snprintf(err, errlen, "%s", msg);
}

static const char *kind_name(occ_signal_kind k)
{
    switch (k) {
    case OCC_SIGNAL_CONSTANT: return "constant";
    case OCC_SIGNAL_CSV: return "csv";
    case OCC_SIGNAL_STEP: return "step";
    case OCC_SIGNAL_RAMP: return "ramp";
    case OCC_SIGNAL_HALF_SINE: return "half_sine";
    case OCC_SIGNAL_MULTISINE: return "multisine";
    case OCC_SIGNAL_NOISE: return "noise";
    }
    return "signal";
}

/* ---- units and defaults ---- */

double occ_unit_factor(const char *name)
{
    static const struct {
        const char *name;
        double factor;
    } table[] = {
        {"m", 1},        {"mm", 1e-3},     {"cm", 1e-2},    {"s", 1},        {"ms", 1e-3},
        {"deg", OCC_PI / 180}, {"rad", 1}, {"g", 9.80665},
        {"m/s", 1},      {"mm/s", 1e-3},   {"m/s^2", 1},    {"mm/s^2", 1e-3},
        {"deg/s", OCC_PI / 180}, {"rad/s", 1}, {"deg/s^2", OCC_PI / 180}, {"rad/s^2", 1},
        {"N", 1},        {"kN", 1e3},      {"N*m", 1},      {"Nm", 1},
        /* contact and belt laws: stresses, stiffnesses, dampings */
        {"Pa", 1},       {"kPa", 1e3},     {"MPa", 1e6},
        {"N/m", 1},      {"N/mm", 1e3},    {"kN/m", 1e3},
        {"N s/m", 1},    {"N*s/m", 1},     {"Ns/m", 1},     {"kN s/m", 1e3},  {"kN*s/m", 1e3},
        {"Pa*s/m", 1},   {"kPa*s/m", 1e3},
        {"1", 1},
    };
    if (!name)
        return 0;
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(name, table[i].name) == 0)
            return table[i].factor;
    return 0;
}

occ_signal_def occ_signal_def_default(void)
{
    occ_signal_def d;
    memset(&d, 0, sizeof d);
    d.kind = OCC_SIGNAL_CONSTANT;
    d.quantity = OCC_QUANTITY_POSITION;
    d.scale = 1;
    d.sample_dt = 1e-4;
    d.units = 1;
    d.time_units = 1;
    d.column_index = 1; /* the column after the (first) time column */
    return d;
}

/* ---- validation ---- */

static int need_finite(const char *kind, const char *what, double v, char *msg, size_t len)
{
    if (isfinite(v))
        return 0;
    occ_errf(msg, len, 0, "%s: %s is not finite (%g)", kind, what, v);
    return -1;
}

static int need_positive(const char *kind, const char *what, double v, char *msg, size_t len)
{
    if (isfinite(v) && v > 0)
        return 0;
    occ_errf(msg, len, 0, "%s: %s must be > 0 (got %g)", kind, what, v);
    return -1;
}

static int check_csv_def(const occ_signal_def *d, char *msg, size_t len)
{
    if (!d->csv_path || !*d->csv_path) {
        occ_errf(msg, len, 0, "csv: no file given");
        return -1;
    }
    if (need_finite("csv", "units", d->units, msg, len))
        return -1;
    if (d->units == 0) {
        occ_errf(msg, len, 0, "csv: units must be non-zero (an unknown unit name gives 0)");
        return -1;
    }
    if (need_positive("csv", "time_units", d->time_units, msg, len))
        return -1;
    if (!d->column && d->column_index < 0) {
        occ_errf(msg, len, 0, "csv: column_index must be >= 0 (got %d)", d->column_index);
        return -1;
    }
    return 0;
}

static int check_band_def(const occ_signal_def *d, const char *k, char *msg, size_t len)
{
    if (need_positive(k, "period", d->period, msg, len) ||
        need_positive(k, "f_min", d->f_min, msg, len) ||
        need_finite(k, "f_max", d->f_max, msg, len))
        return -1;
    if (d->f_max <= d->f_min) {
        occ_errf(msg, len, 0, "%s: f_max must be > f_min (got %g <= %g)", k, d->f_max, d->f_min);
        return -1;
    }
    if (d->amplitude < 0) {
        occ_errf(msg, len, 0, "%s: amplitude (r.m.s.) must be >= 0 (got %g)", k, d->amplitude);
        return -1;
    }
    if (d->kind == OCC_SIGNAL_MULTISINE && (d->n_lines < 0 || d->n_lines > MAX_LINES)) {
        occ_errf(msg, len, 0, "%s: n_lines must be in [0, %d] (got %d)", k, (int)MAX_LINES,
                d->n_lines);
        return -1;
    }
    return 0;
}

/* Length of the sampled horizon of an integrated generated signal. */
static double horizon(const occ_signal_def *d)
{
    int band = d->kind == OCC_SIGNAL_MULTISINE || d->kind == OCC_SIGNAL_NOISE;
    return band ? d->period : d->duration;
}

/* Intervals of the sampled horizon: the fewest with spacing <= sample_dt (1e-9 slack so that
 * a horizon meant as a multiple of sample_dt is not split into one extra sliver). */
static double sample_intervals(const occ_signal_def *d)
{
    double m = ceil(horizon(d) / d->sample_dt - 1e-9);
    return m < 1 ? 1 : m;
}

static int check_integrated_def(const occ_signal_def *d, const char *k, char *msg, size_t len)
{
    if (d->kind == OCC_SIGNAL_CONSTANT || d->kind == OCC_SIGNAL_STEP) {
        if (!(isfinite(d->duration) && d->duration > 0)) {
            occ_errf(msg, len, 0, "%s: duration must be > 0 (got %g): it is the sampled horizon "
                    "of a signal integrated as a velocity or acceleration", k, d->duration);
            return -1;
        }
    }
    if (need_positive(k, "sample_dt", d->sample_dt, msg, len))
        return -1;
    double m = sample_intervals(d);
    if (m >= MAX_SAMPLES) {
        occ_errf(msg, len, 0, "%s: %g s sampled every %g s needs %.0f samples (at most %d)",
                k, horizon(d), d->sample_dt, m + 1, (int)MAX_SAMPLES);
        return -1;
    }
    return 0;
}

static int check_generated_def(const occ_signal_def *d, char *msg, size_t len)
{
    const char *k = kind_name(d->kind);
    if (need_finite(k, "amplitude", d->amplitude, msg, len) ||
        need_finite(k, "start", d->start, msg, len))
        return -1;
    if ((d->kind == OCC_SIGNAL_RAMP || d->kind == OCC_SIGNAL_HALF_SINE) &&
        need_positive(k, "duration", d->duration, msg, len))
        return -1;
    if ((d->kind == OCC_SIGNAL_MULTISINE || d->kind == OCC_SIGNAL_NOISE) &&
        check_band_def(d, k, msg, len))
        return -1;
    if (d->quantity != OCC_QUANTITY_POSITION)
        return check_integrated_def(d, k, msg, len);
    return 0;
}

static int check_def(const occ_signal_def *d, char *msg, size_t len)
{
    if ((unsigned)d->kind > (unsigned)OCC_SIGNAL_NOISE) {
        occ_errf(msg, len, 0, "unknown signal kind %d", (int)d->kind);
        return -1;
    }
    const char *k = kind_name(d->kind);
    if ((unsigned)d->quantity > (unsigned)OCC_QUANTITY_ACCELERATION) {
        occ_errf(msg, len, 0, "%s: unknown quantity %d", k, (int)d->quantity);
        return -1;
    }
    if (need_finite(k, "scale", d->scale, msg, len) ||
        need_finite(k, "time_offset", d->time_offset, msg, len))
        return -1;
    if (d->kind == OCC_SIGNAL_CSV)
        return check_csv_def(d, msg, len);
    return check_generated_def(d, msg, len);
}

/* ---- piecewise cubic tables ---- */

static int table_alloc(ptable *tb, int n)
{
    tb->n = n;
    tb->t = malloc((size_t)n * sizeof *tb->t);
    tb->c = malloc(4 * (size_t)(n - 1) * sizeof *tb->c);
    return tb->t && tb->c ? 0 : -1;
}

static void table_free(ptable *tb)
{
    free(tb->t);
    free(tb->c);
}

/* Spacing if the knots are uniform up to rounding of the times, else 0. */
static double uniform_spacing(const double *t, int n)
{
    double h = (t[n - 1] - t[0]) / (n - 1);
    for (int i = 1; i < n - 1; i++)
        if (fabs(t[i] - (t[0] + i * h)) > 1e-9 * h)
            return 0;
    return h;
}

/* Natural cubic spline through (t_i, y_i): second derivatives m_i from the tridiagonal
 * continuity equations (Thomas algorithm, diagonally dominant), m_0 = m_{n-1} = 0. */
static int build_spline(ptable *tb, const double *y)
{
    int n = tb->n;
    const double *t = tb->t;
    double *m = calloc((size_t)n, sizeof *m);
    double *cp = calloc((size_t)n, sizeof *cp);
    if (!m || !cp) {
        free(m);
        free(cp);
        return -1;
    }
    for (int i = 1; i < n - 1; i++) {
        double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
        double r = 6 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        double den = 2 * (h0 + h1) - h0 * cp[i - 1];
        cp[i] = h1 / den;
        m[i] = (r - h0 * m[i - 1]) / den;
    }
    for (int i = n - 2; i >= 1; i--)
        m[i] -= cp[i] * m[i + 1];
    for (int i = 0; i < n - 1; i++) {
        double h = t[i + 1] - t[i];
        double *c = tb->c + 4 * i;
        c[0] = y[i];
        c[1] = (y[i + 1] - y[i]) / h - h * (2 * m[i] + m[i + 1]) / 6;
        c[2] = m[i] / 2;
        c[3] = (m[i + 1] - m[i]) / (6 * h);
    }
    tb->head = y[0];
    tb->tail_x = y[n - 1];
    tb->tail_v = 0;
    free(m);
    free(cp);
    return 0;
}

/* Linear velocity v integrated once, position 0 at t_0. */
static void build_velocity(ptable *tb, const double *v)
{
    double x = 0;
    for (int i = 0; i < tb->n - 1; i++) {
        double h = tb->t[i + 1] - tb->t[i];
        double *c = tb->c + 4 * i;
        c[0] = x;
        c[1] = v[i];
        c[2] = (v[i + 1] - v[i]) / (2 * h);
        c[3] = 0;
        x += h * (v[i] + v[i + 1]) / 2;
    }
    tb->head = 0;
    tb->tail_x = x;
    tb->tail_v = v[tb->n - 1];
}

/* Linear acceleration a integrated twice, from rest at 0 at t_0. */
static void build_acceleration(ptable *tb, const double *a)
{
    double x = 0, v = 0;
    for (int i = 0; i < tb->n - 1; i++) {
        double h = tb->t[i + 1] - tb->t[i];
        double *c = tb->c + 4 * i;
        c[0] = x;
        c[1] = v;
        c[2] = a[i] / 2;
        c[3] = (a[i + 1] - a[i]) / (6 * h);
        x += h * (v + h * (2 * a[i] + a[i + 1]) / 6);
        v += h * (a[i] + a[i + 1]) / 2;
    }
    tb->head = 0;
    tb->tail_x = x;
    tb->tail_v = v;
}

/* Fill the coefficients of a table whose knots are set, from samples y of `q`. */
static int table_build(ptable *tb, occ_signal_quantity q, const double *y)
{
    tb->h = uniform_spacing(tb->t, tb->n);
    if (q == OCC_QUANTITY_POSITION)
        return build_spline(tb, y);
    if (q == OCC_QUANTITY_VELOCITY)
        build_velocity(tb, y);
    else
        build_acceleration(tb, y);
    return 0;
}

/* Interval i with t_i <= t < t_{i+1} (the last interval also takes t = t_{n-1}); t is in
 * [t_0, t_{n-1}]. */
static int table_interval(const ptable *tb, double t)
{
    int last = tb->n - 2;
    if (tb->h > 0) {
        double f = (t - tb->t[0]) / tb->h;
        int i = f >= last ? last : (int)f;
        /* knots are off the grid by rounding only: at most one step to the right interval */
        while (i > 0 && t < tb->t[i])
            i--;
        while (i < last && t >= tb->t[i + 1])
            i++;
        return i;
    }
    int lo = 0, hi = last; /* largest i <= last with t_i <= t */
    while (lo < hi) {
        int mid = lo + (hi - lo + 1) / 2;
        if (tb->t[mid] <= t)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

static void table_eval(const ptable *tb, double t, double out[3])
{
    if (t < tb->t[0]) {
        out[0] = tb->head;
        out[1] = out[2] = 0;
        return;
    }
    if (t > tb->t[tb->n - 1]) {
        out[0] = tb->tail_x + tb->tail_v * (t - tb->t[tb->n - 1]);
        out[1] = tb->tail_v;
        out[2] = 0;
        return;
    }
    int i = table_interval(tb, t);
    const double *c = tb->c + 4 * i;
    double u = t - tb->t[i];
    out[0] = c[0] + u * (c[1] + u * (c[2] + u * c[3]));
    out[1] = c[1] + u * (2 * c[2] + 3 * u * c[3]);
    out[2] = 2 * c[2] + 6 * u * c[3];
}

/* ---- closed forms ---- */

static void sines_eval(const sines *s, double t, double out[3])
{
    /* every line is periodic with the period: reducing t keeps the arguments small */
    double tm = fmod(t, s->period);
    if (tm < 0)
        tm += s->period;
    double x = 0, v = 0, a = 0;
    for (int k = 0; k < s->n; k++) {
        double w = s->omega[k], arg = w * tm + s->phase[k];
        double sn = sin(arg), cs = cos(arg);
        x += s->amp[k] * sn;
        v += s->amp[k] * w * cs;
        a -= s->amp[k] * w * w * sn;
    }
    out[0] = x;
    out[1] = v;
    out[2] = a;
}

static void closed_form_eval(const occ_signal *sig, double t, double out[3])
{
    double u = t - sig->start;
    int inside = u >= 0 && u < sig->dur;
    out[0] = out[1] = out[2] = 0;
    switch (sig->kind) {
    case OCC_SIGNAL_CONSTANT:
        out[0] = sig->amp;
        break;
    case OCC_SIGNAL_STEP:
        out[0] = u >= 0 ? sig->amp : 0;
        break;
    case OCC_SIGNAL_RAMP:
        if (inside) {
            out[0] = sig->amp * u / sig->dur;
            out[1] = sig->amp / sig->dur;
        } else if (u >= sig->dur) {
            out[0] = sig->amp;
        }
        break;
    case OCC_SIGNAL_HALF_SINE:
        if (inside) {
            double w = OCC_PI / sig->dur;
            out[0] = sig->amp * sin(w * u);
            out[1] = sig->amp * w * cos(w * u);
            out[2] = -sig->amp * w * w * sin(w * u);
        }
        break;
    case OCC_SIGNAL_MULTISINE:
    case OCC_SIGNAL_NOISE:
        sines_eval(&sig->s, t, out);
        break;
    case OCC_SIGNAL_CSV:
        break; /* always tabulated */
    }
}

/* ---- multisine and noise lines ---- */

static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double uniform01(uint64_t *state)
{
    return (double)(splitmix64(state) >> 11) * 0x1.0p-53;
}

static int sines_alloc(sines *s, int n, double period)
{
    s->n = n;
    s->period = period;
    s->freq = malloc(4 * (size_t)n * sizeof(double));
    if (!s->freq)
        return -1;
    s->omega = s->freq + n;
    s->amp = s->omega + n;
    s->phase = s->amp + n;
    return 0;
}

/* Lines k_lo..k_hi of the band on the 1/period grid; -1 with a message if none or too many. */
static int band_range(const occ_signal_def *d, double *k_lo, double *k_hi, char *msg, size_t len)
{
    const char *k = kind_name(d->kind);
    *k_lo = ceil(d->f_min * d->period * (1 - 1e-12));
    *k_hi = floor(d->f_max * d->period * (1 + 1e-12));
    if (*k_hi < *k_lo) {
        occ_errf(msg, len, 0, "%s: no line k/period in [f_min, f_max] = [%g, %g] Hz "
                "(line spacing 1/period = %g Hz)", k, d->f_min, d->f_max, 1 / d->period);
        return -1;
    }
    if (*k_hi - *k_lo + 1 > MAX_LINES) {
        occ_errf(msg, len, 0, "%s: %.0f lines in the band (at most %d)", k,
                *k_hi - *k_lo + 1, (int)MAX_LINES);
        return -1;
    }
    return 0;
}

/* Line numbers k into ks (capacity cap), log-uniformly picked or all; returns the count. */
static int pick_lines(const occ_signal_def *d, double k_lo, double k_hi, double *ks, int cap)
{
    int all = d->kind == OCC_SIGNAL_NOISE || d->n_lines == 0;
    if (all) {
        for (int j = 0; j < cap; j++)
            ks[j] = k_lo + j;
        return cap;
    }
    int n = 0;
    for (int j = 0; j < d->n_lines; j++) {
        double f = d->n_lines == 1 ? sqrt(d->f_min * d->f_max)
                 : d->f_min * pow(d->f_max / d->f_min, (double)j / (d->n_lines - 1));
        double k = fmin(fmax(round(f * d->period), k_lo), k_hi);
        /* the targets increase, so duplicates are neighbours */
        if (n == 0 || k != ks[n - 1])
            ks[n++] = k;
    }
    return n;
}

/* Amplitudes and phases: equal amplitudes (multisine) or Rayleigh (noise), scaled so that the
 * r.m.s. over a period, sqrt(sum A_k^2 / 2) for distinct lines, equals `rms`. */
static void draw_lines(sines *s, occ_signal_kind kind, uint64_t seed, double rms)
{
    uint64_t state = seed;
    double sum_sq = 0;
    for (int k = 0; k < s->n; k++) {
        s->amp[k] = kind == OCC_SIGNAL_NOISE ? sqrt(-2 * log(1 - uniform01(&state))) : 1;
        s->phase[k] = 2 * OCC_PI * uniform01(&state);
        sum_sq += s->amp[k] * s->amp[k];
    }
    /* all-zero Rayleigh draws (probability ~0) would leave a zero signal, not a NaN */
    double g = sum_sq > 0 ? rms * sqrt(2 / sum_sq) : 0;
    for (int k = 0; k < s->n; k++)
        s->amp[k] *= g;
}

static int setup_sines(occ_signal *sig, const occ_signal_def *d, char *msg, size_t len)
{
    double k_lo, k_hi;
    if (band_range(d, &k_lo, &k_hi, msg, len))
        return -1;
    int cap = (int)(k_hi - k_lo + 1);
    if (d->kind == OCC_SIGNAL_MULTISINE && d->n_lines > 0 && d->n_lines < cap)
        cap = d->n_lines;
    if (sines_alloc(&sig->s, cap, d->period)) {
        occ_errf(msg, len, 0, "%s: out of memory", kind_name(d->kind));
        return -1;
    }
    /* the line numbers go into freq first and are turned into frequencies in place */
    sig->s.n = pick_lines(d, k_lo, k_hi, sig->s.freq, cap);
    for (int k = 0; k < sig->s.n; k++) {
        double kk = sig->s.freq[k];
        sig->s.freq[k] = kk / d->period;
        sig->s.omega[k] = 2 * OCC_PI * kk / d->period;
    }
    draw_lines(&sig->s, d->kind, d->seed, d->amplitude * d->scale);
    return 0;
}

/* ---- histories ---- */

static int find_column(const occ_csv_table *tab, const char *name, int index, int *col,
                       char *msg, size_t len)
{
    *col = name ? occ_csv_column(tab, name) : index;
    if (name && *col < 0) {
        occ_errf(msg, len, 0, "%s:%d: column '%s' not found", tab->path, tab->header_line, name);
        return -1;
    }
    if (*col >= tab->n_cols) {
        occ_errf(msg, len, 0, "%s:%d: column index %d out of range (%d columns)",
                tab->path, tab->header_line, index, tab->n_cols);
        return -1;
    }
    return 0;
}

/* Knot times and values (in SI, scaled) from the CSV columns; y has n values. */
static int csv_samples(ptable *tb, double *y, const occ_csv_table *tab, int tc, int vc,
                       const occ_signal_def *d, char *msg, size_t len)
{
    for (int r = 0; r < tab->n_rows; r++) {
        tb->t[r] = tab->cols[tc][r] * d->time_units;
        y[r] = tab->cols[vc][r] * d->units * d->scale;
        if (!isfinite(tb->t[r]) || !isfinite(y[r])) {
            occ_errf(msg, len, 0, "%s:%d: value overflows after unit conversion",
                    tab->path, tab->row_line[r]);
            return -1;
        }
        if (r > 0 && !(tb->t[r] > tb->t[r - 1])) {
            occ_errf(msg, len, 0, "%s:%d: time %.17g is not after the previous time %.17g (line %d)",
                    tab->path, tab->row_line[r], tab->cols[tc][r], tab->cols[tc][r - 1],
                    tab->row_line[r - 1]);
            return -1;
        }
    }
    return 0;
}

static int load_csv(occ_signal *sig, const occ_signal_def *d, char *msg, size_t len)
{
    occ_csv_table *tab = occ_csv_read(d->csv_path, msg, len);
    if (!tab)
        return -1;
    int tc, vc, rc = -1;
    double *y = NULL;
    if (find_column(tab, d->time_column, 0, &tc, msg, len) ||
        find_column(tab, d->column, d->column_index, &vc, msg, len))
        goto done;
    if (tab->n_rows < 2) {
        occ_errf(msg, len, 0, "%s:%d: a history needs at least 2 data rows", tab->path,
                tab->row_line[0]);
        goto done;
    }
    y = malloc((size_t)tab->n_rows * sizeof *y);
    if (!y || table_alloc(&sig->tab, tab->n_rows)) {
        occ_errf(msg, len, 0, "%s: out of memory", tab->path);
        goto done;
    }
    if (csv_samples(&sig->tab, y, tab, tc, vc, d, msg, len))
        goto done;
    if (table_build(&sig->tab, d->quantity, y)) {
        occ_errf(msg, len, 0, "%s: out of memory", tab->path);
        goto done;
    }
    sig->tabulated = 1;
    rc = 0;
done:
    free(y);
    occ_csv_free(tab);
    return rc;
}

/* Sample the closed form over its horizon into the table and integrate it as `quantity`. */
static int table_sample(occ_signal *sig, const occ_signal_def *d, char *msg, size_t len)
{
    int m = (int)sample_intervals(d);
    double t0 = d->start, span = horizon(d), h = span / m;
    double *y = malloc(((size_t)m + 1) * sizeof *y);
    if (!y || table_alloc(&sig->tab, m + 1)) {
        free(y);
        occ_errf(msg, len, 0, "%s: out of memory", kind_name(d->kind));
        return -1;
    }
    for (int i = 0; i <= m; i++) {
        double out[3];
        sig->tab.t[i] = i == m ? t0 + span : t0 + i * h;
        closed_form_eval(sig, sig->tab.t[i], out);
        y[i] = out[0];
    }
    int rc = table_build(&sig->tab, d->quantity, y);
    free(y);
    if (rc) {
        occ_errf(msg, len, 0, "%s: out of memory", kind_name(d->kind));
        return -1;
    }
    sig->tabulated = 1;
    if (d->kind == OCC_SIGNAL_MULTISINE || d->kind == OCC_SIGNAL_NOISE) {
        sig->repeat = span;
        sig->drift = sig->tab.tail_x - sig->tab.head;
    }
    return 0;
}

static int compile_generated(occ_signal *sig, const occ_signal_def *d, char *msg, size_t len)
{
    sig->amp = d->amplitude * d->scale;
    sig->start = d->start;
    sig->dur = d->duration;
    if ((d->kind == OCC_SIGNAL_MULTISINE || d->kind == OCC_SIGNAL_NOISE) &&
        setup_sines(sig, d, msg, len))
        return -1;
    if (d->quantity != OCC_QUANTITY_POSITION)
        return table_sample(sig, d, msg, len);
    return 0;
}

/* ---- public ---- */

occ_signal *occ_signal_create(const occ_signal_def *def, const char *where,
                              char *err, size_t errlen)
{
    char msg[1024];
    if (!def) {
        report(err, errlen, where, "no signal definition");
        return NULL;
    }
    if (check_def(def, msg, sizeof msg)) {
        report(err, errlen, where, msg);
        return NULL;
    }
    occ_signal *sig = calloc(1, sizeof *sig);
    if (!sig) {
        report(err, errlen, where, "out of memory");
        return NULL;
    }
    sig->kind = def->kind;
    sig->offset = def->time_offset;
    int rc = def->kind == OCC_SIGNAL_CSV ? load_csv(sig, def, msg, sizeof msg)
                                         : compile_generated(sig, def, msg, sizeof msg);
    if (rc) {
        report(err, errlen, where, msg);
        occ_signal_free(sig);
        return NULL;
    }
    return sig;
}

void occ_signal_eval(const occ_signal *sig, double t, double out[3])
{
    if (isnan(t)) {
        out[0] = out[1] = out[2] = t;
        return;
    }
    t -= sig->offset;
    double periods = sig->repeat > 0 && t > sig->start + sig->repeat ? floor((t - sig->start) / sig->repeat) : 0;
    if (sig->tabulated) {
        table_eval(&sig->tab, t - periods * sig->repeat, out);
        out[0] += periods * sig->drift;
    } else
        closed_form_eval(sig, t, out);
}

const double *occ_signal_lines(const occ_signal *sig, int *n_lines)
{
    int band = sig->kind == OCC_SIGNAL_MULTISINE || sig->kind == OCC_SIGNAL_NOISE;
    if (n_lines)
        *n_lines = band ? sig->s.n : 0;
    return band ? sig->s.freq : NULL;
}

void occ_signal_free(occ_signal *sig)
{
    if (!sig)
        return;
    free(sig->s.freq);
    table_free(&sig->tab);
    free(sig);
}
