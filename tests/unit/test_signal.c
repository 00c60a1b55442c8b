/* test_signal.c - input signals against closed forms.
 *
 * Histories are written as CSV files into a temporary folder with %.17g, so that the samples
 * read back bit for bit; tests/data/signal/sled_pulse.csv is a small history with a units
 * row. Each check states its tolerance: 1e-12 where the result is exact in real arithmetic
 * (only rounding of O(1) numbers separates it from the closed form), otherwise the error
 * bound of the approximation, quoted next to it. */
#define _POSIX_C_SOURCE 200809L
#include "occusim/signal.h"
#include "util/csv_table.h"

#include "check.h"

#include <float.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

#define PI 3.14159265358979323846

static char tmp_dir[64];

/* ---- helpers ---- */

static const char *tmp_path(const char *name)
{
    static char path[160];
    snprintf(path, sizeof path, "%s/%s", tmp_dir, name);
    return path;
}

/* Write "t,y" columns (n rows) to a file in the temporary folder; returns its path. */
static const char *write_history(const char *name, int n, const double *t, const double *y)
{
    const char *path = tmp_path(name);
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (!f)
        return path;
    fprintf(f, "t,y\n");
    for (int i = 0; i < n; i++)
        fprintf(f, "%.17g,%.17g\n", t[i], y[i]);
    fclose(f);
    return path;
}

static occ_signal *make(const occ_signal_def *d)
{
    char err[512] = "";
    occ_signal *s = occ_signal_create(d, "test", err, sizeof err);
    CHECK(s != NULL);
    if (!s)
        fprintf(stderr, "  occ_signal_create: %s\n", err);
    return s;
}

static occ_signal_def csv_def(const char *path, occ_signal_quantity q)
{
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_CSV;
    d.quantity = q;
    d.csv_path = path;
    return d;
}

/* Creation must fail with a message containing `want`; a failure names the caller's line. */
static void expect_error_at(int line, const occ_signal_def *d, const char *where,
                            const char *want)
{
    char err[512] = "";
    int before = check_failures;
    occ_signal *s = occ_signal_create(d, where, err, sizeof err);
    CHECK(s == NULL);
    CHECK_CONTAINS(err, want);
    if (check_failures != before)
        fprintf(stderr, "  (expect_error called from line %d)\n", line);
    occ_signal_free(s);
}
#define expect_error(d, where, want) expect_error_at(__LINE__, d, where, want)

static void eval(const occ_signal *s, double t, double out[3])
{
    out[0] = out[1] = out[2] = NAN;
    if (s)
        occ_signal_eval(s, t, out);
}

/* Evaluation points spread over [a, b] off any regular grid (golden-ratio sequence). */
static double probe_time(int i, double a, double b)
{
    double f = fmod(0.5 + i * 0.6180339887498949, 1.0);
    return a + (b - a) * f;
}

/* ---- units and defaults ---- */

static void test_units(void)
{
    CHECK(occ_unit_factor("m") == 1 && occ_unit_factor("mm") == 1e-3);
    CHECK(occ_unit_factor("s") == 1 && occ_unit_factor("ms") == 1e-3);
    CHECK(occ_unit_factor("deg") == PI / 180 && occ_unit_factor("rad") == 1);
    CHECK(occ_unit_factor("g") == 9.80665);
    CHECK(occ_unit_factor("m/s") == 1 && occ_unit_factor("mm/s") == 1e-3);
    CHECK(occ_unit_factor("m/s^2") == 1 && occ_unit_factor("mm/s^2") == 1e-3);
    CHECK(occ_unit_factor("deg/s") == PI / 180 && occ_unit_factor("rad/s") == 1);
    CHECK(occ_unit_factor("deg/s^2") == PI / 180 && occ_unit_factor("rad/s^2") == 1);
    CHECK(occ_unit_factor("N") == 1 && occ_unit_factor("kN") == 1e3);
    CHECK(occ_unit_factor("N*m") == 1 && occ_unit_factor("Nm") == 1);
    CHECK(occ_unit_factor("1") == 1);
    CHECK(occ_unit_factor("furlong") == 0 && occ_unit_factor("MM") == 0);
    CHECK(occ_unit_factor("") == 0 && occ_unit_factor(NULL) == 0);

    occ_signal_def d = occ_signal_def_default();
    CHECK(d.kind == OCC_SIGNAL_CONSTANT && d.quantity == OCC_QUANTITY_POSITION);
    CHECK(d.scale == 1 && d.sample_dt == 1e-4 && d.units == 1 && d.time_units == 1);
    CHECK(d.amplitude == 0 && d.time_offset == 0 && d.csv_path == NULL);
    CHECK(d.column == NULL && d.column_index == 1 && d.time_column == NULL);
}

/* ---- position histories: the natural cubic spline ---- */

/* A linear function on uneven knots: the natural spline is that line (m_i = 0 solve the
 * system), value and slope exact, curvature 0, to rounding (1e-12). */
static void test_spline_linear(void)
{
    double t[6] = {0, 0.1, 0.35, 0.4, 0.9, 1.3}, y[6];
    for (int i = 0; i < 6; i++)
        y[i] = 2 - 3 * t[i];
    occ_signal_def d = csv_def(write_history("lin.csv", 6, t, y), OCC_QUANTITY_POSITION);
    occ_signal *s = make(&d);
    for (int i = 0; i < 50; i++) {
        double tt = probe_time(i, 0, 1.3), o[3];
        eval(s, tt, o);
        CHECK_NEAR(o[0], 2 - 3 * tt, 1e-12);
        CHECK_NEAR(o[1], -3, 1e-12);
        CHECK_NEAR(o[2], 0, 1e-12);
    }
    occ_signal_free(s);
}

/* A cubic on uneven knots: the spline interpolates (value at the knots to rounding, 1e-12),
 * is C2 (left and right limits at interior knots agree; the left limit is evaluated one ulp
 * before the knot, so they differ by |derivative| * 1 ulp, far below 1e-9) and natural
 * (curvature 0 at both ends, to rounding of the solve: 1e-9 against curvatures of ~10). */
