/* test_occupant_models.c - the full-body occupant models (models/occupant_m50.urdf,
 * occupant_f50.urdf; docs/models.md section 2):
 *   - both load, with the reference body mass (73.0 / 61.9 kg within 1e-6 kg) and 51 DOF;
 *   - `occusim check` accepts them and `occusim info` prints the total mass line;
 *   - every limb segment's mass, COM and principal inertia equal de Leva's Table 4, read here
 *     from data/segment_inertia/deleva1996_table4.csv (the axis mapping of docs/models.md 2.3);
 *   - the standing whole-body COM height is within 20 mm of the figure de Leva's own subject
 *     gives (computed here from the table, docs/models.md 2.7 for the tolerance);
 *   - the five default postures name only joints of the model and pass the run checks;
 *   - car_seated, pelvis fixed, gravity, muscles off, 0.2 s: no divergence, and the total
 *     mechanical energy (kinetic + gravitational + elastic energy of every passive law)
 *     never increases by more than 1e-6 J in a step and falls overall (passive damping). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "occusim/occusim.h"

#define DELEVA OCC_SOURCE_DIR "/data/segment_inertia/deleva1996_table4.csv"

typedef struct subject {
    const char *file, *sex;
    double mass, stature;
} subject;

static const subject subjects[2] = {
    {"models/occupant_m50.urdf", "male", 73.0, 1.741},
    {"models/occupant_f50.urdf", "female", 61.9, 1.735},
};

static const char *postures[5] = {"car_seated", "upright_sled", "kneeling_seated", "supine", "prone"};

/* ---- de Leva Table 4, read from the data file ------------------------------------------- */
typedef struct dl_row {
    double L, mass, com, r_sag, r_trans, r_long; /* m, fraction of body mass, fractions of L */
} dl_row;

/* The row whose segment, origin code and other-endpoint code (first word) and sex match. */
static int deleva(const char *segment, const char *origin, const char *other, const char *sex, dl_row *out)
{
    FILE *f = fopen(DELEVA, "r");
    if (!f) return 0;
    char line[1024];
    int found = 0;
    while (!found && fgets(line, sizeof line, f)) {
        char *field[11] = {0};
        int n = 0;
        for (char *p = line, *tok; n < 11 && (tok = strsep(&p, ",")); ) field[n++] = tok;
        if (n < 10) continue;
        if (strcmp(field[0], segment) || strcmp(field[3], sex)) continue;
        if (strncmp(field[1], origin, strlen(origin)) || strncmp(field[2], other, strlen(other))) continue;
        out->L = atof(field[4]) / 1000;
        out->mass = atof(field[5]) / 100;
        out->com = atof(field[6]) / 100;
        out->r_sag = atof(field[7]) / 100;
        out->r_trans = atof(field[8]) / 100;
        out->r_long = atof(field[9]) / 100;
        found = 1;
    }
    fclose(f);
    return found;
}

static dl_row row(const char *segment, const char *origin, const char *other, const char *sex)
{
    dl_row r = {0};
    CHECK(deleva(segment, origin, other, sex, &r));
    return r;
}

/* Standing COM height of de Leva's own subject, all joint centres stacked vertically: ankle
 * 0.039 H above the floor (Winter 2009), shank KJC-AJC, thigh, trunk SUPR-MIDH in its three
 * parts, shoulders at MSHO-MIDH, head VERT-CERV on CERV-MIDH, feet at the ankle height. */
