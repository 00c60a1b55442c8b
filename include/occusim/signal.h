/* signal.h - scalar input signals: CSV histories and generated signals.
 *
 * A signal is compiled once from its definition and then evaluated at any time without
 * allocation. Evaluation returns the value and its first and second time derivatives, all
 * consistent with each other, so that a prescribed motion, its velocity and its acceleration
 * agree:
 *  - a history given as a position-level quantity is interpolated by a natural C2 cubic
 *    spline through the samples (value, slope and curvature continuous);
 *  - a history given as a velocity is interpolated linearly and integrated once;
 *  - a history given as an acceleration is interpolated linearly and integrated twice
 *    exactly (velocity piecewise quadratic, position piecewise cubic), from rest at zero at
 *    the first sample time;
 *  - generated signals have closed-form derivatives; a generated signal declared as an
 *    acceleration or velocity is sampled every `sample_dt` and integrated as above.
 * Before the first sample a history holds its first value with zero derivatives; after the
 * last sample a position-level history holds its last value with zero derivatives, and an
 * integrated history continues with zero acceleration (constant final velocity). An
 * integrated multisine or noise is sampled over one period and repeats it: its acceleration
 * (or velocity) stays periodic for all t like the closed form, and its position advances each
 * period by its value at the end of the first (integration from rest continued).
 *
 * Units: values are converted to SI on reading by the `units` factor (occ_unit_factor), then
 * multiplied by `scale`. Time is in s after conversion by `time_units`.
 *
 * Errors: occ_signal_create returns NULL and writes a one-line message into err
 * ("FILE:LINE: column 'x' not found", "multisine: f_min must be > 0", ...).
 */
#ifndef OCC_SIGNAL_H
#define OCC_SIGNAL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum occ_signal_kind {
    OCC_SIGNAL_CONSTANT,  /* amplitude */
    OCC_SIGNAL_CSV,       /* history from a CSV file */
    OCC_SIGNAL_STEP,      /* 0 before start, amplitude from start on */
    OCC_SIGNAL_RAMP,      /* 0 before start, linear to amplitude over duration, then held */
    OCC_SIGNAL_HALF_SINE, /* amplitude * sin(pi (t - start) / duration) on [start, start + duration] */
    OCC_SIGNAL_MULTISINE, /* sum of sines on lines k / period, f_min <= f <= f_max */
    OCC_SIGNAL_NOISE      /* band-limited Gaussian-like noise: random-amplitude random-phase multisine */
} occ_signal_kind;

typedef enum occ_signal_quantity {
    OCC_QUANTITY_POSITION,     /* the value itself is the prescribed quantity */
    OCC_QUANTITY_VELOCITY,     /* integrate once */
    OCC_QUANTITY_ACCELERATION  /* integrate twice */
} occ_signal_quantity;

typedef struct occ_signal_def {
    occ_signal_kind kind;
    occ_signal_quantity quantity;
    double scale;        /* multiplies the value after unit conversion; default 1 */
    double time_offset;  /* s: the signal is shifted later by this much, s(t) = raw(t - offset) */
    double sample_dt;    /* s: sampling of generated signals that must be integrated; default 1e-4 */

    /* CSV */
    const char *csv_path;    /* resolved path */
    const char *time_column; /* name, or NULL for the first column */
    const char *column;      /* name, or NULL with column_index */
    int column_index;        /* 0-based, used when column == NULL */
    double units;            /* SI factor of the values (e.g. 9.80665 for g); default 1 */
    double time_units;       /* SI factor of the time column (1e-3 for ms); default 1 */

    /* generated */
    double amplitude;     /* step, ramp, half_sine, constant; multisine/noise: r.m.s. of the sum */
    double start;         /* s */
    double duration;      /* s: ramp rise time, half-sine width */
    double f_min, f_max;  /* Hz: multisine and noise band */
    double period;        /* s: multisine/noise period; line spacing 1/period */
    int n_lines;          /* multisine: number of lines spread log-uniformly over the band
                             (rounded onto the 1/period grid, duplicates removed); 0: every line */
    uint64_t seed;        /* random phases (and amplitudes for noise) */
} occ_signal_def;

/* Fill a definition with the defaults stated above (kind constant, amplitude 0). */
occ_signal_def occ_signal_def_default(void);

typedef struct occ_signal occ_signal;

/* Compile a signal. The CSV file, if any, is read here and not kept open. `where` names the
 * definition for messages (e.g. "scenarios/x.yaml:14"), may be NULL. */
occ_signal *occ_signal_create(const occ_signal_def *def, const char *where,
                              char *err, size_t errlen);

/* out[0] = value, out[1] = first derivative, out[2] = second derivative, at time t (s).
 * No allocation, thread-compatible (the signal is not modified). */
void occ_signal_eval(const occ_signal *sig, double t, double out[3]);

/* The frequencies (Hz) of a multisine or noise signal's lines, for analysis; NULL otherwise. */
const double *occ_signal_lines(const occ_signal *sig, int *n_lines);

void occ_signal_free(occ_signal *sig);

/* SI factor of a unit name: "m" 1, "mm" 1e-3, "cm" 1e-2, "s" 1, "ms" 1e-3, "deg" pi/180,
 * "rad" 1, "g" 9.80665, "m/s", "mm/s", "m/s^2", "mm/s^2", "deg/s", "rad/s", "deg/s^2",
 * "rad/s^2", "N", "kN", "N*m" (also "Nm"); for contact and belt laws "Pa", "kPa", "MPa",
 * "N/m", "N/mm", "kN/m", "N s/m" (also "N*s/m", "Ns/m"), "kN s/m" (also "kN*s/m"), "Pa*s/m",
 * "kPa*s/m"; "1". Returns 0 for an unknown name. The dimension is not checked. */
double occ_unit_factor(const char *name);

#ifdef __cplusplus
}
#endif

#endif
