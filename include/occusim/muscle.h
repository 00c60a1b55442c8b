/* muscle.h - Hill-type musculotendon mechanics: the Millard 2012 equilibrium muscle as in
 * OpenSim 4 (Millard2012EquilibriumMuscle), its quintic-Bezier curve family, activation
 * dynamics, and the proprioceptor laws of SCIENCE.md section 4. docs/muscles.md gives every
 * formula, the OpenSim source each follows, and where this code differs from it.
 *
 * Scope: pure functions of a muscle's parameters and state. Paths are not here: the caller
 * computes the musculotendon (path) length L_MT and its rate from the via points and applies
 * the returned force along the path.
 *
 * Units: SI. Lengths m, velocities m/s (positive = lengthening), forces N (tension positive),
 * angles rad, times s. "Normalised" fibre length is l_M / l_opt; normalised fibre velocity is
 * v_M / (l_opt v_max), so -1 is the maximum shortening velocity; normalised tendon length is
 * l_T / l_s. The curves take and return normalised quantities.
 *
 * Ownership: every type here is a plain value. The caller owns the storage (an occ_muscle is
 * about 32 kB, nearly all of it the four curves' evaluation tables, and holds no pointers, so
 * it can be copied as bytes); nothing is allocated except by occ_muscle_params_read_csv, which
 * allocates only while it runs.
 *
 * Errors are values: functions that can fail return 0 on success or a negative occ_muscle_status
 * and, where they take one, write a one-line message into err (which may be NULL). Nothing here
 * prints or aborts. The per-step functions (curve evaluation, rigid and compliant evaluation,
 * the compliant step, activation, sensors) do not allocate, keep no hidden state, and are
 * deterministic: the same inputs give bit-identical outputs.
 */
#ifndef OCC_MUSCLE_H
#define OCC_MUSCLE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum occ_muscle_status {
    OCC_MUSCLE_OK = 0,
    OCC_MUSCLE_EPARAM = -1,   /* a parameter is out of its valid range (message says which) */
    OCC_MUSCLE_EINPUT = -2,   /* a non-finite input, or a step h <= 0 */
    OCC_MUSCLE_ENOCONV = -3,  /* an iteration did not converge (not seen in the tests) */
    OCC_MUSCLE_ECONFIG = -4,  /* the call does not fit the muscle (compliant call, no damping) */
    OCC_MUSCLE_EIO = -5       /* a file could not be read or parsed */
} occ_muscle_status;

/* ------------------------------------------------------------------------------------------
 * Curves: piecewise quintic Bezier curves in (x, y), C1 at the joins, linear outside
 * [x_lo, x_hi] (value and slope of the end points), as OpenSim's SmoothSegmentedFunction.
 *
 * Evaluation is tabulated (docs/muscles.md 1.1): occ_curve_tabulate (called by the
 * constructors) cuts every Bezier segment, by halving in u, into pieces on which one
 * polynomial of degree 13 in x interpolates the exact value and slope at 7 Chebyshev-Lobatto
 * points (the piece's ends among them, so the table is C1 across pieces too). Every piece is
 * verified at construction against the exact Bezier; the bound, tested over all 72 Mortensen
 * muscles, is |y - y_exact| <= 1e-12 (y range: max - min of the knot values) and
 * |y' - y'_exact| <= 1e-9 max(1, max |knot slope|) (measured: 1e-13 and 1.5e-11), plus, for
 * near-rigid tendons only, the exact path's own tolerance (|y'| and |y''| times
 * 2e-15 max(1, |x|)). A piece that cannot be verified within the table's capacity is
 * evaluated exactly (none for OpenSim's default curves). The table is a plain value inside
 * occ_curve (no pointers): occ_curve is 7.8 kB.
 * ------------------------------------------------------------------------------------------ */
enum {
    OCC_CURVE_MAX_SEGMENTS = 5,
    OCC_CURVE_MAX_PIECES = 48, /* table capacity: the default curves use 14 to 40 */
    OCC_CURVE_DEGREE = 13,     /* of each piece's polynomial */
    OCC_CURVE_GUIDE = 256      /* uniform buckets over [x_lo, x_hi] locating a piece */
};

