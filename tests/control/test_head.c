/* test_head.c - the head-sensing loops against closed forms, with the head of neck_m50 driven
 * kinematically: a pitch ramp theta(t) = 0.2 rad (t - 50 ms) / 100 ms about the T1 origin
 * (so that the T1 -> head CG vector turns by exactly theta), the vertebrae following freely.
 *  - Putra APF: the channel apf_angle equals theta(t) (1e-9 rad) and apf_u equals
 *    KP (-theta) + KD (-theta') at t - 15 ms (1e-12), with the published gains converted;
 *    the excitation of the muscle with the largest flexion tuning equals |apf_u| (the tuning
 *    is normalised to 1).
 *  - Happee VCR: the moment channel equals -(G_sc w_canal + G_ton theta) at t - 20 ms, where
 *    w_canal is recomputed here by discretising the canal transfer function (neuro.h) and
 *    dividing by its mid-band gain (1e-9 N m).
 *  - Zheng vestibular loop: the vestibular signal about z equals the formula of control.h
 *    recomputed from the public vestibular sensor on the same samples (1e-9 N m); 150 ms into
 *    the held 0.2 rad extension it has the extension's sign and lies between 1 and 2.5 times
 *    the static tilt term G_o * otolith_scale * theta (the otolith's gain at a few Hz exceeds
 *    its DC gain: kA = 1.12 and the fractional term, neuro.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "occusim/control.h"
#include "occusim/occusim.h"

static char err[1024];
static const double H = 1e-3;

static double theta_of(double t) { return t <= 0.05 ? 0 : t >= 0.15 ? 0.2 : 0.2 * (t - 0.05) / 0.1; }
static double rate_of(double t) { return t < 0.05 || t > 0.15 ? 0 : 2.0; }
static int near_corner(double t) { return fabs(t - 0.05) < 1.5e-3 || fabs(t - 0.15) < 1.5e-3; }

static int channel(const occ_controller_set *s, const char *name)
{
    for (int i = 0; i < occ_controller_set_n_channels(s); i++)
        if (strcmp(occ_controller_set_channel_name(s, i), name) == 0) return i;
    return -1;
}

/* The Zheng vestibular signal about world z from the public sensor (control.h's formula). */
static double zheng_expect(occ_vestibular *v, const occ_model *m, const occ_data *d, int head,
                           const occ_zheng_def *p, const double f_ref[3], const double oto_ref[3], double dc)
{
    occ_kinematics k;
    occ_data_point_kinematics(d, head, m->points[occ_model_point(m, "head_cg")].pos, &k);
    double wb[3], fb[3], fe[3], tilt[3], R_w[3], R_t[3];
    for (int i = 0; i < 3; i++) wb[i] = k.rot[0 + i] * k.angvel[0] + k.rot[3 + i] * k.angvel[1] + k.rot[6 + i] * k.angvel[2];
    occ_specific_force(k.rot, k.acc, occ_data_gravity(d), fb);
    occ_vestibular_out o;
    occ_vestibular_step(v, wb, fb, &o);
    occ_canal_def canal = occ_canal_def_default(OCC_AFFERENT_REGULAR);
    double cg = occ_canal_midband_gain(&canal) * 180 / M_PI;
    for (int i = 0; i < 3; i++) fe[i] = f_ref[i] + (o.otolith[i] - oto_ref[i]) / dc;
    if (occ_tilt_from_gia(fe, f_ref, 0.1 * OCC_STANDARD_GRAVITY, tilt)) tilt[0] = tilt[1] = tilt[2] = 0;
    double wh[3] = {o.canal[0] / cg, o.canal[1] / cg, o.canal[2] / cg};
    for (int i = 0; i < 3; i++) {
        R_w[i] = k.rot[3 * i] * wh[0] + k.rot[3 * i + 1] * wh[1] + k.rot[3 * i + 2] * wh[2];
        R_t[i] = k.rot[3 * i] * tilt[0] + k.rot[3 * i + 1] * tilt[1] + k.rot[3 * i + 2] * tilt[2];
    }
    return p->G_s * p->canal_scale * R_w[2] + p->G_o * p->otolith_scale * R_t[2];
}

