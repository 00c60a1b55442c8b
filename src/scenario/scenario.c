/* scenario.c - reads scenario YAML files into occ_scenario; see scenario.h. */
#define _POSIX_C_SOURCE 200809L
#include "occusim/scenario.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "belt/belt_yaml.h"
#include "contact/contact_yaml.h"
#include "control/control_yaml.h"
#include "scenario/override.h"
#include "scenario/seat.h"
#include "scenario/yaml_doc.h"

#define DEG (3.14159265358979323846 / 180.0)

static int signal_kind(occ_yaml *y, yaml_node_t *n, occ_signal_kind *k)
{
    static const struct { const char *name; occ_signal_kind kind; } kinds[] = {
        {"constant", OCC_SIGNAL_CONSTANT}, {"step", OCC_SIGNAL_STEP}, {"ramp", OCC_SIGNAL_RAMP},
        {"half_sine", OCC_SIGNAL_HALF_SINE}, {"multisine", OCC_SIGNAL_MULTISINE}, {"noise", OCC_SIGNAL_NOISE}};
    const char *s = occ_yaml_str(n);
    for (size_t i = 0; s && i < sizeof kinds / sizeof kinds[0]; i++)
        if (strcmp(s, kinds[i].name) == 0) {
            *k = kinds[i].kind;
            return 1;
        }
    return occ_yaml_fail(y, n, "signal must be one of constant, step, ramp, half_sine, multisine, noise");
}

static int unit_key(occ_yaml *y, yaml_node_t *map, const char *key, double *factor)
{
    yaml_node_t *n = occ_yaml_get(y, map, key);
    if (!n) return 1;
    const char *s = occ_yaml_str(n);
    *factor = s ? occ_unit_factor(s) : 0;
    if (*factor == 0) return occ_yaml_fail(y, n, "%s: unknown unit '%s'", key, s ? s : "");
    return 1;
}

static int optional_number(occ_yaml *y, yaml_node_t *map, const char *key, double factor, double *out)
{
    yaml_node_t *n = occ_yaml_get(y, map, key);
    return n ? occ_yaml_number(y, n, factor, out) : 1;
}

/* One signal: a plain number (constant, SI), or a mapping describing a CSV history or a
 * generated signal whose values are in `units` (default SI). */
