/* control.h - neuromuscular controllers that keep the occupant upright (SCIENCE.md 5).
 *
 * A controller set is built once for a model and a data (after the posture is applied and the
 * drivers are bound) from a list of controller definitions. occ_controller_step(set, model,
 * data) is then called before every occ_step, settling included: it reads the sensors and the
 * state at the current time t, pushes the feedback signals through each loop's delay line and
 * writes the muscle excitations for the step [t, t + h] (occ_data_set_excitation) and the
 * joint torques of torque controllers (applied by a force producer the set registers).
 *
 * Controllers (docs/controllers.md gives every formula, unit, default and source):
 *   OCC_CTRL_POSTURAL  constant postural activation that balances the initial posture, plus
 *                      cocontraction (the "start in balance" pattern)
 *   OCC_CTRL_REFLEX    Wochner et al. 2022 stretch reflex: per muscle on/off on CE strain
 *   OCC_CTRL_LAMBDA    Wochner et al. 2022 lambda controller u = kp / l_opt (l_CE - lambda)
 *   OCC_CTRL_PUTRA     Putra et al. 2019 PID: head angle (APF) and muscle length (MLF) feedback
 *   OCC_CTRL_ZHENG     Zheng et al.: vestibular (canal G_s, otolith G_o) and proprioceptive
 *                      (spindle Ia, GTO Ib) loops
 *   OCC_CTRL_HAPPEE    Happee et al. 2017/2019: VCR (canal-filtered head velocity, head angle,
 *                      head linear acceleration) through synergies, CCR per muscle,
 *                      cocontraction and postural activation
 *   OCC_CTRL_LUMBAR    van Drunen et al. one-pivot lumbar torque controller at a named joint
 *
 * Combination: the excitations of all muscle controllers of a set add; the sum is clamped to
 * [a_min, 1] per muscle and written once per step. Torques of torque controllers add.
 *
 * Synergies (spatial tuning): each muscle controller that needs them computes, at creation and
 * at the initial posture, the moment-arm matrix of every muscle about world x, y, z summed over
 * every joint between the head and the base body (the generalised force of the muscle in the
 * coordinated mode in which every joint of the chain turns by the same angle), times the
 * muscle's active force per unit activation at its initial length (F_max f_AL(l) cos(alpha);
 * F_max at l_opt). For each of the six directions (flexion -z, extension +z, right bending +x,
 * left bending -x, left twist +y, right twist -y) the pattern is the non-negative activation
 * of least sum of squares that gives a unit moment (1 N m) in that direction and zero about
 * the other two axes, solved with NLopt's SLSQP and polished by one exact KKT solve on the
 * identified active set (occ_synergy_info reports the KKT residuals).
 *
 * Ownership: the set borrows the model and the data (both must outlive it) and owns
 * everything else. It registers one force producer on the data when a torque controller is
 * present: free the set only after the data's last step (or together with it).
 * Errors are values: creation returns NULL with "controller 'NAME': message" in err; step
 * returns non-zero with the message in occ_controller_set_error(). Nothing prints or aborts.
 * occ_controller_step does not allocate and is deterministic.
 * Units: SI (m, s, rad, N, N m) unless a field says otherwise.
 */
#ifndef OCC_CONTROL_H
#define OCC_CONTROL_H

#include <stddef.h>

#include "occusim/model.h"
#include "occusim/neuro.h"
#include "occusim/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { OCC_CTRL_NAME_MAX = 64 };

typedef enum occ_controller_kind {
    OCC_CTRL_POSTURAL = 0,
    OCC_CTRL_REFLEX,
    OCC_CTRL_LAMBDA,
    OCC_CTRL_PUTRA,
    OCC_CTRL_ZHENG,
    OCC_CTRL_HAPPEE,
    OCC_CTRL_LUMBAR
} occ_controller_kind;

/* The six control directions of the synergies, in the order of occ_synergy_info.pattern. */
typedef enum occ_direction {
    OCC_DIR_FLEXION = 0,   /* -z */
    OCC_DIR_EXTENSION,     /* +z */
    OCC_DIR_RIGHT_BEND,    /* +x: superior turns to the right */
    OCC_DIR_LEFT_BEND,     /* -x */
    OCC_DIR_LEFT_TWIST,    /* +y: the face turns to the left */
    OCC_DIR_RIGHT_TWIST,   /* -y */
    OCC_DIR_COUNT
} occ_direction;

