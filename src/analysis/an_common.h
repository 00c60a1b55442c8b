/* an_common.h - helpers shared by the signal-processing files of src/analysis (not the
 * rating files): messages, argument checks and second-order digital sections. */
#ifndef OCC_AN_COMMON_H
#define OCC_AN_COMMON_H

#include <stddef.h>

#include "util/errf.h"

#include "occusim/analysis.h"

#define OCC_AN_PI 3.14159265358979323846

/* EINVAL "WHAT: sample I is not finite (V)" for the first non-finite x[i] (x may hold
 * `stride` interleaved values a sample), else 0. */
int occ_an_check_finite(const double *x, int n, int stride, const char *what, char *err,
                        size_t errlen);

/* EINVAL unless dt is finite and > 0. */
int occ_an_check_dt(double dt, const char *what, char *err, size_t errlen);

/* A digital second-order section
 *   y[i] = b0 x[i] + b1 x[i-1] + b2 x[i-2] - a1 y[i-1] - a2 y[i-2]
 * run in direct form I (the state is the last two inputs and outputs, which keeps the
 * very-low-frequency sections of Wf well conditioned). */
typedef struct occ_an_biquad {
    double b0, b1, b2, a1, a2;
} occ_an_biquad;

typedef struct occ_an_biquad_state {
    double x1, x2, y1, y2;
} occ_an_biquad_state;

/* One sample through a section. */
static inline double occ_an_biquad_step(const occ_an_biquad *q, occ_an_biquad_state *s, double x)
{
    double y = q->b0 * x + q->b1 * s->x1 + q->b2 * s->x2 - q->a1 * s->y1 - q->a2 * s->y2;
    s->x2 = s->x1;
    s->x1 = x;
    s->y2 = s->y1;
    s->y1 = y;
    return y;
}

/* The analogue section (n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0) through the bilinear
 * transform s = K (1 - z^-1) / (1 + z^-1) with K = w_p / tan(w_p dt / 2), i.e. pre-warped so
 * that the analogue and digital responses agree exactly at w_p (rad/s, 0 < w_p dt < pi).
 * Returns -1 if the digital denominator degenerates. */
int occ_an_bilinear(const double n[3], const double d[3], double w_p, double dt,
                    occ_an_biquad *out);

/* The complex response of a section at the digital frequency theta = 2 pi f dt. */
void occ_an_biquad_response(const occ_an_biquad *q, double theta, double *re, double *im);

/* Unwraps n phases ph[0], ph[stride], ...: each step is brought into [-pi, pi] by whole
 * turns; non-finite phases are left as they are and skipped. */
void occ_an_unwrap(double *ph, int n, int stride);

/* The samples of one excitation period (*p_len) and the DFT bin of each line (bins[n_freq])
 * for the multisine estimators; EINVAL with the message for a bad definition or a frequency
 * off the line grid. */
int occ_an_multisine_plan(const occ_multisine_def *d, double dt, const double *freqs, int n_freq,
                          int *p_len, int *bins, char *err, size_t errlen);

#endif