static void test_spline_cubic(void)
{
    enum { N = 9 };
    double t[N] = {-1, -0.7, -0.2, 0, 0.15, 0.5, 0.55, 1.2, 2}, y[N];
    for (int i = 0; i < N; i++)
        y[i] = 1 + t[i] - 2 * t[i] * t[i] + 0.75 * t[i] * t[i] * t[i];
    occ_signal_def d = csv_def(write_history("cubic.csv", N, t, y), OCC_QUANTITY_POSITION);
    occ_signal *s = make(&d);
    double o[3], l[3];
    for (int i = 0; i < N; i++) {
        eval(s, t[i], o);
        CHECK_NEAR(o[0], y[i], 1e-12);
    }
    for (int i = 1; i < N - 1; i++) {
        eval(s, t[i], o);
        eval(s, nextafter(t[i], -INFINITY), l);
        CHECK_NEAR(l[0], o[0], 1e-9);
        CHECK_NEAR(l[1], o[1], 1e-9);
        CHECK_NEAR(l[2], o[2], 1e-9);
    }
    eval(s, t[0], o);
    CHECK_NEAR(o[2], 0, 1e-9);
    eval(s, t[N - 1], o);
    CHECK_NEAR(o[2], 0, 1e-9);

    /* before the first sample: first value, zero derivatives; after the last: last value */
    eval(s, -5, o);
    CHECK(o[0] == y[0] && o[1] == 0 && o[2] == 0);
    eval(s, 2.0000001, o);
    CHECK(o[0] == y[N - 1] && o[1] == 0 && o[2] == 0);
    occ_signal_free(s);
}

/* sin(w t) over two whole periods sampled at spacing <= h: sin'' = 0 at both ends, so the
 * natural end condition is exact and the Hall-Meyer (1976) bounds for a cubic spline with
 * exact end conditions apply, with h the largest spacing and M4 = max|f''''| = w^4:
 *   |e| <= 5/384 h^4 M4,  |e'| <= 1/24 h^3 M4,  |e''| <= 3/8 h^2 M4.
 * Uniform knots exercise the indexing by division, jittered knots the binary search. */
static void check_sine_spline(int jitter)
{
    enum { N = 1001 };
    static double t[N], y[N];
    const double w = 2 * PI * 2, h0 = 1e-3;
    double h = 0;
    for (int i = 0; i < N; i++) {
        t[i] = i * h0 + (jitter && i > 0 && i < N - 1 ? 0.3 * h0 * sin(1.7 * i) : 0);
        y[i] = sin(w * t[i]);
        if (i > 0 && t[i] - t[i - 1] > h)
            h = t[i] - t[i - 1];
    }
    occ_signal_def d = csv_def(write_history("sine.csv", N, t, y), OCC_QUANTITY_POSITION);
    occ_signal *s = make(&d);
    double m4 = pow(w, 4), e0 = 0, e1 = 0, e2 = 0;
    for (int i = 0; i < 20000; i++) {
        double tt = probe_time(i, 0, 1), o[3];
        eval(s, tt, o);
        e0 = fmax(e0, fabs(o[0] - sin(w * tt)));
        e1 = fmax(e1, fabs(o[1] - w * cos(w * tt)));
        e2 = fmax(e2, fabs(o[2] + w * w * sin(w * tt)));
    }
    CHECK(e0 <= 5.0 / 384 * pow(h, 4) * m4);
    CHECK(e1 <= 1.0 / 24 * pow(h, 3) * m4);
    CHECK(e2 <= 3.0 / 8 * h * h * m4);
    occ_signal_free(s);
}

/* Columns by name and index, units, time_units, scale and time_offset on a linear history
 * (exact, 1e-12): t in ms, value in mm, scale 2, shifted 0.5 s later. */
static void test_spline_columns_units(void)
{
    const char *path = tmp_path("cols.csv");
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (!f)
        return;
    fprintf(f, "a,t_ms,b\n");
    for (int i = 0; i <= 10; i++)
        fprintf(f, "%d,%d,%d\n", 7 * i, 100 * i, 5 - i); /* b = 5 - t_ms / 100 */
    fclose(f);

    occ_signal_def d = csv_def(path, OCC_QUANTITY_POSITION);
    d.time_column = "t_ms";
    d.column = "b";
    d.units = occ_unit_factor("mm");
    d.time_units = occ_unit_factor("ms");
    d.scale = 2;
    d.time_offset = 0.5;
    occ_signal *s = make(&d);
    double o[3];
    eval(s, 0.5 + 0.37, o); /* 0.37 s after the shift = 370 ms: b = 5 - 3.7 mm */
    CHECK_NEAR(o[0], 2e-3 * (5 - 3.7), 1e-12);
    CHECK_NEAR(o[1], 2e-3 * -10, 1e-12); /* db/dt = -1 mm per 100 ms = -10 mm/s */
    eval(s, 0.4, o);                       /* before the shifted first sample */
    CHECK_NEAR(o[0], 2e-3 * 5, 1e-12);
    CHECK(o[1] == 0);
    occ_signal_free(s);

    /* column by index, the first column (a = 7 i) as time: column 1 (t_ms = 100 i) */
    d = csv_def(path, OCC_QUANTITY_POSITION);
    d.column_index = 1;
    s = make(&d);
    eval(s, 35, o); /* a = 35 is row 5: t_ms = 500, slope 100 / 7 */
    CHECK_NEAR(o[0], 500, 1e-12 * 500);
    CHECK_NEAR(o[1], 100.0 / 7, 1e-12 * 100);
    occ_signal_free(s);
}

/* ---- integrated histories ---- */

/* Times of an uneven grid starting at t0 = 0.2. */
static const double uneven_t[7] = {0.2, 0.25, 0.4, 0.45, 0.7, 0.71, 1.0};

/* Constant and linear accelerations are interpolated exactly, so the integrals are the exact
 * quadratic / cubic (1e-12); from rest at t0, before t0 all zero, after the last sample zero
 * acceleration and constant velocity. */