/* Head translation directions of the translation synergies (Happee's "flexion and extension,
 * each for rotation and for translation"), in the order of occ_synergy_info.translation.
 * World axes; the head point is the head's CG (the model point head_cg, else the COM). */
typedef enum occ_translation_direction {
    OCC_TDIR_FORWARD = 0, /* +x: the head moves anteriorly without rotating (protraction) */
    OCC_TDIR_BACKWARD,    /* -x: retraction */
    OCC_TDIR_RIGHT,       /* +z */
    OCC_TDIR_LEFT,        /* -z */
    OCC_TDIR_COUNT
} occ_translation_direction;

/* Which bodies the synergies and the head-angle sensors refer to. */
typedef struct occ_chain_def {
    char head[OCC_CTRL_NAME_MAX]; /* default "head" */
    char base[OCC_CTRL_NAME_MAX]; /* default "": the model's root body (T1 in neck_m50) */
} occ_chain_def;

/* Baseline activity that any muscle controller can add to its feedback. */
typedef enum occ_postural_mode {
    OCC_POSTURAL_NONE = 0,
    /* per-joint balance: the activation in [a_min, 1] of least sum of squares for which the
     * muscles (active and passive force at the initial lengths), gravity and the passive
     * joint laws are in static equilibrium at every joint of the chain, about x, y and z */
    OCC_POSTURAL_BALANCE,
    /* the 3-axis synergy version: least-squares a >= 0 whose chain-mode moment cancels the
     * chain-mode gravity moment (ignores the passive forces and the per-joint distribution) */
    OCC_POSTURAL_SYNERGY
} occ_postural_mode;

typedef struct occ_baseline_def {
    occ_postural_mode postural;
    /* cocontraction level c (fraction of full activation, mean over the muscles): c times the
     * zero-moment pattern closest to uniform activation (min ||a - 1||^2, chain moment 0,
     * a >= 0). Happee: at most 0.01 in natural conditions (SCIENCE.md 5a). */
    double cocontraction;
} occ_baseline_def;

/* Wochner et al. 2022 stretch reflex (SCIENCE.md 5d): strain e = (l_CE - l_ref) / l_ref with
 * l_ref the CE length at the end of settling (the first step at t >= 0; the reflex is off
 * before it). The rule runs every step on the strain delayed by `delay`:
 * e > threshold: u = 1; else e > 0 and u was 1: u stays 1; else u = 0. */
typedef struct occ_reflex_def {
    double threshold; /* w, 1; default 0.05 (5 % fitted best; published range 0.01-0.10) */
    double delay;     /* tau, s; default 0.025 */
    double on_level;  /* u when on, 1; default 1 (as published) */
} occ_reflex_def;

/* Wochner et al. 2022 lambda controller: u = kp / l_opt (l_CE(t - delay) - lambda), clamped to
 * [0, 1], lambda = lambda_scale * l_ref (l_ref as for the reflex, but captured at creation when
 * reference_at_creation is set). */
typedef struct occ_lambda_def {
    double kp;           /* 1 (per unit of l_opt); default 2 (ASSUMED: not in SCIENCE.md) */
    double lambda_scale; /* 1; default 1: the reference posture is the desired one */
    double delay;        /* s; default 0.025 (as the reflex) */
    int reference_at_creation; /* 1: lambda from the lengths at creation; default 0 (settled) */
} occ_lambda_def;

/* Putra et al. 2019 PID controllers, published gains converted to SI and fractions:
 *   APF KP 0.60 %/rad = 0.006 1/rad; KD 412.62 %/(rad/ms) = 4.1262 per (rad/ms)
 *       = 4.1262e-3 s/rad; delay 15 ms. Input: head angle in the sagittal plane, the angle of
 *       the vector from the base (T1) origin to the head CG about +z relative to its initial
 *       direction (extension positive). Output through the flexion/extension synergy
 *       patterns normalised to a maximum of 1 ("spatial tuning").
 *   MLF KP 0.45 %/mm = 4.5 1/m; KD 6.71 %/(mm/ms) = 0.0671 s/m; delay 53.21 ms. Input: each
 *       muscle's path length minus its initial length; output to that muscle, only when
 *       positive (a stretched muscle contracts).
 * Integral gains default 0 (as published). The excitation then passes through the muscles'
 * activation dynamics (linear, so the order "activation dynamics, then spatial tuning" of the
 * source is the same up to the clamping). */