static double deleva_com_height(const char *sex, double H)
{
    dl_row foot = row("Foot", "HEEL", "TTIP", sex), shank = row("Shank (alt.)", "KJC", "AJC", sex),
           thigh = row("Thigh", "HJC", "KJC", sex), lpt = row("Lower part of trunk (LPT)", "OMPH", "MIDH", sex),
           mpt = row("Middle part of trunk (MPT)", "XYPH", "OMPH", sex),
           upt = row("Upper part of trunk (UPT)", "SUPR", "XYPH", sex),
           msho = row("Trunk (alt.)", "MSHO", "MIDH", sex), cerv = row("Trunk (alt.)", "CERV", "MIDH", sex),
           ua = row("Upper arm", "SJC", "EJC", sex), fa = row("Forearm", "EJC", "WJC", sex),
           hand = row("Hand", "WJC", "MET3", sex), head = row("Head (alt.)", "VERT", "CERV", sex);
    double ya = 0.039 * H, yk = ya + shank.L, yh = yk + thigh.L, ys = yh + msho.L, yc = yh + cerv.L;
    double m[10] = {2 * foot.mass, 2 * shank.mass, 2 * thigh.mass, lpt.mass, mpt.mass, upt.mass,
                    2 * ua.mass, 2 * fa.mass, 2 * hand.mass, head.mass};
    double y[10] = {ya,
                    yk - shank.com * shank.L,
                    yh - thigh.com * thigh.L,
                    yh + lpt.L * (1 - lpt.com),
                    yh + lpt.L + mpt.L * (1 - mpt.com),
                    yh + lpt.L + mpt.L + upt.L * (1 - upt.com),
                    ys - ua.com * ua.L,
                    ys - ua.L - fa.com * fa.L,
                    ys - ua.L - fa.L - hand.com * hand.L,
                    yc + head.L * (1 - head.com)};
    double sm = 0, sy = 0;
    for (int i = 0; i < 10; i++) {
        sm += m[i];
        sy += m[i] * y[i];
    }
    return sy / sm;
}

/* ---- model helpers ------------------------------------------------------------------------ */
static void world_com(const occ_model *m, double com[3])
{
    double s[3] = {0, 0, 0};
    for (int b = 0; b < m->n_bodies; b++) {
        const occ_body *ob = &m->bodies[b];
        for (int i = 0; i < 3; i++) {
            double c = ob->link_pos0[i];
            for (int k = 0; k < 3; k++) c += ob->link_rot0[3 * i + k] * ob->com[k];
            s[i] += ob->mass * c;
        }
    }
    for (int i = 0; i < 3; i++) com[i] = s[i] / m->total_mass;
}

/* A limb segment against de Leva: mass, COM on the segment axis, principal moments on the link
 * axes (upright segments: sagittal -> x, longitudinal -> y, transverse -> z). */
static void check_segment(const occ_model *m, const char *body, dl_row r, double M)
{
    int b = occ_model_body(m, body);
    CHECK(b >= 0);
    if (b < 0) return;
    const occ_body *ob = &m->bodies[b];
    double mass = r.mass * M;
    CHECK_NEAR(ob->mass, mass, 1e-9);
    CHECK_NEAR(ob->com[0], 0, 1e-12);
    CHECK_NEAR(ob->com[1], -r.com * r.L, 1e-9);
    CHECK_NEAR(ob->com[2], 0, 1e-12);
    CHECK_REL(ob->inertia[0], mass * pow(r.r_sag * r.L, 2), 1e-9);
    CHECK_REL(ob->inertia[4], mass * pow(r.r_long * r.L, 2), 1e-9);
    CHECK_REL(ob->inertia[8], mass * pow(r.r_trans * r.L, 2), 1e-9);
}

/* ---- elastic energy of the passive laws -------------------------------------------------- */
static double law_moment(const occ_passive_law *law, double q)
{
    double k;
    return -occ_passive_moment(law, q, 0, &k); /* occusim's M(q): Q = -M at zero rate */
}

/* V(q) = integral of M from 0 to q, composite Simpson (the laws are C1; 400 intervals). */
static double law_energy(const occ_passive_law *law, double q)
{
    const int n = 400;
    double h = q / n, s = law_moment(law, 0) + law_moment(law, q);
    for (int i = 1; i < n; i++) s += (i % 2 ? 4 : 2) * law_moment(law, i * h);
    return s * h / 3;
}

static double elastic_energy(const occ_model *m, const occ_data *d)
{
    double e = 0;
    for (int j = 0; j < m->n_joints; j++) {
        const occ_joint *jt = &m->joints[j];
        const double *q = occ_data_joint_q(d, j);
        for (int l = 0; l < jt->n_laws; l++) e += law_energy(&jt->laws[l], q[jt->laws[l].dof]);
    }
    return e;
}