static occ_signal *read_signal(occ_yaml *y, yaml_node_t *n, const char *scenario_file)
{
    occ_signal_def def = occ_signal_def_default();
    char where[1100], csv_path[1024];
    snprintf(where, sizeof where, "%s:%d", y->file, occ_yaml_line(n));
    if (occ_yaml_is_scalar(n)) {
        if (!occ_yaml_number(y, n, 1.0, &def.amplitude)) return NULL;
        return occ_signal_create(&def, where, y->err, y->errlen);
    }
    static const char *const keys[] = {"csv", "column", "time_column", "units", "time_units",
        "scale", "time_offset", "quantity", "signal", "amplitude", "start", "duration", "f_min",
        "f_max", "period", "lines", "seed", "sample_dt", NULL};
    if (!occ_yaml_check_keys(y, n, "signal", keys)) return NULL;
    yaml_node_t *csv = occ_yaml_get(y, n, "csv"), *sig = occ_yaml_get(y, n, "signal");
    if (!!csv == !!sig) {
        occ_yaml_fail(y, n, "a signal needs exactly one of 'csv' or 'signal'");
        return NULL;
    }
    if (!unit_key(y, n, "units", &def.units) || !unit_key(y, n, "time_units", &def.time_units)) return NULL;
    yaml_node_t *q = occ_yaml_get(y, n, "quantity");
    if (q) {
        const char *s = occ_yaml_str(q);
        if (s && strcmp(s, "position") == 0) def.quantity = OCC_QUANTITY_POSITION;
        else if (s && strcmp(s, "velocity") == 0) def.quantity = OCC_QUANTITY_VELOCITY;
        else if (s && strcmp(s, "acceleration") == 0) def.quantity = OCC_QUANTITY_ACCELERATION;
        else {
            occ_yaml_fail(y, q, "quantity must be position, velocity or acceleration");
            return NULL;
        }
    }
    if (!optional_number(y, n, "scale", 1, &def.scale) ||
        !optional_number(y, n, "time_offset", 1, &def.time_offset) ||
        !optional_number(y, n, "sample_dt", 1, &def.sample_dt))
        return NULL;
    if (csv) {
        const char *path = occ_yaml_str(csv);
        if (!path) {
            occ_yaml_fail(y, csv, "csv must be a file name");
            return NULL;
        }
        occ_yaml_resolve_path(scenario_file, path, csv_path, sizeof csv_path);
        def.kind = OCC_SIGNAL_CSV;
        def.csv_path = csv_path;
        yaml_node_t *col = occ_yaml_get(y, n, "column"), *tc = occ_yaml_get(y, n, "time_column");
        if (!col) {
            occ_yaml_fail(y, n, "a csv signal needs 'column' (a name or a 0-based index)");
            return NULL;
        }
        long idx;
        const char *cs = occ_yaml_str(col);
        char *end = NULL;
        if (cs) idx = strtol(cs, &end, 10);
        if (cs && end != cs && *end == 0) {
            def.column_index = (int)idx;
        } else if (cs) {
            def.column = cs;
        } else {
            occ_yaml_fail(y, col, "column must be a name or an index");
            return NULL;
        }
        if (tc) def.time_column = occ_yaml_str(tc);
    } else {
        if (!signal_kind(y, sig, &def.kind)) return NULL;
        double vf = def.units; /* generated amplitudes are written in `units` */
        long lines = 0, seed = 0;
        yaml_node_t *ln = occ_yaml_get(y, n, "lines"), *sn = occ_yaml_get(y, n, "seed");
        if (!optional_number(y, n, "amplitude", vf, &def.amplitude) ||
            !optional_number(y, n, "start", def.time_units, &def.start) ||
            !optional_number(y, n, "duration", def.time_units, &def.duration) ||
            !optional_number(y, n, "f_min", 1, &def.f_min) ||
            !optional_number(y, n, "f_max", 1, &def.f_max) ||
            !optional_number(y, n, "period", def.time_units, &def.period) ||
            (ln && !occ_yaml_integer(y, ln, &lines)) || (sn && !occ_yaml_integer(y, sn, &seed)))
            return NULL;
        def.units = 1;
        def.n_lines = (int)lines;
        def.seed = (uint64_t)seed;
    }
    return occ_signal_create(&def, where, y->err, y->errlen);
}

static int read_gravity(occ_yaml *y, yaml_node_t *root, occ_sim_def *sim)
{
    double g = 9.81;
    if (!optional_number(y, root, "gravity_magnitude", 1, &g)) return 0;
    yaml_node_t *n = occ_yaml_get(y, root, "gravity");
    double *v = sim->gravity;
    v[0] = 0, v[1] = -g, v[2] = 0;
    if (!n) return 1;
    /* OpenSim axes: x anterior, y superior. Supine: anterior is up, so gravity is -x. */
    const char *s = occ_yaml_str(n);
    if (s && strcmp(s, "sitting") == 0) return 1;
    if (s && strcmp(s, "supine") == 0) { v[0] = -g, v[1] = 0; return 1; }
    if (s && strcmp(s, "prone") == 0) { v[0] = g, v[1] = 0; return 1; }
    if (s && strcmp(s, "none") == 0) { v[1] = 0; return 1; }
    if (occ_yaml_is_seq(n)) return occ_yaml_number_list(y, n, 3, 1, v, "gravity");
    if (occ_yaml_is_map(n)) {
        static const char *const keys[] = {"reclined", NULL};
        double a;
        yaml_node_t *r = occ_yaml_get(y, n, "reclined");
        if (!occ_yaml_check_keys(y, n, "gravity", keys) || !r || !occ_yaml_number(y, r, 1, &a)) {
            if (!r) occ_yaml_fail(y, n, "gravity: give 'reclined: ANGLE'");
            return 0;
        }
        v[0] = -g * sin(a), v[1] = -g * cos(a);
        return 1;
    }
    return occ_yaml_fail(y, n, "gravity must be sitting, supine, prone, none, {reclined: ANGLE} or [gx, gy, gz]");
}