typedef struct occ_putra_def {
    int apf, mlf;                 /* loops on; default 1, 1 */
    double apf_kp, apf_kd, apf_ki; /* 1/rad, s/rad, 1/(rad s) */
    double apf_delay;             /* s */
    double mlf_kp, mlf_kd, mlf_ki; /* 1/m, s/m, 1/(m s) */
    double mlf_delay;             /* s */
    char head_point[OCC_CTRL_NAME_MAX]; /* named model point at the head CG; default "head_cg";
                                           absent from the model: the head body's COM */
} occ_putra_def;

/* Zheng et al. vestibular and proprioceptive loops (docs/controllers.md). Per world axis, the
 * vestibular moment command is
 *   M = -(G_s * canal_scale * w_hat + G_o * otolith_scale * tilt)   (N m, through the synergies)
 * with w_hat the canal afferent / mid-band gain (rad/s) and tilt the head tilt sensed from the
 * otolith afferents (rad; the otolith-filtered specific force, occ_tilt_from_gia). G_s, G_o are
 * the published dimensionless sensitivities; the two scales turning them into moments are not
 * published (ASSUMED). Per muscle, the proprioceptive signal is ia_gain * (l_CE - l_CE,0) (m,
 * the spindle's length-error form) - ib_gain * GTO Ib (occ_gto_ib; inhibitory on its own
 * muscle). Excitation update (the source's "previous excitation combined with the delayed
 * feedback"), s the delayed feedback per muscle:
 *   v_k = clamp(v_{k-1} + (h / integration_time) * s, -1, 1),  u_k = v_k + proportional * s. */
typedef struct occ_zheng_def {
    double G_s, G_o;         /* 1; default 0.65, 0.65 (sitting; prone 0.98, supine 1.1, 15 g 2.4) */
    double canal_scale;      /* N m s/rad; default 1 (ASSUMED) */
    double otolith_scale;    /* N m/rad; default 10 (ASSUMED) */
    double delay;            /* s; default 0.013 */
    double ia_gain;          /* 1/m on the CE length error; default 20 (ASSUMED, as the CCR) */
    double ib_gain;          /* 1 per (spikes/s); default 0.001 (ASSUMED) */
    double gto_p;            /* GTO maximum frequency p, spikes/s; default 100 (ASSUMED) */
    double integration_time; /* s; default 10 (ASSUMED: 0.5-2 s drift supine, tests/control) */
    double proportional;     /* 1; default 1 (ASSUMED) */
} occ_zheng_def;

/* Zheng et al.'s published sensitivity (G_s = G_o) for a condition: "sitting" 0.65, "prone"
 * 0.98, "supine" 1.1, "frontal_2g" and "frontal_3g" 0.65, "frontal_8g" 1.2, "frontal_15g" 2.4
 * (SCIENCE.md 5b). 0, or -1 for an unknown (or NULL) condition. */
int occ_zheng_sensitivity(const char *condition, double *G);

/* Happee et al. neck control. Index 0: anterior-posterior (pitch, about z), 1: lateral (roll,
 * about x), 2: twist (about y). VCR moment command per axis (N m), through the synergies:
 *   M = -(G_sc * w_canal + G_ton * theta + G_phas * a_lin) delayed by tau_vcr,
 * w_canal the canal-filtered head angular velocity (rad/s, occ_vestibular, regular
 * afferents), theta the head rotation in space from its initial orientation (rad, world
 * axes), a_lin the head CG linear acceleration component that the axis opposes (x for AP,
 * z for lateral, none for twist). CCR per muscle: u = kp e + kv de/dt delayed by tau_ccr,
 * e = l_CE - l_CE,0 (m) with l_CE,0 the CE length at creation (the posture to hold); signed
 * (a shortened muscle relaxes below its baseline). The error is absolute, not per l_opt: per
 * l_opt the short hyoid muscles get loop gains the delay makes unstable. No published numbers are in SCIENCE.md: every default is an ASSUMPTION chosen to
 * hold the neck_m50 neck upright (docs/controllers.md, tests/control/test_happee.c). */