/* One piece: y(x) = sum_k a[k] t^k, t = (x - xm) ihw in [-1, 1]; ihw NaN: a piece left to the
 * exact path. */
typedef struct occ_curve_piece {
    double xm, ihw, a[OCC_CURVE_DEGREE + 1];
} occ_curve_piece;

typedef struct occ_curve {
    /* what every evaluation reads first, together at the front (one cache line) */
    int n_segments;
    int n_pieces;       /* table pieces in use, 0 .. OCC_CURVE_MAX_PIECES; 0: no table, every
                           evaluation exact (a zero-initialised curve is therefore safe) */
    double x_lo, x_hi;                    /* domain of the Bezier part */
    double y_lo, y_hi, slope_lo, slope_hi; /* the linear extrapolation on either side */
    double guide_scale; /* OCC_CURVE_GUIDE / (x_hi - x_lo) */
    /* the rest of the fast-evaluation table, filled by occ_curve_tabulate */
    int n_exact_pieces; /* of the pieces, those evaluated exactly (failed verification) */
    double domain_area; /* integral over [x_lo, x_hi] */
    unsigned char guide[OCC_CURVE_GUIDE];              /* first piece of each bucket */
    unsigned char piece_segment[OCC_CURVE_MAX_PIECES]; /* segment of each piece; +0x80: exact */
    double piece_start[OCC_CURVE_MAX_PIECES + 1];      /* x where each piece starts; [n] = x_hi */
    double piece_area[OCC_CURVE_MAX_PIECES]; /* integral from x_lo less the antiderivative's value
                                                at the piece's start (see curves.c) */
    double segment_area[OCC_CURVE_MAX_SEGMENTS];       /* integral from x_lo to each segment */
    /* the curve itself */
    double px[OCC_CURVE_MAX_SEGMENTS][6]; /* control points, x, of each segment */
    double py[OCC_CURVE_MAX_SEGMENTS][6]; /* control points, y */
    occ_curve_piece piece[OCC_CURVE_MAX_PIECES];
} occ_curve;

/* Value at x; *dydx (may be NULL) receives the slope. Uses the table (see above) when the
 * curve has one, else the exact solve: 13-17 ns against 50-120 ns. Non-finite x gives
 * NaN; outside [x_lo, x_hi] the straight lines, as the exact path to the bit. */
double occ_curve_eval(const occ_curve *c, double x, double *dydx);

/* The reference: x solved for the Bezier parameter by safeguarded Newton to about 1e-15
 * relative (the table is not used). Non-finite x gives NaN. */
double occ_curve_eval_exact(const occ_curve *c, double x, double *dydx);

/* occ_curve_eval plus the integral of the curve from x_lo to x (negative for x < x_lo) in
 * *integral (may be NULL), from the same table look-up: one call gives a force and its
 * elastic energy. The integral is within 1e-12 (y range) |x - x_lo| + 1e-15 (y range)
 * (x_hi - x_lo) of the exact one (tests). */
double occ_curve_eval_integral(const occ_curve *c, double x, double *dydx, double *integral);

/* Several curves at once: out[i] receives the value and slope of c[i] at x[i] and, when bit i
 * of want_integral is set, the integral from c[i]'s x_lo (else 0); bit-identical to
 * occ_curve_eval_integral. n <= OCC_CURVE_BATCH_MAX (more are ignored). Why: one evaluation
 * is a chain of dependent loads and operations; doing the table look-ups of all first lets
 * the CPU overlap them (the muscle evaluates its three curves this way). */
enum { OCC_CURVE_BATCH_MAX = 4 };
typedef struct occ_curve_value {
    double y, dydx, integral;
} occ_curve_value;
void occ_curve_eval_batch(int n, const occ_curve *const c[], const double x[],
                          unsigned want_integral, occ_curve_value out[]);