static int read_posture(occ_yaml *y, yaml_node_t *n, occ_scenario *s)
{
    if (!occ_yaml_is_map(n)) return occ_yaml_fail(y, n, "posture must be a mapping of joint names");
    double factor = 1;
    int count = occ_yaml_map_len(n);
    s->posture = calloc(count ? count : 1, sizeof *s->posture);
    if (!s->posture) return occ_yaml_fail(y, n, "out of memory");
    for (int i = 0; i < count; i++) {
        yaml_node_t *v;
        const char *k = occ_yaml_map_key(y, n, i, &v);
        if (k && strcmp(k, "units") == 0) {
            factor = occ_unit_factor(occ_yaml_str(v) ? occ_yaml_str(v) : "");
            if (factor == 0) return occ_yaml_fail(y, v, "posture units must be rad or deg");
        }
    }
    for (int i = 0; i < count; i++) {
        yaml_node_t *v;
        const char *k = occ_yaml_map_key(y, n, i, &v);
        if (!k || strcmp(k, "units") == 0) continue;
        occ_scenario_posture *p = &s->posture[s->n_posture++];
        snprintf(p->joint, sizeof p->joint, "%s", k);
        p->line = occ_yaml_line(v);
        if (occ_yaml_is_scalar(v)) {
            p->n = 1;
            if (!occ_yaml_number(y, v, factor, &p->q[0])) return 0;
        } else {
            p->n = occ_yaml_seq_len(v);
            if (p->n != 3 && p->n != 6)
                return occ_yaml_fail(y, v, "posture of '%s': one number, or a list of 3 (rx ry rz) or 6 values", k);
            for (int j = 0; j < p->n; j++)
                if (!occ_yaml_number(y, occ_yaml_seq_item(y, v, j), j < 3 ? factor : 1, &p->q[j])) return 0;
        }
    }
    return 1;
}

static int read_input(occ_yaml *y, yaml_node_t *n, occ_scenario_input *in, const char *file)
{
    static const char *const motion_keys[] = {"motion", "pivot", "x", "y", "z", "rx", "ry", "rz", NULL};
    static const char *const load_keys[] = {"load", "point", "axes", "fx", "fy", "fz", "mx", "my", "mz", NULL};
    in->line = occ_yaml_line(n);
    yaml_node_t *m = occ_yaml_get(y, n, "motion"), *l = occ_yaml_get(y, n, "load");
    if (!occ_yaml_is_map(n) || !!m == !!l)
        return occ_yaml_fail(y, n, "an input is a mapping with either 'motion: BODY' or 'load: BODY'");
    in->kind = m ? OCC_INPUT_MOTION : OCC_INPUT_LOAD;
    const char *const *keys = m ? motion_keys : load_keys;
    if (!occ_yaml_check_keys(y, n, m ? "motion input" : "load input", keys)) return 0;
    if (!occ_yaml_name(y, m ? m : l, in->body, sizeof in->body, "body")) return 0;
    yaml_node_t *pt = occ_yaml_get(y, n, m ? "pivot" : "point");
    if (pt && !occ_yaml_number_list(y, pt, 3, 1, in->point, m ? "pivot" : "point")) return 0;
    yaml_node_t *ax = occ_yaml_get(y, n, "axes");
    if (ax) {
        const char *s = occ_yaml_str(ax);
        if (s && strcmp(s, "world") == 0) in->body_axes = 0;
        else if (s && strcmp(s, "body") == 0) in->body_axes = 1;
        else return occ_yaml_fail(y, ax, "axes must be world or body");
    }
    const char *const *dof_keys = m ? motion_keys + 2 : load_keys + 3;
    for (int k = 0; k < 6; k++) {
        yaml_node_t *sn = occ_yaml_get(y, n, dof_keys[k]);
        if (sn && !(in->signal[k] = read_signal(y, sn, file))) return 0;
    }
    return 1;
}