typedef struct occ_happee_def {
    double G_sc[3];   /* N m s/rad; default 2, 1, 1 */
    double G_ton[3];  /* N m/rad; default 10, 5, 5 */
    double G_phas[3]; /* N m s^2/m; default 0, 0, 0 */
    /* N s^2/m (= kg), AP and lateral: a head translation force command F = -G_trans a_lin
     * (x for AP, z for lateral, delayed by tau_vcr) through the translation synergies; default
     * 0, 0 (off). Non-zero needs translation synergies (occ_synergy_info.has_translation). */
    double G_trans[2];
    double kp, kv;    /* 1/m and s/m on the CE length error (m) and rate (m/s); default 20, 0.5 */
    double tau_vcr, tau_ccr; /* s; default 0.020, 0.013 (ASSUMED, within SCIENCE.md 5's range) */
} occ_happee_def;

/* Lumbar one-pivot torque at a joint (revolute: its axis; spherical: its three axes, each axis
 * independently), van Drunen et al.:
 *   T = -(K q + B dq/dt) - (kp q + kv dq/dt + ka d2q/dt2)(t - tau_r)
 *       - k_vest theta_s(t - tau_vest) - k_vis theta_s(t - tau_vis),
 * q the joint coordinate(s), theta_s the child (trunk) rotation in space from its initial
 * orientation about the same axis. Every default is an ASSUMPTION: K + kp = 360 N m/rad, about
 * 3 times the gravitational stiffness m g h of a 40-45 kg upper body with its COM 0.25-0.3 m
 * above L4/L5; the delayed loop stays stable up to m g h = 360 N m/rad (tests/control/
 * test_lumbar.c: Mikhailov criterion, Pade-Routh-Hurwitz and simulation). */
typedef struct occ_lumbar_def {
    char joint[OCC_CTRL_NAME_MAX]; /* required */
    double K, B;          /* N m/rad, N m s/rad; default 200, 20 */
    double kp, kv, ka;    /* N m/rad, N m s/rad, N m s^2/rad; default 160, 20, 0 */
    double tau_r;         /* s; default 0.025 */
    double k_vest, tau_vest; /* N m/rad, s; default 0, 0.013 */
    double k_vis, tau_vis;   /* N m/rad, s; default 0 (loop off), 0.25 */
} occ_lumbar_def;

typedef struct occ_controller_def {
    occ_controller_kind kind;
    char name[OCC_CTRL_NAME_MAX]; /* channel prefix; default the kind's name */
    occ_chain_def chain;
    occ_baseline_def baseline;    /* added to the feedback of muscle controllers */
    occ_delay_mode delay_mode;    /* default OCC_DELAY_LINEAR */
    /* Steps taken off every delay of a muscle controller (>= 0; default 0.5). Its excitation
     * is sensed at t and held over [t, t + h], and the activation integrates that hold
     * exactly: a zero-order hold, which lags the loop by h / 2 on top of the delay and makes
     * the loop delay depend on the step. A lead of 0.5 realises max(delay - h / 2, 0) in the
     * delay line, so that the loop delay is the parameter's at any step (docs/controllers.md
     * 1). The lumbar controller's torque acts at once and gets no lead. */
    double hold_lead;
    occ_reflex_def reflex;
    occ_lambda_def lambda;
    occ_putra_def putra;
    occ_zheng_def zheng;
    occ_happee_def happee;
    occ_lumbar_def lumbar;
    int line;                     /* source line for messages (0 if none) */
} occ_controller_def;

/* Defaults for a kind (every parameter documented above). The baseline is BALANCE for
 * POSTURAL, HAPPEE and ZHENG (with cocontraction 0.01 for HAPPEE), NONE otherwise. */
occ_controller_def occ_controller_def_default(occ_controller_kind kind);

/* "postural", "reflex", ... ; NULL for an unknown kind. And back: -1 when unknown. */
const char *occ_controller_kind_name(occ_controller_kind kind);
int occ_controller_kind_from_name(const char *name);

typedef struct occ_controller_set occ_controller_set;

/* Build the set at the data's current state, which is the reference posture. h is the step
 * the data uses (s, > 0): the delay lines and sensor filters are discretised for it. When a
 * muscle controller has a baseline (postural or cocontraction), the muscles' activations and
 * excitations are set to the summed baseline (occ_data_set_activation): with the BALANCE
 * baseline the run starts in static equilibrium, without a transient. */
occ_controller_set *occ_controller_set_create(const occ_model *model, occ_data *data,
                                              const occ_controller_def *defs, int n, double h,
                                              char *err, size_t errlen);
void occ_controller_set_free(occ_controller_set *set);