/* The integral of the curve from xa to xb, through the table when the curve has one (error as
 * above), else occ_curve_integral_exact. With a force-length curve this is the normalised
 * elastic energy. */
double occ_curve_integral(const occ_curve *c, double xa, double xb);

/* The reference integral (exact for the Bezier part up to rounding: 5-point Gauss-Legendre on
 * each segment integrates y(u) x'(u), a degree-9 polynomial, exactly). */
double occ_curve_integral_exact(const occ_curve *c, double xa, double xb);

/* Build the fast-evaluation table from n_segments, px, py, x_lo, x_hi (the constructors below
 * call it; call it after filling a curve by hand, or set n_pieces to 0 for exact-only
 * evaluation). Deterministic; does not allocate; 0.1-0.3 ms. Returns the number of pieces
 * left to the exact path (n_exact_pieces; 0 for the OpenSim default curves). */
int occ_curve_tabulate(occ_curve *c);

/* The corner element of SegmentedQuinticBezierToolkit: the quintic Bezier from (x0, y0) with
 * slope dydx0 to (x1, y1) with slope dydx1, bending at the intersection (xc, yc) of the two
 * tangents. c is the scaled curviness in [0, 1] (0.1 + 0.8 * curviness in the factory).
 * Control points: P0 = (x0,y0), P1 = P2 = P0 + c (C - P0), P3 = P4 = P5 + c (C - P5),
 * P5 = (x1,y1). Returns OCC_MUSCLE_EPARAM if the tangents do not make a C-shaped corner. */
int occ_bezier_corner(double x0, double y0, double dydx0, double x1, double y1, double dydx1,
                      double c, double px[6], double py[6]);

/* Active force-length (OpenSim ActiveForceLengthCurve). Defaults are OpenSim's class
 * defaults; note that the Millard2012EquilibriumMuscle sets minimum_value to 0 (see
 * occ_muscle_init). The curviness is fixed at 1 in OpenSim and here. */
typedef struct occ_afl_params {
    double min_norm_active_fiber_length; /* 0.4441 (0.47 - 0.0259) */
    double transition_norm_fiber_length; /* 0.73 */
    double max_norm_active_fiber_length; /* 1.8123 */
    double shallow_ascending_slope;      /* 0.8616 */
    double minimum_value;                /* 0.1 */
} occ_afl_params;

/* Force-velocity (OpenSim ForceVelocityCurve, the 4-segment version). */
typedef struct occ_fv_params {
    double concentric_slope_at_vmax;                /* 0 */
    double concentric_slope_near_vmax;              /* 0.25 */
    double isometric_slope;                         /* 5 */
    double eccentric_slope_at_vmax;                 /* 0 */
    double eccentric_slope_near_vmax;               /* 0.15 */
    double max_eccentric_velocity_force_multiplier; /* 1.4 */
    double concentric_curviness;                    /* 0.6 */
    double eccentric_curviness;                     /* 0.9 */
} occ_fv_params;

/* Passive fibre force-length (OpenSim FiberForceLengthCurve). The last three are optional in
 * OpenSim: NaN in all three means "not given", and occ_fpe_params_resolve then applies
 * OpenSim's rule k_low = 0.2, k_iso = 2 / (e1 - e0), curviness = 0.75. Giving some but not all
 * three is an error, as in OpenSim. strain_at_one_norm_force is 0.7 in current OpenSim
 * (opensim-core FiberForceLengthCurve::constructProperties); OpenSim 3.x used 0.6. */
typedef struct occ_fpe_params {
    double strain_at_zero_force;        /* e0, 0 */
    double strain_at_one_norm_force;    /* e1, 0.7 */
    double stiffness_at_low_force;      /* NaN: 0.2 */
    double stiffness_at_one_norm_force; /* NaN: 2 / (e1 - e0) */
    double curviness;                   /* NaN: 0.75 */
} occ_fpe_params;