static int read_output(occ_yaml *y, yaml_node_t *n, occ_scenario *s)
{
    static const char *const keys[] = {"rate", "channels", "points", NULL};
    if (!occ_yaml_check_keys(y, n, "output", keys)) return 0;
    yaml_node_t *r = occ_yaml_get(y, n, "rate"), *c = occ_yaml_get(y, n, "channels");
    yaml_node_t *p = occ_yaml_get(y, n, "points");
    if (!r || !occ_yaml_number(y, r, 1, &s->output_rate)) return r ? 0 : occ_yaml_fail(y, n, "output needs 'rate' (Hz)");
    if (!(s->output_rate > 0)) return occ_yaml_fail(y, r, "output rate must be > 0");
    s->n_channels = occ_yaml_seq_len(c);
    if (s->n_channels == 0) return occ_yaml_fail(y, c ? c : n, "output needs a non-empty list 'channels'");
    s->channels = calloc(s->n_channels, sizeof *s->channels);
    s->channel_lines = calloc(s->n_channels, sizeof *s->channel_lines);
    if (!s->channels || !s->channel_lines) return occ_yaml_fail(y, n, "out of memory");
    for (int i = 0; i < s->n_channels; i++) {
        yaml_node_t *it = occ_yaml_seq_item(y, c, i);
        const char *t = occ_yaml_str(it);
        if (!t || !*t) return occ_yaml_fail(y, it, "a channel must be a name or a pattern");
        s->channels[i] = strdup(t);
        s->channel_lines[i] = occ_yaml_line(it);
        if (!s->channels[i]) return occ_yaml_fail(y, it, "out of memory");
    }
    if (p) {
        s->n_points = occ_yaml_seq_len(p);
        if (!occ_yaml_is_seq(p)) return occ_yaml_fail(y, p, "points must be a list");
        s->points = calloc(s->n_points ? s->n_points : 1, sizeof *s->points);
        if (!s->points) return occ_yaml_fail(y, p, "out of memory");
        for (int i = 0; i < s->n_points; i++) {
            static const char *const pkeys[] = {"name", "body", "xyz", NULL};
            yaml_node_t *it = occ_yaml_seq_item(y, p, i);
            occ_scenario_point *pt = &s->points[i];
            pt->line = occ_yaml_line(it);
            yaml_node_t *nm = occ_yaml_get(y, it, "name"), *bd = occ_yaml_get(y, it, "body");
            yaml_node_t *xyz = occ_yaml_get(y, it, "xyz");
            if (!occ_yaml_check_keys(y, it, "point", pkeys)) return 0;
            if (!nm || !bd || !xyz) return occ_yaml_fail(y, it, "a point needs name, body and xyz");
            if (!occ_yaml_name(y, nm, pt->name, sizeof pt->name, "point name") ||
                !occ_yaml_name(y, bd, pt->body, sizeof pt->body, "body") ||
                !occ_yaml_number_list(y, xyz, 3, 1, pt->xyz, "xyz"))
                return 0;
        }
    }
    return 1;
}

/* settle: a time (s), or {max, min, speed, angular_speed, save} (docs/formats.md 2.5). */
static int read_settle(occ_yaml *y, yaml_node_t *n, occ_scenario *s)
{
    s->settle_line = occ_yaml_line(n);
    if (!occ_yaml_is_map(n)) {
        if (!occ_yaml_number(y, n, 1, &s->settle)) return 0;
        return s->settle >= 0 || occ_yaml_fail(y, n, "settle must be >= 0");
    }
    static const char *const keys[] = {"max", "min", "speed", "angular_speed", "damping", "save", NULL};
    if (!occ_yaml_check_keys(y, n, "settle", keys)) return 0;
    yaml_node_t *max = occ_yaml_get(y, n, "max"), *save = occ_yaml_get(y, n, "save");
    if (!max) return occ_yaml_fail(y, n, "settle needs 'max' (the longest settling time)");
    s->settle_angular_speed = -1;
    if (!occ_yaml_number(y, max, 1, &s->settle) || !optional_number(y, n, "min", 1, &s->settle_min) ||
        !optional_number(y, n, "speed", 1, &s->settle_speed) ||
        !optional_number(y, n, "angular_speed", 1, &s->settle_angular_speed) ||
        !optional_number(y, n, "damping", 1, &s->settle_damping))
        return 0;
    if (s->settle_damping < 0) return occ_yaml_fail(y, n, "settle damping must be >= 0");
    if (!(s->settle > 0)) return occ_yaml_fail(y, max, "settle max must be > 0");
    if (s->settle_min < 0 || s->settle_min > s->settle)
        return occ_yaml_fail(y, n, "settle min must be between 0 and max");
    if (s->settle_speed < 0) return occ_yaml_fail(y, n, "settle speed must be >= 0 (0: settle for max)");
    if (s->settle_angular_speed < 0) s->settle_angular_speed = s->settle_speed / 0.1;
    if (save) {
        if (!occ_yaml_str(save) || !*occ_yaml_str(save)) return occ_yaml_fail(y, save, "settle save must be a file");
        occ_yaml_resolve_path(s->file, occ_yaml_str(save), s->settle_save, sizeof s->settle_save);
    }
    return 1;
}