int main(void)
{
    occ_model *m = occ_model_load("models/neck_m50.urdf", err, sizeof err);
    CHECK(m != NULL);
    if (!m) return check_report("test_head");
    occ_sim_def def = occ_sim_def_default();
    def.step = H;
    occ_data *d = occ_data_create(m, &def, err, sizeof err);
    int head = occ_model_body(m, "head");
    occ_signal_def sd = occ_signal_def_default();
    sd.kind = OCC_SIGNAL_RAMP;
    sd.amplitude = 0.2;
    sd.start = 0.05;
    sd.duration = 0.1;
    occ_signal *rz = occ_signal_create(&sd, "test", err, sizeof err);
    occ_motion mo;
    memset(&mo, 0, sizeof mo);
    mo.dof[5] = rz;
    for (int i = 0; i < 3; i++) mo.pivot[i] = -m->bodies[head].link_pos0[i]; /* the T1 origin */
    CHECK(occ_data_drive(d, head, &mo) == 0);

    occ_controller_def cd[2] = {occ_controller_def_default(OCC_CTRL_PUTRA), occ_controller_def_default(OCC_CTRL_HAPPEE)};
    cd[0].putra.mlf = 0;
    cd[1].baseline.postural = OCC_POSTURAL_NONE;
    cd[1].baseline.cocontraction = 0;
    /* the delays as given (no hold lead): the closed forms below sample whole steps back */
    occ_controller_def lead = cd[1];
    cd[0].hold_lead = cd[1].hold_lead = 0;
    occ_controller_set *s = occ_controller_set_create(m, d, cd, 1, H, err, sizeof err);
    occ_controller_set *sh = occ_controller_set_create(m, d, cd + 1, 1, H, err, sizeof err);
    /* the default lead of half a step: 19.5 ms, halfway between the samples 19 and 20 back */
    occ_controller_set *sl = occ_controller_set_create(m, d, &lead, 1, H, err, sizeof err);
    occ_controller_def zd = occ_controller_def_default(OCC_CTRL_ZHENG);
    zd.baseline.postural = OCC_POSTURAL_NONE;
    zd.hold_lead = 0;
    occ_controller_set *sz = occ_controller_set_create(m, d, &zd, 1, H, err, sizeof err);
    CHECK(s != NULL && sh != NULL && sz != NULL && sl != NULL);
    if (!s || !sh || !sl) {
        fprintf(stderr, "%s\n", err);
        return check_report("test_head");
    }
    int c_angle = channel(s, "ctrl.putra.apf_angle"), c_u = channel(s, "ctrl.putra.apf_u");
    int c_m = channel(sh, "ctrl.happee.vcr_moment_ap");
    CHECK(c_angle >= 0 && c_u >= 0 && c_m >= 0);

    /* the flexion tuning's prime mover */
    occ_chain_def ch = {"head", ""};
    occ_synergy_info syn;
    CHECK(occ_synergy_compute(m, d, &ch, &syn, err, sizeof err) == 0);
    int prime = 0;
    for (int i = 0; i < m->n_muscles; i++)
        if (syn.pattern[OCC_DIR_FLEXION][i] > syn.pattern[OCC_DIR_FLEXION][prime]) prime = i;

    /* the canal of the Happee controller, rebuilt from neuro.h */
    occ_canal_def canal = occ_canal_def_default(OCC_AFFERENT_REGULAR);
    occ_tf tf;
    occ_ss ss;
    occ_lti lti;
    occ_lti_def ld = occ_lti_def_default();
    ld.step = H;
    CHECK(occ_canal_tf(&canal, &tf, err, sizeof err) == 0);
    CHECK(occ_ss_from_tf(&tf, &ss, err, sizeof err) == 0);
    CHECK(occ_lti_init(&lti, &ss, &ld, err, sizeof err) == 0);
    occ_lti_state cs;
    occ_lti_zero(&lti, &cs);
    double gain = occ_canal_midband_gain(&canal) * 180 / M_PI, w_hist[400] = {0};

    /* Zheng's vestibular sensor, rebuilt: the same filters on the same samples */
    occ_vestibular vest;
    occ_vestibular_def vd = occ_vestibular_def_default(OCC_AFFERENT_REGULAR);
    vd.disc.step = H;
    CHECK(occ_vestibular_init(&vest, &vd, err, sizeof err) == 0);
    double f_ref[3], oto_ref[3], oto_dc, z_expect = 0;
    {
        occ_vestibular probe = vest;
        double w0[3] = {0, 0, 0}, f1[3] = {1, 1, 1}, a0[3] = {0, 0, 0};
        occ_vestibular_out o;
        occ_vestibular_settle(&probe, w0, f1);
        occ_vestibular_step(&probe, w0, f1, &o);
        oto_dc = o.otolith[0];
        occ_kinematics k0;
        occ_data_point_kinematics(d, head, m->points[occ_model_point(m, "head_cg")].pos, &k0);
        occ_specific_force(k0.rot, a0, occ_data_gravity(d), f_ref);
        occ_vestibular_settle(&vest, w0, f_ref);
        probe = vest;
        occ_vestibular_step(&probe, w0, f_ref, &o);
        memcpy(oto_ref, o.otolith, sizeof oto_ref);
    }

    double worst_angle = 0, worst_u = 0, worst_prime = 0, worst_m = 0, worst_lead = 0;
    for (int k = 0; k < 300; k++) {
        double t = k * H;
        CHECK(occ_controller_step(s, m, d) == 0);
        CHECK(occ_controller_step(sh, m, d) == 0);
        CHECK(occ_controller_step(sl, m, d) == 0);
        CHECK(occ_controller_step(sz, m, d) == 0);
        worst_angle = fmax(worst_angle, fabs(occ_controller_set_channel_value(s, c_angle) - theta_of(t)));
        double td = t - 0.015;
        if (!near_corner(td)) {
            double expect = cd[0].putra.apf_kp * -theta_of(td) + cd[0].putra.apf_kd * -rate_of(td);
            double got = occ_controller_set_channel_value(s, c_u);
            worst_u = fmax(worst_u, fabs(got - expect));
            double ue = fmax(m->muscles[prime].mech.p.minimum_activation, fabs(expect));
            worst_prime = fmax(worst_prime, fabs(occ_controller_set_excitation(s, prime) - ue));
        }
        /* the canal estimate of the head's pitch rate from the same samples of the head's
         * angular velocity (body z = world z: the head turns about z only) */
        occ_kinematics kh;
        const double o[3] = {0, 0, 0};
        occ_data_point_kinematics(d, head, o, &kh);
        w_hist[k] = occ_lti_step(&lti, &cs, kh.angvel[2]) / gain;
        z_expect = zheng_expect(&vest, m, d, head, &zd.zheng, f_ref, oto_ref, oto_dc);
        if (k >= 20) {
            const occ_happee_def *hp = &cd[1].happee;
            double expect = -(hp->G_sc[0] * w_hist[k - 20] + hp->G_ton[0] * theta_of(t - 0.020));
            worst_m = fmax(worst_m, fabs(occ_controller_set_channel_value(sh, c_m) - expect));
            double w_mid = 0.5 * (w_hist[k - 19] + w_hist[k - 20]);
            double th_mid = 0.5 * (theta_of(t - 0.019) + theta_of(t - 0.020));
            double expect_lead = -(hp->G_sc[0] * w_mid + hp->G_ton[0] * th_mid);
            worst_lead = fmax(worst_lead, fabs(occ_controller_set_channel_value(sl, c_m) - expect_lead));
        }
        CHECK(occ_step(m, d) == 0);
    }
    double vz = occ_controller_set_channel_value(sz, channel(sz, "ctrl.zheng.vest_z"));
    double tilt_term = zd.zheng.G_o * zd.zheng.otolith_scale * 0.2;
    printf("Zheng: vestibular signal 150 ms into the 0.2 rad hold %.4f N m, recomputed %.4f; static tilt term "
           "G_o * scale * theta = %.4f\n", vz, z_expect, tilt_term);
    CHECK_NEAR(vz, z_expect, 1e-9);
    CHECK(vz > tilt_term && vz < 2.5 * tilt_term);
    occ_controller_set_free(sz);
    printf("VCR: worst |moment - closed form| %.2e N m\n", worst_m);
    CHECK(worst_m < 1e-9);
    printf("VCR with the half-step hold lead: worst |moment - closed form| %.2e N m\n", worst_lead);
    CHECK(worst_lead < 1e-9);
    printf("APF: worst |angle - theta| %.2e rad, |u - closed form| %.2e, prime mover excitation %.2e\n",
           worst_angle, worst_u, worst_prime);
    CHECK(worst_angle < 1e-9);
    CHECK(worst_u < 1e-12);
    CHECK(worst_prime < 1e-12);
    occ_synergy_info_free(&syn);
    occ_controller_set_free(s);
    occ_controller_set_free(sh);
    occ_controller_set_free(sl);
    occ_data_free(d);
    occ_signal_free(rz);
    occ_model_free(m);
    return check_report("test_head");
}