/* Tendon force-length (OpenSim TendonForceLengthCurve), optional fields as above; when not
 * given: stiffness 1.375 / e0, norm force at toe end 2/3, curviness 0.5. Older OpenSim
 * releases used strain 0.04. */
typedef struct occ_tfl_params {
    double strain_at_one_norm_force;    /* e0, 0.049 */
    double stiffness_at_one_norm_force; /* NaN: 1.375 / e0 */
    double norm_force_at_toe_end;       /* NaN: 2/3 */
    double curviness;                   /* NaN: 0.5 */
} occ_tfl_params;

occ_afl_params occ_afl_params_default(void);
occ_fv_params occ_fv_params_default(void);
occ_fpe_params occ_fpe_params_default(void);
occ_tfl_params occ_tfl_params_default(void);

/* Replace the optional NaN fields by OpenSim's fitted values (see above). */
int occ_fpe_params_resolve(occ_fpe_params *p, char *err, size_t errlen);
int occ_tfl_params_resolve(occ_tfl_params *p, char *err, size_t errlen);

/* Curve construction (SmoothSegmentedFunctionFactory; formulas in docs/muscles.md). The
 * parameters must be resolved (no NaN). Out-of-range parameters give OCC_MUSCLE_EPARAM with
 * the rule that failed. */
int occ_curve_active_force_length(occ_curve *c, const occ_afl_params *p, char *err, size_t errlen);
int occ_curve_force_velocity(occ_curve *c, const occ_fv_params *p, char *err, size_t errlen);
int occ_curve_fiber_force_length(occ_curve *c, const occ_fpe_params *p, char *err, size_t errlen);
int occ_curve_tendon_force_length(occ_curve *c, const occ_tfl_params *p, char *err, size_t errlen);

/* ------------------------------------------------------------------------------------------
 * Muscle parameters and the compiled muscle.
 * ------------------------------------------------------------------------------------------ */
enum { OCC_MUSCLE_NAME_MAX = 64 };

typedef enum occ_activation_model {
    /* da/dt = (u - a) / tau, tau = tau_act while u > a, tau_deact otherwise (SCIENCE.md 3,
     * Zheng et al.). The default. */
    OCC_ACTIVATION_CONSTANT_TAU = 0,
    /* OpenSim MuscleFirstOrderActivationDynamicModel (Thelen 2003 form): tau_act (0.5 + 1.5 a)
     * while u > a, tau_deact / (0.5 + 1.5 a) otherwise. */
    OCC_ACTIVATION_OPENSIM = 1
} occ_activation_model;

typedef struct occ_muscle_params {
    char name[OCC_MUSCLE_NAME_MAX];
    double max_isometric_force;        /* F_max, N */
    double optimal_fiber_length;       /* l_opt, m */
    double tendon_slack_length;        /* l_s, m */
    double pennation_angle_at_optimal; /* alpha_opt, rad, [0, pi/2) */
    double max_contraction_velocity;   /* v_max, l_opt/s; default 10 */
    double fiber_damping;              /* beta, F_max per unit normalised velocity; default 0.1 */
    double activation_time_constant;   /* s; default 0.010 */
    double deactivation_time_constant; /* s; default 0.040 */
    double minimum_activation;         /* a_min; default 0.01 */
    double default_activation;         /* initial activation; default 0.05 (not used here) */
    double default_fiber_length;       /* m, initial fibre length; NaN = l_opt (OpenSim default) */
    double maximum_pennation_angle;    /* rad; default acos(0.1) */
    int ignore_tendon_compliance;      /* 1: rigid tendon; default 0 (compliant) as OpenSim */
    int ignore_activation_dynamics;    /* 1: activation = excitation; default 0 */
    int applies_force;                 /* default 1 */
    occ_activation_model activation_model; /* default OCC_ACTIVATION_CONSTANT_TAU */
    occ_afl_params afl;
    occ_fv_params fv;
    occ_fpe_params fpe;
    occ_tfl_params tfl;
} occ_muscle_params;