/* ---- postures ------------------------------------------------------------------------------ */
/* A scenario made of a small header and the posture file, loaded and run-checked. */
static occ_scenario *posture_scenario(const char *model_file, const char *posture)
{
    char path[512], err[2048];
    snprintf(path, sizeof path, OCC_SOURCE_DIR "/models/postures/%s.yaml", posture);
    char *block = fixture_read(path, NULL);
    CHECK(block != NULL);
    if (!block) return NULL;
    size_t n = strlen(block) + 1024;
    char *text = malloc(n);
    snprintf(text, n,
             "name: posture_%s\nmodel: " OCC_SOURCE_DIR "/%s\nbase: fixed\nduration: 0.001\n"
             "output:\n  rate: 1000\n  channels: [pelvis.pos.x]\n%s",
             posture, model_file, block);
    char fname[128];
    snprintf(fname, sizeof fname, "posture_%s.yaml", posture);
    occ_scenario *s = occ_scenario_load(fixture_write(fname, text), err, sizeof err);
    if (!s) fprintf(stderr, "%s\n", err);
    CHECK(s != NULL);
    free(text);
    free(block);
    return s;
}

static void check_postures(const occ_model *m, const char *model_file)
{
    for (int p = 0; p < 5; p++) {
        occ_scenario *s = posture_scenario(model_file, postures[p]);
        if (!s) continue;
        CHECK(s->n_posture == 11);
        for (int i = 0; i < s->n_posture; i++) {
            int j = occ_model_joint(m, s->posture[i].joint);
            if (j < 0) fprintf(stderr, "%s: joint %s not in %s\n", postures[p], s->posture[i].joint, model_file);
            CHECK(j >= 0);
            if (j < 0) continue;
            /* the shoulders' bushings are posed by their 3 rotations (translations at rest) */
            int n_dof = m->joints[j].n_dof, n = s->posture[i].n;
            CHECK(n == n_dof || (n_dof == 6 && n == 3));
        }
        char err[2048];
        int rc = occ_run_check(s, m, err, sizeof err);
        if (rc) fprintf(stderr, "%s\n", err);
        CHECK(rc == 0);
        occ_scenario_free(s);
    }
}

/* car_seated, pelvis fixed, gravity, muscles off: returns 0 if the run completed. */
static int energy_run(const occ_model *m, const char *model_file, double *e0, double *e_end,
                      double *worst_rise, double *max_speed)
{
    occ_scenario *s = posture_scenario(model_file, "car_seated");
    if (!s) return 1;
    char err[1024];
    occ_sim_def def = occ_sim_def_default(); /* 1 ms, gravity (0, -9.81, 0), fixed base */
    def.muscles_off = 1; /* a Hill muscle at its minimum activation is an active force source */
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    CHECK(d != NULL);
    if (!d) return 1;
    for (int i = 0; i < s->n_posture; i++)
        CHECK(occ_data_set_joint_position(d, occ_model_joint(m, s->posture[i].joint), s->posture[i].q,
                                          s->posture[i].n) == 0);
    occ_scenario_free(s);
    double e = occ_data_energy(d) + elastic_energy(m, d);
    *e0 = e;
    *worst_rise = -INFINITY;
    *max_speed = 0;
    int rc = 0;
    for (int k = 0; k < 200; k++) {
        if ((rc = occ_step(m, d))) {
            fprintf(stderr, "%s: %s\n", model_file, occ_data_error(d));
            break;
        }
        double en = occ_data_energy(d) + elastic_energy(m, d);
        if (en - e > *worst_rise) *worst_rise = en - e;
        e = en;
        for (int b = 0; b < m->n_bodies; b++) {
            occ_kinematics kin;
            occ_data_point_kinematics(d, b, m->bodies[b].com, &kin);
            double v = sqrt(kin.vel[0] * kin.vel[0] + kin.vel[1] * kin.vel[1] + kin.vel[2] * kin.vel[2]);
            if (v > *max_speed) *max_speed = v;
        }
    }
    *e_end = e;
    occ_data_free(d);
    return rc;
}