static void test_acceleration_exact(void)
{
    double a[7];
    for (int i = 0; i < 7; i++)
        a[i] = 3;
    occ_signal_def d = csv_def(write_history("a_const.csv", 7, uneven_t, a),
                               OCC_QUANTITY_ACCELERATION);
    occ_signal *s = make(&d);
    double o[3];
    for (int i = 0; i < 40; i++) {
        double tt = probe_time(i, 0.2, 1.0), tau = tt - 0.2;
        eval(s, tt, o);
        CHECK_NEAR(o[0], 1.5 * tau * tau, 1e-12);
        CHECK_NEAR(o[1], 3 * tau, 1e-12);
        CHECK_NEAR(o[2], 3, 1e-12);
    }
    eval(s, 1.5, o);
    CHECK_NEAR(o[0], 1.5 * 0.64 + 2.4 * 0.5, 1e-12);
    CHECK_NEAR(o[1], 2.4, 1e-12);
    CHECK(o[2] == 0);
    eval(s, 0.1, o);
    CHECK(o[0] == 0 && o[1] == 0 && o[2] == 0);
    occ_signal_free(s);

    for (int i = 0; i < 7; i++)
        a[i] = 1 + 2 * (uneven_t[i] - 0.2);
    d = csv_def(write_history("a_lin.csv", 7, uneven_t, a), OCC_QUANTITY_ACCELERATION);
    s = make(&d);
    for (int i = 0; i < 40; i++) {
        double tt = probe_time(i, 0.2, 1.0), tau = tt - 0.2;
        eval(s, tt, o);
        CHECK_NEAR(o[0], tau * tau / 2 + tau * tau * tau / 3, 1e-12);
        CHECK_NEAR(o[1], tau + tau * tau, 1e-12);
        CHECK_NEAR(o[2], 1 + 2 * tau, 1e-12);
    }
    eval(s, 2, o); /* tau_end = 0.8: v = 1.44, x = 0.32 + 0.170666..., then 1 s at 1.44 */
    CHECK_NEAR(o[1], 0.8 + 0.64, 1e-12);
    CHECK_NEAR(o[0], 0.32 + 0.512 / 3 + 1.44, 1e-12);
    CHECK(o[2] == 0);
    occ_signal_free(s);
}

/* A linear velocity integrates to the exact quadratic, position 0 at t0 (1e-12); after the
 * last sample the last velocity continues. */
static void test_velocity_exact(void)
{
    double v[7];
    for (int i = 0; i < 7; i++)
        v[i] = 0.5 + 4 * (uneven_t[i] - 0.2);
    occ_signal_def d = csv_def(write_history("v_lin.csv", 7, uneven_t, v), OCC_QUANTITY_VELOCITY);
    occ_signal *s = make(&d);
    double o[3];
    for (int i = 0; i < 40; i++) {
        double tt = probe_time(i, 0.2, 1.0), tau = tt - 0.2;
        eval(s, tt, o);
        CHECK_NEAR(o[0], 0.5 * tau + 2 * tau * tau, 1e-12);
        CHECK_NEAR(o[1], 0.5 + 4 * tau, 1e-12);
        CHECK_NEAR(o[2], 4, 1e-12);
    }
    eval(s, 1.25, o);
    CHECK_NEAR(o[0], 0.4 + 1.28 + 3.7 * 0.25, 1e-12);
    CHECK_NEAR(o[1], 3.7, 1e-12);
    CHECK(o[2] == 0);
    eval(s, 0, o);
    CHECK(o[0] == 0 && o[1] == 0 && o[2] == 0);
    occ_signal_free(s);
}

/* Samples of A sin(w t) every h, integrated twice from rest: the exact motion is
 * v = A/w (1 - cos w t), x = A t / w - A sin(w t) / w^2. Linear interpolation is off by at
 * most h^2/8 max|a''| = h^2/8 A w^2 =: ea, so |e_v(t)| <= ea t and |e_x(t)| <= ea t^2 / 2. */
static void test_acceleration_sine(void)
{
    enum { N = 2001 };
    static double t[N], a[N];
    const double A = 5, w = 2 * PI * 1.5, h = 1e-3;
    for (int i = 0; i < N; i++) {
        t[i] = i * h;
        a[i] = A * sin(w * t[i]);
    }
    occ_signal_def d = csv_def(write_history("a_sine.csv", N, t, a), OCC_QUANTITY_ACCELERATION);
    occ_signal *s = make(&d);
    const double ea = h * h / 8 * A * w * w;
    int ok_a = 1, ok_v = 1, ok_x = 1;
    for (int i = 0; i < 5000; i++) {
        double tt = probe_time(i, 0, 2), o[3];
        eval(s, tt, o);
        ok_a &= fabs(o[2] - A * sin(w * tt)) <= ea;
        ok_v &= fabs(o[1] - A / w * (1 - cos(w * tt))) <= ea * tt + 1e-12;
        ok_x &= fabs(o[0] - (A * tt / w - A * sin(w * tt) / (w * w))) <= ea * tt * tt / 2 + 1e-12;
    }
    CHECK(ok_a);
    CHECK(ok_v);
    CHECK(ok_x);
    occ_signal_free(s);
}

/* At a knot the velocity history's acceleration is the slope of the interval that starts
 * there, one ulp before it the slope of the interval that ends there. The velocity alternates
 * 0, 1, 0, ... so neighbouring slopes have opposite signs: a wrong interval cannot pass.
 * Knots: 0 a decimal grid ("0.001", not exact multiples of h: indexing by division);
 * 1 the same grid with knots alternately 4e-13 early and late, off the grid by 4e-10 h but
 * within the 1e-9 h uniformity tolerance, so that the division lands one interval off on
 * either side of every knot; 2 an uneven grid (binary search).
 * Tolerance 1e-9 relative: the same divisions in the test as in the library. */
static void check_interval_choice(int layout)
{
    enum { N = 400 };
    static double t[N], v[N];
    char cell[32];
    for (int i = 0; i < N; i++) {
        snprintf(cell, sizeof cell, "%.4f", i * 1e-3 + (layout == 2 ? (i % 3) * 2e-4 : 0));
        t[i] = strtod(cell, NULL);
        if (layout == 1 && i > 0 && i < N - 1)
            t[i] += i % 2 ? 4e-13 : -4e-13;
        v[i] = i % 2;
    }
    occ_signal_def d = csv_def(write_history("alt.csv", N, t, v), OCC_QUANTITY_VELOCITY);
    occ_signal *s = make(&d);
    int ok = 1;
    for (int i = 1; i < N - 1; i++) {
        double o[3], right = (v[i + 1] - v[i]) / (t[i + 1] - t[i]);
        double left = (v[i] - v[i - 1]) / (t[i] - t[i - 1]);
        eval(s, t[i], o);
        ok &= fabs(o[2] - right) <= 1e-9 * fabs(right);
        eval(s, nextafter(t[i], -INFINITY), o);
        ok &= fabs(o[2] - left) <= 1e-9 * fabs(left);
    }
    CHECK(ok);
    occ_signal_free(s);
}

/* The sled pulse in tests/data/signal: time in ms and acceleration in g, as its units row
 * says. A triangle 0 -> 10 g -> 0 over T = 0.1 s with knots on its corners is interpolated
 * exactly: delta-v = 10 g T / 2 and x(T) = delta-v T / 2 (centroid at T / 2), to rounding. */