/* joint_damping: {method: joint_space | ode_rows, explicit_limit: h c / I} (docs/architecture.md). */
static int read_joint_damping(occ_yaml *y, yaml_node_t *n, occ_sim_def *sim)
{
    static const char *const keys[] = {"method", "explicit_limit", NULL};
    if (!occ_yaml_check_keys(y, n, "joint_damping", keys)) return 0;
    yaml_node_t *m = occ_yaml_get(y, n, "method");
    if (m) {
        const char *v = occ_yaml_str(m);
        if (v && strcmp(v, "joint_space") == 0) sim->ode_damping_rows = 0;
        else if (v && strcmp(v, "ode_rows") == 0) sim->ode_damping_rows = 1;
        else return occ_yaml_fail(y, m, "joint_damping method must be joint_space or ode_rows");
    }
    if (!optional_number(y, n, "explicit_limit", 1, &sim->explicit_damping_limit)) return 0;
    if (!(sim->explicit_damping_limit >= 0) || !isfinite(sim->explicit_damping_limit))
        return occ_yaml_fail(y, occ_yaml_get(y, n, "explicit_limit"), "joint_damping explicit_limit must be >= 0");
    return 1;
}

/* The top-level mapping; `file` is the scenario path used to resolve relative paths. */
static int read_scenario(occ_yaml *y, occ_scenario *s)
{
    static const char *const keys[] = {"name", "description", "model", "base", "gravity",
        "gravity_magnitude", "settle", "duration", "step", "posture", "inputs", "output",
        "limits", "implicit_stiffness", "joint_damping", "merge_fixed", "muscles", "controllers", "seat", "contact", "belts",
        "initial_state", NULL};
    yaml_node_t *root = occ_yaml_root(y);
    if (!occ_yaml_check_keys(y, root, "scenario", keys)) return 0;
    yaml_node_t *n = occ_yaml_get(y, root, "model");
    if (!n || !occ_yaml_str(n)) return occ_yaml_fail(y, n ? n : root, "scenario needs 'model: FILE'");
    occ_yaml_resolve_path(s->file, occ_yaml_str(n), s->model_path, sizeof s->model_path);
    if ((n = occ_yaml_get(y, root, "name")) && !occ_yaml_name(y, n, s->name, sizeof s->name, "name")) return 0;
    if ((n = occ_yaml_get(y, root, "base"))) {
        const char *b = occ_yaml_str(n);
        if (b && strcmp(b, "fixed") == 0) s->sim.free_base = 0;
        else if (b && strcmp(b, "free") == 0) s->sim.free_base = 1;
        else return occ_yaml_fail(y, n, "base must be fixed or free");
    }
    if ((n = occ_yaml_get(y, root, "seat")) && !occ_seat_read(y, n, &s->seat)) return 0;
    if (!read_gravity(y, root, &s->sim)) return 0;
    yaml_node_t *dur = occ_yaml_get(y, root, "duration");
    if (!dur) return occ_yaml_fail(y, root, "scenario needs 'duration'");
    if (!occ_yaml_number(y, dur, 1, &s->duration) || !optional_number(y, root, "step", 1, &s->sim.step))
        return 0;
    if (!(s->duration > 0)) return occ_yaml_fail(y, dur, "duration must be > 0");
    if ((n = occ_yaml_get(y, root, "settle")) && !read_settle(y, n, s)) return 0;
    if ((n = occ_yaml_get(y, root, "initial_state"))) {
        if (!occ_yaml_str(n) || !*occ_yaml_str(n)) return occ_yaml_fail(y, n, "initial_state must be a state file");
        occ_yaml_resolve_path(s->file, occ_yaml_str(n), s->initial_state, sizeof s->initial_state);
        s->initial_state_line = occ_yaml_line(n);
        if (s->settle > 0) return occ_yaml_fail(y, n, "initial_state starts from a settled state: no settle with it");
    }
    if ((n = occ_yaml_get(y, root, "belts")) && !occ_belts_read(y, n, &s->belts, &s->n_belts)) return 0;
    if ((n = occ_yaml_get(y, root, "contact")) && !occ_contact_read(y, n, &s->contact)) return 0;
    if (!(s->sim.step > 0) || s->sim.step > s->duration)
        return occ_yaml_fail(y, occ_yaml_get(y, root, "step"), "step must be > 0 and <= duration");
    if ((n = occ_yaml_get(y, root, "implicit_stiffness")) && !occ_yaml_bool(y, n, &s->sim.implicit_stiffness))
        return 0;
    if ((n = occ_yaml_get(y, root, "joint_damping")) && !read_joint_damping(y, n, &s->sim)) return 0;
    if ((n = occ_yaml_get(y, root, "merge_fixed")) && !occ_yaml_bool(y, n, &s->sim.merge_fixed)) return 0;
    if ((n = occ_yaml_get(y, root, "muscles"))) {
        const char *m = occ_yaml_str(n);
        if (m && strcmp(m, "off") == 0) s->sim.muscles_off = 1;
        else if (m && strcmp(m, "passive") == 0) s->sim.muscles_off = 0;
        else return occ_yaml_fail(y, n, "muscles must be off (no muscle forces) or passive (minimum activation)");
    }
    if ((n = occ_yaml_get(y, root, "limits"))) {
        static const char *const lkeys[] = {"max_speed", "max_angular_speed", NULL};
        if (!occ_yaml_check_keys(y, n, "limits", lkeys) ||
            !optional_number(y, n, "max_speed", 1, &s->sim.max_speed) ||
            !optional_number(y, n, "max_angular_speed", 1, &s->sim.max_angular_speed))
            return 0;
    }
    if ((n = occ_yaml_get(y, root, "posture")) && !read_posture(y, n, s)) return 0;
    if ((n = occ_yaml_get(y, root, "inputs"))) {
        if (!occ_yaml_is_seq(n)) return occ_yaml_fail(y, n, "inputs must be a list");
        int count = occ_yaml_seq_len(n);
        s->inputs = calloc(count ? count : 1, sizeof *s->inputs);
        if (!s->inputs) return occ_yaml_fail(y, n, "out of memory");
        for (int i = 0; i < count; i++) {
            s->n_inputs = i + 1;
            if (!read_input(y, occ_yaml_seq_item(y, n, i), &s->inputs[i], s->file)) return 0;
        }
    }
    if ((n = occ_yaml_get(y, root, "controllers")) && !occ_controllers_read(y, n, &s->controllers, &s->n_controllers))
        return 0;
    n = occ_yaml_get(y, root, "output");
    if (!n) return occ_yaml_fail(y, root, "scenario needs 'output' with rate and channels");
    return read_output(y, n, s);
}