/* OpenSim 4 Millard2012EquilibriumMuscle defaults (data/README.md section 1), the curve
 * defaults above, and zero for the four muscle-specific values (F_max, l_opt, l_s, alpha_opt),
 * which the caller must set (F_max, l_opt, l_s zero are rejected by occ_muscle_init). */
occ_muscle_params occ_muscle_params_default(void);

/* A compiled muscle: parameters in use and the four curves. Build with occ_muscle_init. */
typedef struct occ_muscle {
    occ_muscle_params p;  /* the parameters in use (see occ_muscle_init for the adjustments) */
    occ_curve f_al, f_v, f_pe, f_t;
    double height;        /* l_opt sin(alpha_opt), m: the constant fibre thickness */
    double sin_max_pennation;
    double min_fiber_length;              /* m: max(afl.min * l_opt, height / sin(alpha_max)) */
    double min_fiber_length_along_tendon; /* m */
    double inv_velocity_scale;            /* 1 / (l_opt v_max), s/m (cached by occ_muscle_init) */
    double inv_optimal_fiber_length;      /* 1 / l_opt, 1/m (cached) */
} occ_muscle;

/* Validate and compile. As OpenSim's Millard2012EquilibriumMuscle::extendFinalizeFromProperties:
 * fiber_damping below 0.001 is set to 0 (the undamped model); then, in every supported
 * configuration, afl.minimum_value, fv.concentric_slope_at_vmax and fv.eccentric_slope_at_vmax
 * are set to 0 (OpenSim does so for the damped model and for the rigid tendon). The undamped
 * compliant-tendon model (OpenSim's "classic Hill" with the inverse force-velocity curve) is not
 * implemented: a compliant muscle with fiber_damping < 0.001 gives OCC_MUSCLE_ECONFIG. The
 * optional FPE/TFL fields are resolved. Builds the four curve tables: about 0.65 ms. */
int occ_muscle_init(occ_muscle *m, const occ_muscle_params *p, char *err, size_t errlen);

/* As occ_muscle_init, but a curve whose (resolved, adjusted) parameters equal those of the
 * same curve of `like` (a compiled muscle, may be NULL) is copied from it instead of built:
 * the same numbers, without the table fit. A model's muscles mostly share the default curves. */
int occ_muscle_init_like(occ_muscle *m, const occ_muscle_params *p, const occ_muscle *like, char *err,
                         size_t errlen);

/* Pennation angle of a fibre of length l (constant thickness: l sin(alpha) = l_opt sin(alpha_opt),
 * capped at maximum_pennation_angle). */
double occ_muscle_pennation(const occ_muscle *m, double fiber_length);

/* Everything one evaluation computes. Fibre forces are along the fibre; force is along the path. */
typedef struct occ_muscle_out {
    double force;            /* N, musculotendon (tendon) force along the path, >= 0 */
    double dforce_dlength;   /* N/m: partial of force w.r.t. L_MT (state and v_MT, a held) */
    double dforce_dvelocity; /* N s/m: partial w.r.t. v_MT (rigid tendon; 0 for compliant) */
    double activation;       /* a used, clamped to [a_min, 1] */
    double fiber_length;     /* l_M, m (contractile element length: the spindle input) */
    double fiber_velocity;   /* v_M, m/s */
    double norm_fiber_length;   /* l_M / l_opt */
    double norm_fiber_velocity; /* v_M / (l_opt v_max) */
    double pennation;        /* rad */
    double cos_pennation;
    double fiber_length_along_tendon;   /* l_M cos(alpha), m */
    double fiber_velocity_along_tendon; /* d/dt (l_M cos(alpha)), m/s */
    double tendon_length;    /* m */
    double tendon_velocity;  /* m/s */
    double f_al, f_v, f_pe, f_t; /* curve values (f_t: tendon force / F_max) */
    double active_fiber_force;    /* N: F_max a f_al f_v */
    double passive_fiber_force;   /* N: F_max f_pe (elastic, conservative) */
    double damping_fiber_force;   /* N: F_max beta v_norm (after the rigid-tendon saturation) */
    double fiber_force;           /* N: the sum of the three */
    double fiber_potential_energy;  /* J: F_max l_opt * integral of f_pe from 1 + e0 */
    double tendon_potential_energy; /* J: F_max l_s * integral of f_t from 1 (0 for rigid) */
    int clamped;        /* the fibre is at its minimum length and not lengthening: v_M set 0
                           (the fibre forces are then those at v_M = 0) */
    int tendon_slack;   /* rigid tendon: L_MT - l_s is below the shortest fibre along the tendon */
    int saturated;      /* rigid tendon: damping would push, fibre force held at 0 */
} occ_muscle_out;