static void test_sled_pulse_file(void)
{
    const char *path = "tests/data/signal/sled_pulse.csv";
    char err[256] = "";
    occ_csv_table *tab = occ_csv_read(path, err, sizeof err);
    CHECK(tab != NULL && tab->units != NULL);
    if (!tab || !tab->units) {
        fprintf(stderr, "  %s\n", err);
        occ_csv_free(tab);
        return;
    }
    occ_signal_def d = csv_def(path, OCC_QUANTITY_ACCELERATION);
    d.column = "ax";
    d.units = occ_unit_factor(tab->units[occ_csv_column(tab, "ax")]);
    d.time_units = occ_unit_factor(tab->units[0]);
    occ_csv_free(tab);
    occ_signal *s = make(&d);
    const double dv = 10 * 9.80665 * 0.1 / 2;
    double o[3];
    eval(s, 0.1, o);
    CHECK_NEAR(o[1], dv, 1e-12);
    CHECK_NEAR(o[0], dv * 0.05, 1e-12);
    eval(s, 0.05, o);
    CHECK_NEAR(o[2], 10 * 9.80665, 1e-12);
    eval(s, 0.3, o);
    CHECK_NEAR(o[0], dv * 0.05 + dv * 0.2, 1e-12);
    occ_signal_free(s);

    /* by index: column 2 (az) is half of ax */
    d.column = NULL;
    d.column_index = 2;
    s = make(&d);
    eval(s, 0.1, o);
    CHECK_NEAR(o[1], dv / 2, 1e-12);
    occ_signal_free(s);

    d.column = "ay";
    expect_error(&d, "scen.yaml:7",
                 "scen.yaml:7: tests/data/signal/sled_pulse.csv:1: column 'ay' not found");
}

/* ---- generated signals: closed forms ---- */

static void test_pulses(void)
{
    occ_signal_def d = occ_signal_def_default();
    double o[3];
    d.amplitude = 2.5;
    d.scale = 2;
    occ_signal *s = make(&d);
    eval(s, -100, o);
    CHECK(o[0] == 5 && o[1] == 0 && o[2] == 0);
    occ_signal_free(s);

    /* offsets and starts are binary fractions, so t - offset - start is exact */
    d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_STEP;
    d.amplitude = 3;
    d.start = 0.5;
    d.time_offset = 0.25;
    s = make(&d);
    eval(s, nextafter(0.75, 0), o);
    CHECK(o[0] == 0);
    eval(s, 0.75, o);
    CHECK(o[0] == 3 && o[1] == 0 && o[2] == 0);
    eval(s, 9, o);
    CHECK(o[0] == 3);
    occ_signal_free(s);

    d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_RAMP;
    d.amplitude = 4;
    d.start = 0.5;
    d.duration = 0.25;
    s = make(&d);
    eval(s, 0.4, o);
    CHECK(o[0] == 0 && o[1] == 0);
    eval(s, 0.5, o); /* inside from start on: the rising slope */
    CHECK(o[0] == 0 && o[1] == 16);
    eval(s, 0.625, o);
    CHECK_NEAR(o[0], 2, 1e-12);
    CHECK_NEAR(o[1], 16, 1e-12);
    CHECK(o[2] == 0);
    eval(s, 0.75, o);
    CHECK(o[0] == 4 && o[1] == 0);
    eval(s, 3, o);
    CHECK(o[0] == 4 && o[1] == 0);
    occ_signal_free(s);

    d.kind = OCC_SIGNAL_HALF_SINE;
    d.amplitude = 3;
    s = make(&d);
    const double w = PI / 0.25;
    eval(s, 0.625, o);
    CHECK_NEAR(o[0], 3, 1e-12);
    CHECK_NEAR(o[1], 0, 1e-12 * 3 * w);
    CHECK_NEAR(o[2], -3 * w * w, 1e-12 * 3 * w * w);
    eval(s, 0.5, o);
    CHECK(o[0] == 0);
    CHECK_NEAR(o[1], 3 * w, 1e-12 * 3 * w);
    eval(s, 0.5 + 0.25 / 6, o);
    CHECK_NEAR(o[0], 1.5, 1e-12);
    CHECK_NEAR(o[1], 3 * w * cos(PI / 6), 1e-12 * 3 * w);
    eval(s, 0.4, o);
    CHECK(o[0] == 0 && o[1] == 0 && o[2] == 0);
    eval(s, 0.8, o);
    CHECK(o[0] == 0 && o[1] == 0 && o[2] == 0);
    occ_signal_free(s);
}

/* Central differences against the analytic derivatives over [a, b] (no kinks inside):
 * |(f(t+d) - f(t-d)) / 2d - f'| <= d^2/6 M3 + 2 eps M0 / d, and the same one order up, with
 * M_j bounds on |f^(j)| supplied by the caller. */
static void check_fd(const occ_signal *s, double a, double b, const double m[5])
{
    const double dl = 1e-5, eps = DBL_EPSILON;
    double tol1 = dl * dl / 6 * m[3] + 2 * eps * m[0] / dl;
    double tol2 = dl * dl / 6 * m[4] + 2 * eps * m[1] / dl;
    int ok1 = 1, ok2 = 1;
    for (int i = 0; i < 200; i++) {
        double t = probe_time(i, a, b), o[3], p[3], q[3];
        eval(s, t, o);
        eval(s, t + dl, p);
        eval(s, t - dl, q);
        ok1 &= fabs((p[0] - q[0]) / (2 * dl) - o[1]) <= tol1;
        ok2 &= fabs((p[1] - q[1]) / (2 * dl) - o[2]) <= tol2;
    }
    CHECK(ok1);
    CHECK(ok2);
}

static void test_generated_derivatives(void)
{
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_HALF_SINE;
    d.amplitude = 3;
    d.start = 0.1;
    d.duration = 0.2;
    occ_signal *s = make(&d);
    double w = PI / 0.2, m[5];
    for (int j = 0; j < 5; j++)
        m[j] = 3 * pow(w, j);
    check_fd(s, 0.1 + 1e-4, 0.3 - 1e-4, m);
    occ_signal_free(s);

    /* multisine / noise: sum_k A_k w_k^j <= w_max^j sqrt(n sum A_k^2) = w_max^j sqrt(2n) rms */
    for (int kind = 0; kind < 2; kind++) {
        d = occ_signal_def_default();
        d.kind = kind ? OCC_SIGNAL_NOISE : OCC_SIGNAL_MULTISINE;
        d.amplitude = 0.7;
        d.period = 2;
        d.f_min = 0.5;
        d.f_max = 5;
        d.seed = 11;
        s = make(&d);
        int n = 0;
        occ_signal_lines(s, &n);
        CHECK(n == 10);
        for (int j = 0; j < 5; j++)
            m[j] = pow(2 * PI * 5, j) * sqrt(2.0 * n) * 0.7;
        check_fd(s, -3, 7, m);
        occ_signal_free(s);
    }
}