/* File name without folder and extension. */
static void stem(const char *path, char *out, size_t n)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    const char *dot = strrchr(b, '.');
    snprintf(out, n, "%.*s", (int)(dot ? (size_t)(dot - b) : strlen(b)), b);
}

occ_scenario *occ_scenario_load(const char *path, char *err, size_t errlen)
{
    return occ_scenario_load_with(path, NULL, 0, err, errlen);
}

occ_scenario *occ_scenario_load_with(const char *path, const occ_override *ov, int n, char *err, size_t errlen)
{
    occ_scenario *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    snprintf(s->file, sizeof s->file, "%s", path);
    stem(path, s->name, sizeof s->name);
    s->sim = occ_sim_def_default();
    s->contact = occ_contact_def_default();
    occ_yaml y;
    int ok = occ_yaml_open(&y, path, err, errlen) && occ_override_apply_all(&y, ov, n, err, errlen) &&
             read_scenario(&y, s);
    occ_yaml_close(&y);
    if (!ok) {
        occ_scenario_free(s);
        return NULL;
    }
    return s;
}

void occ_scenario_free(occ_scenario *s)
{
    if (!s) return;
    for (int i = 0; i < s->n_inputs; i++)
        for (int k = 0; k < 6; k++) occ_signal_free(s->inputs[i].signal[k]);
    for (int i = 0; i < s->n_channels; i++) free(s->channels ? s->channels[i] : NULL);
    free(s->channels);
    free(s->channel_lines);
    free(s->posture);
    free(s->inputs);
    free(s->points);
    free(s->controllers);
    occ_seat_free(&s->seat);
    occ_contact_def_clear(&s->contact);
    free(s->belts);
    free(s);
}