int main(void)
{
    for (int i = 0; i < 2; i++) {
        const subject *sj = &subjects[i];
        char err[2048];
        occ_model *m = occ_model_load(sj->file, err, sizeof err);
        if (!m) fprintf(stderr, "%s\n", err);
        CHECK(m != NULL);
        if (!m) continue;
        CHECK_NEAR(m->total_mass, sj->mass, 1e-6);
        CHECK(m->n_dof == 51);
        CHECK(m->n_bodies == 21);
        CHECK(m->n_joints == 20);
        CHECK(m->n_muscles == 72);
        CHECK(m->bodies[m->root].name[0] && strcmp(m->bodies[m->root].name, "pelvis") == 0);
        const char *names[] = {"head_cg", "l4l5", "t10_posterior", "pelvis_com", "trunk_com"};
        for (int p = 0; p < 5; p++) CHECK(occ_model_point(m, names[p]) >= 0);

        /* the CLI reads the file; info prints the total mass */
        char cmd[1024], out[65536];
        snprintf(cmd, sizeof cmd, "%s check %s", OCC_BINARY, sj->file);
        CHECK(fixture_run(cmd, out, sizeof out) == 0);
        snprintf(cmd, sizeof cmd, "%s info %s", OCC_BINARY, sj->file);
        CHECK(fixture_run(cmd, out, sizeof out) == 0);
        const char *tm = strstr(out, "\ntotal mass ");
        CHECK(tm != NULL);
        if (tm) CHECK_NEAR(atof(tm + strlen("\ntotal mass ")), sj->mass, 5e-5);
        CHECK_CONTAINS(out, "degrees of freedom 51");

        /* limb segments against the table */
        dl_row ua = row("Upper arm", "SJC", "EJC", sj->sex), th = row("Thigh", "HJC", "KJC", sj->sex),
               sh = row("Shank (alt.)", "KJC", "AJC", sj->sex);
        const char *side[2] = {"r", "l"};
        for (int s = 0; s < 2; s++) {
            char b[64];
            snprintf(b, sizeof b, "upper_arm_%s", side[s]);
            check_segment(m, b, ua, sj->mass);
            snprintf(b, sizeof b, "thigh_%s", side[s]);
            check_segment(m, b, th, sj->mass);
            snprintf(b, sizeof b, "shank_%s", side[s]);
            check_segment(m, b, sh, sj->mass);
        }
        /* the foot: longitudinal axis antero-posterior (x), sagittal -> y, transverse -> z */
        dl_row ft = row("Foot", "HEEL", "TTIP", sj->sex);
        int fb = occ_model_body(m, "foot_r");
        if (fb >= 0) {
            double mf = ft.mass * sj->mass;
            CHECK_NEAR(m->bodies[fb].mass, mf, 1e-9);
            CHECK_REL(m->bodies[fb].inertia[0], mf * pow(ft.r_long * ft.L, 2), 1e-9);
            CHECK_REL(m->bodies[fb].inertia[4], mf * pow(ft.r_sag * ft.L, 2), 1e-9);
            CHECK_REL(m->bodies[fb].inertia[8], mf * pow(ft.r_trans * ft.L, 2), 1e-9);
        }

        /* standing COM height: the world origin is the mid-hip point, 0.039 H + shank + thigh
         * above the floor */
        double com[3];
        world_com(m, com);
        double midh = 0.039 * sj->stature + sh.L + th.L;
        double h_model = com[1] + midh, h_deleva = deleva_com_height(sj->sex, sj->stature);
        printf("%s: standing COM height %.4f m (%.4f H), de Leva %.4f m, difference %+.1f mm\n", sj->file,
               h_model, h_model / sj->stature, h_deleva, 1000 * (h_model - h_deleva));
        CHECK_NEAR(h_model, h_deleva, 0.020);
        CHECK(fabs(com[2]) < 1e-12); /* left-right symmetric */

        check_postures(m, sj->file);

        double e0 = 0, e1 = 0, rise = 0, vmax = 0;
        int rc = energy_run(m, sj->file, &e0, &e1, &rise, &vmax);
        CHECK(rc == 0);
        printf("%s: car_seated 0.2 s, pelvis fixed: energy %.6f -> %.6f J (dissipated %.4f J), largest rise "
               "in a step %.3g J, fastest COM %.3f m/s\n",
               sj->file, e0, e1, e0 - e1, rise, vmax);
        CHECK(rise <= 1e-6);
        CHECK(e1 < e0);
        CHECK(vmax < 10);
        occ_model_free(m);
    }
    return check_report("test_occupant_models");
}