/* ---- multisine and noise ---- */

static int lines_equal(const occ_signal *s, const double *want, int n_want)
{
    int n = -1;
    const double *f = s ? occ_signal_lines(s, &n) : NULL;
    if (!f || n != n_want)
        return 0;
    for (int k = 0; k < n; k++)
        if (fabs(f[k] - want[k]) > 1e-12 * want[k])
            return 0;
    return 1;
}

static void test_lines(void)
{
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_MULTISINE;
    d.amplitude = 1;
    d.period = 2;
    d.f_min = 0.9;
    d.f_max = 3.1;
    occ_signal *s = make(&d);
    CHECK(lines_equal(s, (const double[]){1, 1.5, 2, 2.5, 3}, 5));
    occ_signal_free(s);

    /* band edges on lines are inside */
    d.f_min = 1;
    d.f_max = 3;
    s = make(&d);
    CHECK(lines_equal(s, (const double[]){1, 1.5, 2, 2.5, 3}, 5));
    occ_signal_free(s);

    /* 8 log-uniform targets on [1, 8] Hz, 8^(j/7) = 1, 1.35, 1.81, 2.44, 3.28, 4.42, 5.94, 8,
     * round on the 1 Hz grid to 1, 1, 2, 2, 3, 4, 6, 8; duplicates removed */
    d.period = 1;
    d.f_min = 1;
    d.f_max = 8;
    d.n_lines = 8;
    s = make(&d);
    CHECK(lines_equal(s, (const double[]){1, 2, 3, 4, 6, 8}, 6));
    occ_signal_free(s);

    /* one line: the geometric mean of the band */
    d.f_max = 16;
    d.n_lines = 1;
    s = make(&d);
    CHECK(lines_equal(s, (const double[]){4}, 1));
    occ_signal_free(s);

    /* noise: every line, n_lines ignored */
    d.kind = OCC_SIGNAL_NOISE;
    d.period = 4;
    d.f_min = 0.5;
    d.f_max = 2;
    d.n_lines = 3;
    s = make(&d);
    CHECK(lines_equal(s, (const double[]){0.5, 0.75, 1, 1.25, 1.5, 1.75, 2}, 7));
    occ_signal_free(s);

    /* no lines for other kinds */
    d = occ_signal_def_default();
    s = make(&d);
    int n = 5;
    CHECK(s && occ_signal_lines(s, &n) == NULL && n == 0);
    occ_signal_free(s);
}

/* Line amplitudes of one period sampled N times: |DFT bin k| * 2 / N. */
static void line_amplitudes(const occ_signal *s, double period, int n_samples, int n_bins,
                            double *amp, double *rms)
{
    double sum_sq = 0;
    for (int k = 0; k < n_bins; k++) {
        double re = 0, im = 0;
        for (int i = 0; i < n_samples; i++) {
            double o[3];
            eval(s, i * period / n_samples, o);
            re += o[0] * cos(2 * PI * k * i / n_samples);
            im -= o[0] * sin(2 * PI * k * i / n_samples);
            if (k == 0)
                sum_sq += o[0] * o[0];
        }
        amp[k] = 2 * hypot(re, im) / n_samples;
    }
    *rms = sqrt(sum_sq / n_samples);
}

/* R.m.s. and spectrum over one period from N = 2048 samples: the signal's highest line k_max
 * is well below N/2, so the sampled mean of products of its sines is the integral mean
 * exactly and the DFT bins are the line amplitudes exactly, up to rounding (1e-9 relative
 * for the r.m.s., 1e-9 absolute for amplitudes of O(0.1)). */
static void test_multisine_spectrum(void)
{
    enum { NS = 2048, NB = 220 };
    static double amp[NB];
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_MULTISINE;
    d.amplitude = 1.3;
    d.scale = 0.5;
    d.period = 10;
    d.f_min = 0.1;
    d.f_max = 20;
    d.n_lines = 30;
    d.seed = 42;
    occ_signal *s = make(&d);
    int n = 0;
    const double *f = s ? occ_signal_lines(s, &n) : NULL;
    CHECK(f != NULL && n > 20 && n <= 30);
    if (!f) {
        occ_signal_free(s);
        return;
    }
    double rms;
    line_amplitudes(s, d.period, NS, NB, amp, &rms);
    CHECK_REL(rms, 0.65, 1e-9);
    /* equal amplitudes on exactly the listed lines, nothing elsewhere */
    int ok = 1, j = 0;
    for (int k = 0; k < NB; k++) {
        int on_line = j < n && fabs(f[j] * d.period - k) < 1e-9;
        ok &= fabs(amp[k] - (on_line ? 0.65 * sqrt(2.0 / n) : 0)) <= 1e-9;
        j += on_line;
    }
    CHECK(ok && j == n);
    occ_signal_free(s);

    /* noise: every line, r.m.s. exact; Rayleigh amplitudes spread (coefficient of variation
     * sqrt(4/pi - 1) = 0.52; for 50 lines its sampling s.d. is ~0.06, so [0.3, 0.75]
     * holds for any fair draw, while equal amplitudes would give 0) */
    d.kind = OCC_SIGNAL_NOISE;
    d.period = 5;
    d.f_min = 0.2;
    d.f_max = 10;
    s = make(&d);
    line_amplitudes(s, d.period, NS, 60, amp, &rms);
    CHECK_REL(rms, 0.65, 1e-9);
    double mean = 0, var = 0, off = 0;
    for (int k = 1; k <= 50; k++)
        mean += amp[k] / 50;
    for (int k = 1; k <= 50; k++)
        var += (amp[k] - mean) * (amp[k] - mean) / 49;
    off = fmax(amp[0], fmax(amp[51], amp[59]));
    CHECK(sqrt(var) / mean > 0.3 && sqrt(var) / mean < 0.75);
    CHECK(off <= 1e-9);
    occ_signal_free(s);
}