/* Rigid tendon. l_M from L_MT - l_s with constant-thickness pennation, v_M = v_MT cos(alpha),
 * F = F_max (a f_al f_v + f_pe + beta v_N) cos(alpha), the fibre force not below 0 (OpenSim
 * saturates the damping term). a is clamped to [a_min, 1]. Returns OCC_MUSCLE_EINPUT for a
 * non-finite input (out is then zeroed). Usable for any muscle, whatever
 * ignore_tendon_compliance says. Through the curve tables: about 60 ns a call (docs/muscles.md
 * 1.4 for how it is computed and its bound against the exact curves). */
int occ_muscle_rigid(const occ_muscle *m, double lmt, double vmt, double a, occ_muscle_out *out);

/* Compliant tendon, equilibrium model (Millard 2013, eq. 8): given the state l_M and L_MT,
 * v_MT, a, solve F_max (a f_al f_v(v_N) + f_pe + beta v_N) cos(alpha) = F_max f_t(l_T / l_s) for
 * the fibre velocity (unique: the left side increases strictly with v_N because beta > 0).
 * out->fiber_velocity is dl_M/dt; out->force is the tendon force. l_M below the minimum is
 * clamped, as OpenSim does. Errors: OCC_MUSCLE_EINPUT (non-finite input), OCC_MUSCLE_ECONFIG
 * (fiber_damping 0), OCC_MUSCLE_ENOCONV. The same for the two functions below. */
int occ_muscle_compliant(const occ_muscle *m, double fiber_length, double lmt, double vmt,
                         double a, occ_muscle_out *out);

/* The static equilibrium fibre length (v_M = 0) for L_MT and a: the usual initial state.
 * Bisection-safeguarded Newton on [l_min, the length at which the tendon is slack]. */
int occ_muscle_equilibrium(const occ_muscle *m, double lmt, double a, double *fiber_length);

/* Path and activation at one instant, the input of a compliant step. */
typedef struct occ_mt_input {
    double length;     /* L_MT, m */
    double velocity;   /* dL_MT/dt, m/s */
    double activation; /* a */
} occ_mt_input;

/* Advance the fibre length over one step of h s with the 2-stage, second-order, L-stable
 * SDIRK method of Alexander (gamma = 1 - 1/sqrt(2)); each stage solves its implicit equation by
 * bracketed Newton. Inputs between start and end: L_MT cubic Hermite from the two lengths and
 * velocities (its derivative for v_MT), a linear. *fiber_length is updated; out (may be NULL)
 * receives the evaluation at the end of the step. Stable for the Mortensen muscles at 0.5 ms
 * (their fibre-tendon time constants, l_s (a f_L f_V' + beta) / (l_opt v_max k_T), range from
 * about 0.05 ms, Mylohyoid_Ant at low activation, to 50 ms, Stylohyoid at full activation).
 * Second order for those muscles; for a tendon made nearly rigid (strain at one norm force
 * below about 1e-4) the force is only first order in h (docs/muscles.md). */
int occ_muscle_compliant_step(const occ_muscle *m, double *fiber_length, double h,
                              const occ_mt_input *start, const occ_mt_input *end,
                              occ_muscle_out *out);

/* ------------------------------------------------------------------------------------------
 * Activation dynamics.
 * ------------------------------------------------------------------------------------------ */