/* Call before every occ_step. 0, or non-zero with occ_controller_set_error(). */
int occ_controller_step(occ_controller_set *set, const occ_model *model, occ_data *data);
const char *occ_controller_set_error(const occ_controller_set *set);

/* Channels: "ctrl.NAME.SIGNAL" and the last value computed by occ_controller_step. */
int occ_controller_set_n_channels(const occ_controller_set *set);
const char *occ_controller_set_channel_name(const occ_controller_set *set, int i);
const char *occ_controller_set_channel_unit(const occ_controller_set *set, int i);
double occ_controller_set_channel_value(const occ_controller_set *set, int i);

/* The summed excitation the last step wrote for a muscle (before the data's own clamp). */
double occ_controller_set_excitation(const occ_controller_set *set, int muscle);

/* The set's postural (baseline) excitation at t = 0, summed over its controllers, clamped to
 * [a_min, 1]; out has n_muscles entries. A run starts without transient when the muscles'
 * activations are set to it before the first step (see docs/controllers.md). */
int occ_controller_set_initial_excitation(const occ_controller_set *set, double *out, int n);

/* ------------------------------------------------------------------------------------------
 * Synergies and balance, usable on their own (e.g. for analysis and tests).
 * ------------------------------------------------------------------------------------------ */

typedef struct occ_qp_report {
    int nlopt_result;      /* NLopt's return code (> 0 success) */
    int evaluations;
    int polished;          /* 1: the active set identified by SLSQP was solved exactly */
    int n_active;          /* variables at a bound */
    double primal;         /* max |A a - b| (N m) */
    double stationarity;   /* max |2 w (a - t) - A^T lambda| over the free variables, relative
                              to max |2 w (a - t)| */
    double dual;           /* most negative bound multiplier, relative as above (0: none) */
    double bound;          /* largest bound violation (>= 0) */
} occ_qp_report;

typedef struct occ_synergy_info {
    int n_muscles;
    double *moment;        /* 3 x n_muscles, row-major: chain moment (N m) per unit activation */
    double *pattern[OCC_DIR_COUNT]; /* activation per N m in that direction, >= 0 */
    double *cocontraction; /* zero-moment pattern closest to 1, mean ~1 */
    double *postural;      /* OCC_POSTURAL_SYNERGY activation, >= 0 */
    double gravity[3];     /* chain-mode gravity moment at the initial posture, N m */
    occ_qp_report report[OCC_DIR_COUNT + 2]; /* the 6 directions, cocontraction, postural */
    /* Translation synergies, when the chain allows them (has_translation: two joints or more,
     * since with one joint the head cannot translate without rotating, and every direction
     * feasible with a >= 0; 0 is not an error). The translation modes are
     * the least-norm joint rotations (rad, about world axes through each joint centre) that
     * move the head point by 1 m along world x, y, z without rotating the head:
     * v_e = J^T (J J^T)^-1 [0; e], J the 6 x 3 n_joints head Jacobian. */
    int has_translation;
    double *translation_force; /* 3 x n_muscles: generalised force (N) along the x, y, z modes
                                  per unit activation */
    /* activation per N, >= 0, of least sum of squares whose generalised forces are a unit
     * force along its direction, zero along the other two translation modes and zero chain
     * moment about x, y, z */
    double *translation[OCC_TDIR_COUNT];
    occ_qp_report translation_report[OCC_TDIR_COUNT];
} occ_synergy_info;

/* Compute the synergies of a chain at the data's current state. The caller frees with
 * occ_synergy_info_free. 0 or non-zero with err. This and occ_balance_activation remember
 * their last results per process (src/control/setup_memo.h): the same model, chain and state
 * again gives a copy of the same numbers without the NLopt solves. */
int occ_synergy_compute(const occ_model *model, const occ_data *data, const occ_chain_def *chain,
                        occ_synergy_info *out, char *err, size_t errlen);
void occ_synergy_info_free(occ_synergy_info *info);

/* Per-joint balance activation (OCC_POSTURAL_BALANCE) at the data's current state, clamped
 * to [a_min, 1]; a has n_muscles entries; report may be NULL. residual (may be NULL): the
 * largest joint moment (N m) left unbalanced (0 up to rounding when the problem is
 * feasible). 0 on success (feasible or not: see residual), non-zero with err otherwise. */
int occ_balance_activation(const occ_model *model, const occ_data *data, const occ_chain_def *chain,
                           double *a, double *residual, occ_qp_report *report, char *err,
                           size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