/* The documented generator: splitmix64 from the seed, phase = 2 pi (x >> 11) 2^-53. Its first
 * two outputs from seed 0 are 0xE220A8397B1DCDAF and 0x6E789E6AA1B965F4 (Vigna's reference
 * implementation). A one-line multisine A sin(w t + phi) gives phi back from the value and
 * slope at t = 0 (1e-12 rad: rounding of sin, cos and atan2); a one-line noise draws its
 * amplitude first and its phase from the second output. */
static double phase_of(const occ_signal *s, double w)
{
    double o[3];
    eval(s, 0, o);
    double phi = atan2(o[0], o[1] / w);
    return phi < 0 ? phi + 2 * PI : phi;
}

static void test_seeds(void)
{
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_MULTISINE;
    d.amplitude = 2;
    d.period = 1;
    d.f_min = 0.9;
    d.f_max = 1.1;
    d.seed = 0;
    occ_signal *s = make(&d);
    double o[3];
    CHECK_NEAR(phase_of(s, 2 * PI), 2 * PI * (double)(0xE220A8397B1DCDAFULL >> 11) * 0x1p-53, 1e-12);
    eval(s, 0, o);
    CHECK_NEAR(hypot(o[0], o[1] / (2 * PI)), 2 * sqrt(2.0), 1e-12);
    occ_signal_free(s);

    d.kind = OCC_SIGNAL_NOISE;
    s = make(&d);
    CHECK_NEAR(phase_of(s, 2 * PI), 2 * PI * (double)(0x6E789E6AA1B965F4ULL >> 11) * 0x1p-53, 1e-12);
    occ_signal_free(s);

    /* same seed: identical bits; another seed: other phases, so other values */
    d.kind = OCC_SIGNAL_MULTISINE;
    d.f_min = 0.5;
    d.f_max = 30;
    d.seed = 1234;
    occ_signal *a = make(&d), *b = make(&d);
    d.seed = 1235;
    occ_signal *c = make(&d);
    int same = 1;
    double diff = 0;
    for (int i = 0; i < 1000; i++) {
        double oa[3], ob[3], oc[3], t = probe_time(i, -1, 3);
        eval(a, t, oa);
        eval(b, t, ob);
        eval(c, t, oc);
        same &= memcmp(oa, ob, sizeof oa) == 0;
        diff = fmax(diff, fabs(oa[0] - oc[0]));
    }
    CHECK(same);
    CHECK(diff > 0.5); /* two independent sums of r.m.s. 2 differ by O(2) somewhere */
    occ_signal_free(a);
    occ_signal_free(b);
    occ_signal_free(c);
}

/* ---- generated signals integrated ---- */

/* A half-sine acceleration A sin(pi u / D) sampled every h: delta-v = 2 A D / pi and
 * x(D) = A D^2 / pi. The sampled integral is the trapezoid rule, off by at most
 * D h^2 / 12 max|a''| (max|a''| = A (pi/D)^2); the position is off by at most
 * D^2 / 2 * h^2 / 8 max|a''| (the velocity error grows at most like t h^2/8 max|a''|). */
static void test_half_sine_integrated(void)
{
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_HALF_SINE;
    d.quantity = OCC_QUANTITY_ACCELERATION;
    d.amplitude = 20;
    d.start = 0.05;
    d.duration = 0.1;
    d.sample_dt = 1e-4;
    d.time_offset = 0.25;
    occ_signal *s = make(&d);
    const double A = 20, D = 0.1, h = 1e-4, a2 = A * (PI / D) * (PI / D);
    const double dv = 2 * A * D / PI, xd = A * D * D / PI;
    const double ev = D * h * h / 12 * a2, ex = D * D / 2 * h * h / 8 * a2;
    double o[3];
    eval(s, 0.25 + 0.05 + 0.1, o);
    CHECK_NEAR(o[1], dv, ev);
    CHECK_NEAR(o[0], xd, ex);
    eval(s, 0.25 + 0.05 + 0.1 + 0.3, o);
    CHECK_NEAR(o[1], dv, ev);
    CHECK_NEAR(o[0], xd + 0.3 * dv, ex + 0.3 * ev);
    CHECK(o[2] == 0);
    eval(s, 0.25 + 0.05 + 0.025, o); /* interpolation error <= h^2/8 max|a''| */
    CHECK_NEAR(o[2], A * sin(PI / 4), h * h / 8 * a2);
    eval(s, 0.25 + 0.049, o);
    CHECK(o[0] == 0 && o[1] == 0 && o[2] == 0);
    occ_signal_free(s);
}

/* Steps and ramps whose corners are on the sampling grid are interpolated exactly: the
 * integrals are exact to rounding (1e-12). sample_dt = 0.03 does not divide 0.5: the grid is
 * 17 steps of 0.5/17 and still ends on the horizon. */
static void test_pulses_integrated(void)
{
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_STEP;
    d.quantity = OCC_QUANTITY_VELOCITY;
    d.amplitude = 2;
    d.start = 0.1;
    d.duration = 0.5;
    d.sample_dt = 0.03;
    occ_signal *s = make(&d);
    double o[3];
    for (int i = 0; i < 30; i++) {
        double t = probe_time(i, 0.1, 1.5);
        eval(s, t, o);
        CHECK_NEAR(o[0], 2 * (t - 0.1), 1e-12);
        CHECK_NEAR(o[1], 2, 1e-12);
        CHECK_NEAR(o[2], 0, 1e-12);
    }
    eval(s, 0.05, o);
    CHECK(o[0] == 0 && o[1] == 0);
    occ_signal_free(s);

    /* as an acceleration: constant over the horizon, then coasting */
    d.quantity = OCC_QUANTITY_ACCELERATION;
    s = make(&d);
    eval(s, 0.35, o);
    CHECK_NEAR(o[0], 0.0625, 1e-12);
    CHECK_NEAR(o[1], 0.5, 1e-12);
    CHECK_NEAR(o[2], 2, 1e-12);
    eval(s, 1.1, o);
    CHECK_NEAR(o[0], 0.25 + 1.0 * 0.5, 1e-12);
    CHECK_NEAR(o[1], 1, 1e-12);
    CHECK(o[2] == 0);
    occ_signal_free(s);

    /* a ramp as a velocity: 3 m/s reached after 0.4 s, then held */
    d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_RAMP;
    d.quantity = OCC_QUANTITY_VELOCITY;
    d.amplitude = 3;
    d.duration = 0.4;
    d.sample_dt = 1e-2;
    s = make(&d);
    eval(s, 0.3, o);
    CHECK_NEAR(o[0], 3 * 0.09 / 0.8, 1e-12);
    CHECK_NEAR(o[1], 2.25, 1e-12);
    CHECK_NEAR(o[2], 7.5, 1e-12);
    eval(s, 1.4, o);
    CHECK_NEAR(o[0], 0.6 + 3, 1e-12);
    CHECK_NEAR(o[1], 3, 1e-12);
    occ_signal_free(s);
}