/* da/dt for the chosen model, with a clamped to [a_min, 1] and u clamped to [a_min, 1]. */
double occ_activation_derivative(occ_activation_model model, double a, double u, double tau_act,
                                 double tau_deact, double a_min);

/* a after h s of constant excitation u, exact for both models (constant tau:
 * a' = u + (a - u) exp(-h / tau); OpenSim: closed form while deactivating, a scalar monotone
 * Newton solve of the exact implicit solution while activating). u and a are first clamped to
 * [a_min, 1], so the result is in [a_min, 1]. NaN in, NaN out. */
double occ_activation_step(occ_activation_model model, double a, double u, double h,
                           double tau_act, double tau_deact, double a_min);

/* The same with the muscle's own constants and model. */
double occ_muscle_activation_step(const occ_muscle *m, double a, double u, double h);

/* ------------------------------------------------------------------------------------------
 * Proprioceptors (SCIENCE.md section 4).
 * ------------------------------------------------------------------------------------------ */

/* Spindle Ia, simplified from Mileusnic et al. 2006:
 * Ia = G (T / K_sr - (L_sr_N - L_sr_0)), rectified at 0 (a firing rate), T the fibre tension
 * in Mileusnic's force units FU, lengths in units of l_opt (Mileusnic's L0). */
typedef struct occ_spindle_mileusnic {
    double gain;           /* G, (pulses/s) per l_opt */
    double k_sr;           /* K_sr, FU per l_opt */
    double l_sr_threshold; /* L_sr_N, l_opt */
    double l_sr_rest;      /* L_sr_0, l_opt */
} occ_spindle_mileusnic;

/* Mileusnic et al. 2006 Table 1, bag1 fibre: G 20000, K_sr 10.4649, L_sr_N 0.0423,
 * L_sr_0 0.04. (Bag2 and chain use G 10000 with the same sensory region.) What T is for an
 * extrafusal Hill muscle is an occusim assumption, see docs/muscles.md. */
occ_spindle_mileusnic occ_spindle_mileusnic_bag1(void);

double occ_spindle_ia_mileusnic(const occ_spindle_mileusnic *p, double tension);

/* Spindle Ia as contractile-element length error and velocity (Happee's CCR form):
 * kp (l - l_ref) + kv v. Not rectified (a feedback signal). No published defaults: the gains
 * and l_ref are the caller's. */
double occ_spindle_ia_length(double kp, double kv, double fiber_length, double reference_length,
                             double fiber_velocity);

/* Golgi tendon organ Ib: 0 while F / F_MVC < threshold, p F / F_MVC from it on (SCIENCE.md 4;
 * threshold 0.7 there: OCC_GTO_THRESHOLD). p, the maximum fusimotor frequency, has no value in
 * the sources and is the caller's. f_mvc must be > 0. Note the jump of p * threshold at the
 * threshold, as the source states the law. */
#define OCC_GTO_THRESHOLD 0.7
double occ_gto_ib(double force, double f_mvc, double threshold, double p);

/* ------------------------------------------------------------------------------------------
 * Reading data/neck_mortensen2018_hyoid/muscle_params.csv.
 * ------------------------------------------------------------------------------------------ */

/* Read every row of a muscle_params.csv (one muscle a row; columns as in data/README.md
 * section 1) into out[0..max_muscles-1], starting from occ_muscle_params_default() for each.
 * Cells: a number; "default(x)" means the OpenSim default x, read as x;
 * "default(optimal_fiber_length)" is NaN (l_opt); "default" in a curve column keeps the
 * default of occ_muscle_params_default (NaN for the optional curve fields); booleans are
 * true/false or default(true/false). Columns the mechanics do not use (side, path columns,
 * wrap_objects) are ignored; muscle_class must be Millard2012EquilibriumMuscle. Each row is
 * validated with occ_muscle_init. Returns the number of muscles (>= 0), or a negative status
 * with "FILE:LINE: column 'NAME': WHAT" in err. */
int occ_muscle_params_read_csv(const char *path, occ_muscle_params *out, int max_muscles,
                               char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