/* A multisine acceleration sampled over one period (from start) and integrated: at the knots
 * the acceleration is the closed form (1e-12 relative to the bound on the sum); the sampled
 * integral over a whole period of a zero-mean trigonometric polynomial with k_max far below
 * the sample count is exactly 0 (trapezoid rule), so the velocity after a period is 0 up to
 * rounding of the 20000-term sum (1e-10 against increments of ~1e-4), and the period repeats
 * after it. Same for noise as a velocity. */
static void test_band_integrated(void)
{
    for (int kind = 0; kind < 2; kind++) {
        occ_signal_def d = occ_signal_def_default();
        d.kind = kind ? OCC_SIGNAL_NOISE : OCC_SIGNAL_MULTISINE;
        d.amplitude = 1.5;
        d.period = 2;
        d.f_min = 0.5;
        d.f_max = 10;
        d.seed = 7;
        d.start = 0.5;
        occ_signal *p = make(&d);
        d.quantity = kind ? OCC_QUANTITY_VELOCITY : OCC_QUANTITY_ACCELERATION;
        occ_signal *s = make(&d);
        int n = 0;
        occ_signal_lines(s, &n);
        CHECK(n == 20);
        int order = kind ? 1 : 2, ok = 1;
        double bound = sqrt(2.0 * n) * 1.5;
        for (int i = 0; i <= 20000; i += 37) {
            double t = 0.5 + i * 1e-4, o[3], q[3];
            eval(s, t, o);
            eval(p, t, q);
            ok &= fabs(o[order] - q[0]) <= 1e-12 * bound;
        }
        CHECK(ok);
        double o[3];
        eval(s, 2.5, o);
        if (kind == 0) CHECK_NEAR(o[1], 0, 1e-10);
        /* the period repeats: the integrated quantity is the closed form again two periods on
         * (same knot phases; 1e-12 relative to the bound, the time reduction rounds at 1e-16),
         * the velocity of the acceleration too, and the position advances by its value at the
         * end of the first period each period (1e-12 against positions of ~1e-2) */
        double x_end = o[0];
        ok = 1;
        for (int i = 0; i <= 20000; i += 37) {
            double t = 0.5 + i * 1e-4, a[3], b[3], q[3];
            eval(s, t, a);
            eval(s, t + 2 * d.period, b);
            eval(p, t + 2 * d.period, q);
            ok &= fabs(b[order] - q[0]) <= 1e-12 * bound;
            ok &= fabs(b[0] - a[0] - 2 * x_end) <= 1e-12 && (kind == 1 || fabs(b[1] - a[1]) <= 1e-12);
        }
        CHECK(ok);
        eval(s, 0.4, o);
        CHECK(o[0] == 0 && o[1] == 0 && o[2] == 0);
        occ_signal_free(s);
        occ_signal_free(p);
    }
}

/* ---- errors ---- */

static void test_def_errors(void)
{
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_RAMP;
    d.amplitude = 1;
    expect_error(&d, "scen.yaml:14", "scen.yaml:14: ramp: duration must be > 0");
    expect_error(&d, NULL, "ramp: duration must be > 0 (got 0)");
    d.kind = OCC_SIGNAL_HALF_SINE;
    d.duration = -1;
    expect_error(&d, "s.yaml:2", "s.yaml:2: half_sine: duration must be > 0 (got -1)");
    d.duration = INFINITY;
    expect_error(&d, "s.yaml:2", "s.yaml:2: half_sine: duration must be > 0 (got inf)");
    d.duration = 1;
    d.amplitude = NAN;
    expect_error(&d, "s.yaml:3", "s.yaml:3: half_sine: amplitude is not finite");
    d.amplitude = 1;
    d.start = -INFINITY;
    expect_error(&d, "s.yaml:3", "half_sine: start is not finite");
    d.start = 0;
    d.scale = NAN;
    expect_error(&d, "s.yaml:3", "half_sine: scale is not finite");
    d.scale = 1;
    d.time_offset = INFINITY;
    expect_error(&d, "s.yaml:3", "half_sine: time_offset is not finite");

    d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_MULTISINE;
    d.amplitude = 1;
    d.period = 1;
    d.f_min = 0;
    d.f_max = 5;
    expect_error(&d, "m.yaml:4", "m.yaml:4: multisine: f_min must be > 0");
    d.f_min = 5;
    expect_error(&d, "m.yaml:4", "m.yaml:4: multisine: f_max must be > f_min (got 5 <= 5)");
    d.f_min = 1;
    d.f_max = NAN;
    expect_error(&d, "m.yaml:4", "multisine: f_max is not finite");
    d.f_max = 5;
    d.period = 0;
    expect_error(&d, "m.yaml:4", "m.yaml:4: multisine: period must be > 0");
    d.period = 1;
    d.f_min = 1.2;
    d.f_max = 1.8;
    expect_error(&d, "m.yaml:4", "m.yaml:4: multisine: no line k/period in [f_min, f_max]");
    d.kind = OCC_SIGNAL_NOISE;
    expect_error(&d, "m.yaml:4", "m.yaml:4: noise: no line k/period");
    d.kind = OCC_SIGNAL_MULTISINE;
    d.f_max = 5;
    d.n_lines = -2;
    expect_error(&d, "m.yaml:4", "multisine: n_lines must be in [0, 1000000] (got -2)");
    d.n_lines = 0;
    d.amplitude = -1;
    expect_error(&d, "m.yaml:4", "multisine: amplitude (r.m.s.) must be >= 0");
    d.amplitude = 1;
    d.f_min = 1;
    d.f_max = 1e7;
    expect_error(&d, "m.yaml:4", "multisine: 10000000 lines in the band (at most 1000000)");

    /* integrated generated signals */
    d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_HALF_SINE;
    d.quantity = OCC_QUANTITY_ACCELERATION;
    d.amplitude = 1;
    d.duration = 0.1;
    d.sample_dt = 0;
    expect_error(&d, "h.yaml:5", "h.yaml:5: half_sine: sample_dt must be > 0 (got 0)");
    d.sample_dt = 1e-9;
    expect_error(&d, "h.yaml:5", "half_sine: 0.1 s sampled every 1e-09 s needs");
    d.kind = OCC_SIGNAL_STEP;
    d.duration = 0;
    d.sample_dt = 1e-4;
    expect_error(&d, "h.yaml:6", "h.yaml:6: step: duration must be > 0 (got 0): it is the sampled");
    d.kind = OCC_SIGNAL_CONSTANT;
    expect_error(&d, "h.yaml:6", "constant: duration must be > 0");
    d.quantity = (occ_signal_quantity)7;
    expect_error(&d, "h.yaml:6", "h.yaml:6: constant: unknown quantity 7");
    d.kind = (occ_signal_kind)99;
    expect_error(&d, "h.yaml:6", "h.yaml:6: unknown signal kind 99");
    expect_error(NULL, "h.yaml:6", "h.yaml:6: no signal definition");

    /* a NULL err buffer is allowed */
    CHECK(occ_signal_create(&d, NULL, NULL, 0) == NULL);
}

static void test_csv_errors(void)
{
    double t[4] = {0, 0.1, 0.2, 0.3}, y[4] = {1, 2, 3, 4};
    const char *path = write_history("ok.csv", 4, t, y);
    char want[512], p[160];
    snprintf(p, sizeof p, "%s", path);

    occ_signal_def d = csv_def(p, OCC_QUANTITY_POSITION);
    d.column = "nope";
    snprintf(want, sizeof want, "c.yaml:9: %s:1: column 'nope' not found", p);
    expect_error(&d, "c.yaml:9", want);
    d.column = NULL;
    d.time_column = "time";
    snprintf(want, sizeof want, "%s:1: column 'time' not found", p);
    expect_error(&d, "c.yaml:9", want);
    d.time_column = NULL;
    d.column_index = 2;
    snprintf(want, sizeof want, "%s:1: column index 2 out of range (2 columns)", p);
    expect_error(&d, "c.yaml:9", want);
    d.column_index = -1;
    expect_error(&d, "c.yaml:9", "c.yaml:9: csv: column_index must be >= 0 (got -1)");
    d.column_index = 1;
    d.units = 0;
    expect_error(&d, "c.yaml:9", "c.yaml:9: csv: units must be non-zero");
    d.units = NAN;
    expect_error(&d, "c.yaml:9", "csv: units is not finite");
    d.units = 1;
    d.time_units = 0;
    expect_error(&d, "c.yaml:9", "c.yaml:9: csv: time_units must be > 0");
    d.time_units = 1;
    d.csv_path = NULL;
    expect_error(&d, "c.yaml:9", "c.yaml:9: csv: no file given");

    /* times not strictly increasing: the line of the offending row */
    double tb[4] = {0, 0.1, 0.1, 0.3};
    path = write_history("dup.csv", 4, tb, y);
    snprintf(p, sizeof p, "%s", path);
    d.csv_path = p;
    snprintf(want, sizeof want, "c.yaml:9: %s:4: time 0.10000000000000001 is not after the "
             "previous time 0.10000000000000001 (line 3)", p);
    expect_error(&d, "c.yaml:9", want);

    /* one row is not a history */
    path = write_history("one.csv", 1, t, y);
    snprintf(p, sizeof p, "%s", path);
    snprintf(want, sizeof want, "%s:2: a history needs at least 2 data rows", p);
    expect_error(&d, "c.yaml:9", want);

    /* reader errors come through with the where prefix */
    snprintf(p, sizeof p, "%s", tmp_path("bad.csv"));
    FILE *f = fopen(p, "w");
    CHECK(f != NULL);
    if (f) {
        fputs("t,y\n0,1\n0.1,abc\n", f);
        fclose(f);
    }
    snprintf(want, sizeof want, "c.yaml:9: %s:3: 'abc' is not a number (column 'y')", p);
    expect_error(&d, "c.yaml:9", want);
    remove(p);
    snprintf(p, sizeof p, "%s", tmp_path("absent.csv"));
    snprintf(want, sizeof want, "c.yaml:9: %s: cannot open", p);
    expect_error(&d, "c.yaml:9", want);

    /* overflow on conversion */
    double big[2] = {1e300, 2e300};
    path = write_history("big.csv", 2, t, big);
    snprintf(p, sizeof p, "%s", path);
    d.units = 1e10;
    snprintf(want, sizeof want, "%s:2: value overflows after unit conversion", p);
    expect_error(&d, "c.yaml:9", want);
}

static void test_nan_time(void)
{
    occ_signal_def d = occ_signal_def_default();
    d.kind = OCC_SIGNAL_STEP;
    d.quantity = OCC_QUANTITY_VELOCITY;
    d.amplitude = 1;
    d.duration = 1;
    occ_signal *s = make(&d);
    double o[3];
    eval(s, NAN, o);
    CHECK(isnan(o[0]) && isnan(o[1]) && isnan(o[2]));
    occ_signal_free(s);
}

static void remove_tmp(const char *name)
{
    remove(tmp_path(name));
}

int main(void)
{
    strcpy(tmp_dir, "/tmp/occ_test_signal_XXXXXX");
    if (!mkdtemp(tmp_dir)) {
        fprintf(stderr, "test_signal: cannot create a temporary folder\n");
        return 1;
    }
    test_units();
    test_spline_linear();
    test_spline_cubic();
    check_sine_spline(0);
    check_sine_spline(1);
    test_spline_columns_units();
    test_acceleration_exact();
    test_velocity_exact();
    test_acceleration_sine();
    check_interval_choice(0);
    check_interval_choice(1);
    check_interval_choice(2);
    test_sled_pulse_file();
    test_pulses();
    test_generated_derivatives();
    test_lines();
    test_multisine_spectrum();
    test_seeds();
    test_half_sine_integrated();
    test_pulses_integrated();
    test_band_integrated();
    test_def_errors();
    test_csv_errors();
    test_nan_time();

    static const char *files[] = {"lin.csv", "cubic.csv", "sine.csv", "cols.csv", "a_const.csv",
                                  "a_lin.csv", "v_lin.csv", "a_sine.csv", "alt.csv", "ok.csv",
                                  "dup.csv", "one.csv", "big.csv"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        remove_tmp(files[i]);
    rmdir(tmp_dir);
    return check_report("test_signal");
}
