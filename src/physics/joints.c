/* joints.c - ODE joints, joint coordinates, passive laws (explicit elastic part, implicit
 * damping rows) and initial postures. */
#include <math.h>
#include <string.h>

#include "physics/sim_internal.h"

/* Joint frame axes in the world at the zero configuration = the child link axes. */
void sim_create_joint(occ_data *d, int j)
{
    const occ_model *m = d->model;
    const occ_joint *jt = &m->joints[j];
    const occ_body *child = &m->bodies[jt->child];
    dBodyID p = d->body[jt->parent], c = d->body[jt->child];
    const double *o = child->link_pos0;
    double axis[3];
    occ_mat_vec(child->link_rot0, jt->axis, axis);
    dJointID id = 0;
    if (d->welded[jt->child]) return; /* moved with the root, no constraint */
    if (d->owner[jt->child] != jt->child) return; /* merged into its parent's ODE body */
    switch (jt->kind) {
    case OCC_JOINTKIND_FIXED:
        id = dJointCreateFixed(d->world, 0);
        dJointAttach(id, p, c);
        dJointSetFixed(id);
        break;
    case OCC_JOINTKIND_REVOLUTE:
    case OCC_JOINTKIND_CONTINUOUS:
        id = dJointCreateHinge(d->world, 0);
        dJointAttach(id, p, c);
        dJointSetHingeAnchor(id, o[0], o[1], o[2]);
        dJointSetHingeAxis(id, axis[0], axis[1], axis[2]);
        /* ODE measures the parent relative to the child: its stops are the negated limits */
        if (jt->kind == OCC_JOINTKIND_REVOLUTE && jt->has_limit) {
            dJointSetHingeParam(id, dParamLoStop, -jt->upper);
            dJointSetHingeParam(id, dParamHiStop, -jt->lower);
        }
        break;
    case OCC_JOINTKIND_PRISMATIC:
        id = dJointCreateSlider(d->world, 0);
        dJointAttach(id, p, c);
        dJointSetSliderAxis(id, axis[0], axis[1], axis[2]);
        if (jt->has_limit) {
            dJointSetSliderParam(id, dParamLoStop, -jt->upper);
            dJointSetSliderParam(id, dParamHiStop, -jt->lower);
        }
        break;
    case OCC_JOINTKIND_SPHERICAL:
        id = dJointCreateBall(d->world, 0);
        dJointAttach(id, p, c);
        dJointSetBallAnchor(id, o[0], o[1], o[2]);
        break;
    case OCC_JOINTKIND_BUSHING:
    case OCC_JOINTKIND_FLOATING:
        break;
    }
    d->constraint[j] = id;
}

/* The rotational damping rows of a 3/6-DOF joint: an AMotor on the joint-frame axes, fixed to
 * the parent, created the first time ODE is asked for one. A joint ODE does not damp has none:
 * even with no rows an attached AMotor would bind its bodies into one island, and a bushing
 * would no longer split ODE's dense solve. */
static dJointID joint_damper(occ_data *d, int j)
{
    if (d->damper[j]) return d->damper[j];
    const occ_joint *jt = &d->model->joints[j];
    if (d->welded[jt->child] || d->owner[jt->child] != jt->child) return 0; /* no joint in ODE */
    dJointID a = dJointCreateAMotor(d->world, 0);
    dJointAttach(a, d->body[jt->parent], d->body[jt->child]);
    dJointSetAMotorMode(a, dAMotorUser);
    dJointSetAMotorNumAxes(a, 3);
    const double *R = d->model->bodies[jt->child].link_rot0;
    for (int k = 0; k < 3; k++) {
        dJointSetAMotorAxis(a, k, 1, R[k], R[3 + k], R[6 + k]);
        dJointSetAMotorParam(a, dParamVel + dParamGroup * k, 0);
        dJointSetAMotorParam(a, dParamFMax + dParamGroup * k, 0);
    }
    d->damper[j] = a;
    return a;
}

const double *occ_data_joint_q(const occ_data *d, int j) { return d->q + 6 * j; }

const double *occ_data_joint_qd(const occ_data *d, int j) { return d->qd + 6 * j; }

const double *occ_data_joint_force(const occ_data *d, int j) { return d->Q + 6 * j; }

/* Rotation and translation of a joint's child frame relative to its zero pose. */
static void joint_transform(const occ_joint *jt, const double *q, double R[9], double t[3])
{
    t[0] = t[1] = t[2] = 0;
    switch (jt->kind) {
    case OCC_JOINTKIND_REVOLUTE:
    case OCC_JOINTKIND_CONTINUOUS:
        occ_mat_axis_angle(jt->axis, q[0], R);
        break;
    case OCC_JOINTKIND_PRISMATIC:
        occ_mat_identity(R);
        for (int i = 0; i < 3; i++) t[i] = jt->axis[i] * q[0];
        break;
    case OCC_JOINTKIND_SPHERICAL:
    case OCC_JOINTKIND_BUSHING:
    case OCC_JOINTKIND_FLOATING:
        occ_euler_to_mat(jt->order, q, R);
        if (jt->n_dof == 6)
            for (int i = 0; i < 3; i++) t[i] = q[3 + i];
        break;
    case OCC_JOINTKIND_FIXED:
        occ_mat_identity(R);
        break;
    }
}

/* Re-places every body from the root by forward kinematics with the stored coordinates. */
void sim_apply_posture(occ_data *d)
{
    const occ_model *m = d->model;
    for (int b = 0; b < m->n_bodies; b++) {
        int j = m->bodies[b].parent_joint;
        if (j < 0) continue;
        const occ_joint *jt = &m->joints[j];
        double pp[3], Rp[9], Rq[9], tq[3], RJ[9], R[9], p[3], off[3];
        link_pose(d, jt->parent, pp, Rp);
        joint_transform(jt, d->q + 6 * j, Rq, tq);
        occ_mat_mul(Rp, jt->origin_rot, RJ);
        occ_mat_mul(RJ, Rq, R);
        occ_mat_vec(Rp, jt->origin_pos, p);
        occ_mat_vec(RJ, tq, off);
        for (int i = 0; i < 3; i++) p[i] += pp[i] + off[i];
        place_body(d, b, p, R);
    }
}

int occ_data_set_joint_position(occ_data *d, int joint, const double *q, int n)
{
    const occ_model *m = d->model;
    if (joint < 0 || joint >= m->n_joints)
        return sim_fail(d, "joint index %d out of range", joint);
    const occ_joint *jt = &m->joints[joint];
    /* a 6-DOF joint given its 3 rotations keeps its translations at 0 (a bushing at rest) */
    int rotations_only = jt->n_dof == 6 && n == 3;
    if (n != jt->n_dof && !rotations_only) {
        return sim_fail(d, "joint '%s' has %d coordinates, %d given%s", jt->name, jt->n_dof, n,
                        jt->n_dof == 6 ? " (3 rotations, or all 6)" : "");
    }
    for (int i = 0; i < n; i++) {
        if (!isfinite(q[i])) {
            return sim_fail(d, "joint '%s': coordinate %d is not finite", jt->name, i);
        }
        if (jt->has_limit && (q[i] < jt->lower || q[i] > jt->upper))
            return sim_fail(d, "joint '%s': initial coordinate %g is outside its limits [%g, %g]", jt->name,
                        q[i], jt->lower, jt->upper);
        d->q[6 * joint + i] = q[i];
    }
    for (int i = n; rotations_only && i < 6; i++) d->q[6 * joint + i] = 0;
    sim_apply_posture(d);
    return sim_update_joints(d) || sim_start_muscles(d) || sim_damping_refresh(d);
}

/* Coordinates and rates of a joint from the body states; for 3/6-DOF joints also the joint
 * frame RJ (world) and the Euler rate matrix E. Returns 0 at a gimbal lock. */
static int joint_coordinates(const occ_data *d, int j, double *q, double *qd, double RJ[9],
                             double E[9], double w_rel[3])
{
    const occ_joint *jt = &d->model->joints[j];
    dJointID c = d->constraint[j];
    switch (jt->kind) {
    case OCC_JOINTKIND_FIXED:
        return 1;
    /* ODE's hinge angle and slider position are of the parent relative to the child: the
     * URDF coordinate (child relative to parent) is their negative */
    case OCC_JOINTKIND_REVOLUTE:
    case OCC_JOINTKIND_CONTINUOUS:
        q[0] = -dJointGetHingeAngle(c);
        qd[0] = -dJointGetHingeAngleRate(c);
        return 1;
    case OCC_JOINTKIND_PRISMATIC:
        q[0] = -dJointGetSliderPosition(c);
        qd[0] = -dJointGetSliderPositionRate(c);
        return 1;
    default:
        break;
    }
    double pp[3], Rp[9], pc[3], Rc[9], Rrel[9], dw[3];
    link_pose(d, jt->parent, pp, Rp);
    link_pose(d, jt->child, pc, Rc);
    occ_mat_mul(Rp, jt->origin_rot, RJ);
    occ_mat_tmul(RJ, Rc, Rrel);
    occ_mat_to_euler_rates(jt->order, Rrel, q, E);
    const dReal *wp = dBodyGetAngularVel(d->body[jt->parent]);
    const dReal *wc = dBodyGetAngularVel(d->body[jt->child]);
    for (int i = 0; i < 3; i++) dw[i] = wc[i] - wp[i];
    occ_mat_tvec(RJ, dw, w_rel);
    if (!occ_solve3(E, w_rel, qd)) return 0;
    if (jt->n_dof == 6) {
        /* translation of the child origin from the joint origin, in the joint frame */
        double jo[3], rel[3], vrel[3];
        dVector3 vc, vp;
        occ_mat_vec(Rp, jt->origin_pos, jo);
        for (int i = 0; i < 3; i++) rel[i] = pc[i] - (pp[i] + jo[i]);
        occ_mat_tvec(RJ, rel, q + 3);
        dBodyGetPointVel(d->body[jt->child], pc[0], pc[1], pc[2], vc);
        dBodyGetPointVel(d->body[jt->parent], pc[0], pc[1], pc[2], vp);
        for (int i = 0; i < 3; i++) vrel[i] = vc[i] - vp[i];
        occ_mat_tvec(RJ, vrel, qd + 3);
    }
    return 1;
}

static void transpose3(const double A[9], double T[9])
{
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) T[3 * k + i] = A[3 * i + k];
}

/* Gives ODE a joint axis's implicit damping coefficient when it changed (0: motor off). */
static void set_damping(occ_data *d, int j, int k, double c)
{
    const occ_joint *jt = &d->model->joints[j];
    if (c == d->jc[j].c_set[k]) return;
    d->jc[j].c_set[k] = c;
    double fmax = c > 0 ? dInfinity : 0;
    if (jt->n_dof != 1) {
        if (!d->damper[j] && c == 0) return; /* no rows asked, none made */
        dJointID id = joint_damper(d, j);
        if (!id) return;
        dJointSetAMotorParam(id, dParamFMax + dParamGroup * k, fmax);
        if (c > 0) dJointSetAMotorParam(id, dParamCFM + dParamGroup * k, 1 / c);
        return;
    }
    dJointID id = d->constraint[j];
    if (jt->kind == OCC_JOINTKIND_PRISMATIC) {
        dJointSetSliderParam(id, dParamVel, 0);
        dJointSetSliderParam(id, dParamFMax, fmax);
        if (c > 0) dJointSetSliderParam(id, dParamCFM, 1 / c);
    } else {
        dJointSetHingeParam(id, dParamVel, 0);
        dJointSetHingeParam(id, dParamFMax, fmax);
        if (c > 0) dJointSetHingeParam(id, dParamCFM, 1 / c);
    }
}

/* Routes a joint axis's damping c and its implicit-stiffness term c_stiff (h times the tangent
 * stiffness) and returns the part to apply explicitly: both to the joint-space solve for stiff
 * joints, c alone explicitly for the other joints of free bodies (applied explicitly, h k would
 * only dissipate and lower the spring's stability limit h^2 k / I from 4 to 4/3), otherwise (the
 * ode_damping_rows option, a joint onto a kinematic body) both to ODE's rows. */
static double give_damping(occ_data *d, int j, int k, double c, double c_stiff)
{
    double explicit_c = 0;
    if (!d->def.ode_damping_rows) {
        int first = d->dt.joint_dof[j];
        if (first >= 0) d->dt.D[first + k] = c + c_stiff;
        if (d->dt.joint_explicit[j]) explicit_c = c;
        if (first >= 0 || d->dt.joint_explicit[j]) { set_damping(d, j, k, 0); return explicit_c; }
    }
    set_damping(d, j, k, c + c_stiff);
    return explicit_c;
}

/* Applies a joint's explicit passive forces and sets its implicit damping rows, from the
 * coordinates computed at the end of the previous step (the state has not changed since). */
int sim_apply_passive(occ_data *d, int j, double h)
{
    const occ_joint *jt = &d->model->joints[j];
    if (jt->n_laws == 0 || jt->kind == OCC_JOINTKIND_FIXED) return 1;
    const double *q = d->q + 6 * j, *qd = d->qd + 6 * j, *RJ = d->jc[j].RJ, *E = d->jc[j].E;
    const double *Qel = d->jc[j].Qel;
    double c_law[6] = {0}, c_stiff[6] = {0};
    for (int l = 0; l < jt->n_laws; l++) {
        const occ_passive_law *law = &jt->laws[l];
        c_law[law->dof] = law->damping + (law->dof < 3 ? d->extra_damping : 0);
        c_stiff[law->dof] = d->def.implicit_stiffness ? h * d->jc[j].k_tan[law->dof] : 0;
    }
    dBodyID p = d->body[jt->parent], c = d->body[jt->child];
    if (jt->n_dof == 1) {
        dJointID id = d->constraint[j];
        /* at a stop ODE would apply a powered motor's full force explicitly: switch it off there */
        int at_stop = jt->has_limit && (q[0] >= jt->upper || q[0] <= jt->lower);
        double c_given = at_stop ? give_damping(d, j, 0, 0, 0) : give_damping(d, j, 0, c_law[0], c_stiff[0]);
        double Q = Qel[0] - c_given * qd[0];
        if (jt->kind == OCC_JOINTKIND_PRISMATIC)
            dJointAddSliderForce(id, -Q); /* ODE pushes the parent along +axis */
        else
            dJointAddHingeTorque(id, -Q);
        return 1;
    }
    /* rotations: tau with E^T tau = Q (power-consistent), in the joint frame, then world */
    double Et[9], tau[3], tw[3];
    transpose3(E, Et);
    if (!occ_solve3(Et, Qel, tau)) return 0;
    /* damping on the relative angular velocity about the joint-frame axes */
    for (int k = 0; k < 3; k++) tau[k] -= give_damping(d, j, k, c_law[k], c_stiff[k]) * d->jc[j].w_rel[k];
    occ_mat_vec(RJ, tau, tw);
    dBodyAddTorque(c, tw[0], tw[1], tw[2]);
    dBodyAddTorque(p, -tw[0], -tw[1], -tw[2]);
    if (jt->n_dof == 6) {
        /* bushing translations: the explicit spring at the child origin, the damper explicit
         * too, or (a stiff bushing) with k h in the joint-space solve; never ODE rows */
        double F[3], Fw[3], pc[3], Rc[9];
        int first = d->def.ode_damping_rows ? -1 : d->dt.joint_dof[j];
        for (int k = 0; k < 3; k++) F[k] = Qel[3 + k];
        for (int l = 0; l < jt->n_laws; l++) {
            int a = jt->laws[l].dof;
            if (a < 3) continue;
            if (first >= 0) d->dt.D[first + a] = c_law[a] + c_stiff[a];
            else F[a - 3] -= c_law[a] * qd[a];
        }
        occ_mat_vec(RJ, F, Fw);
        link_pose(d, jt->child, pc, Rc);
        dBodyAddForceAtPos(c, Fw[0], Fw[1], Fw[2], pc[0], pc[1], pc[2]);
        dBodyAddForceAtPos(p, -Fw[0], -Fw[1], -Fw[2], pc[0], pc[1], pc[2]);
    }
    return 1;
}

/* Joint coordinates, rates and passive forces at the current state, for output. */
int sim_update_joints(occ_data *d)
{
    const occ_model *m = d->model;
    for (int j = 0; j < m->n_joints; j++) {
        const occ_joint *jt = &m->joints[j];
        double *q = d->q + 6 * j, *qd = d->qd + 6 * j, *Q = d->Q + 6 * j;
        double *w_rel = d->jc[j].w_rel;
        if (!joint_coordinates(d, j, q, qd, d->jc[j].RJ, d->jc[j].E, w_rel)) {
            return sim_fail(d, "t = %.6f s: joint '%s': coordinates are singular (gimbal lock of the %c%c%c order)",
                        d->time, jt->name, 'x' + jt->order[0], 'x' + jt->order[1], 'x' + jt->order[2]);
        }
        for (int k = 0; k < 6; k++) Q[k] = 0;
        for (int l = 0; l < jt->n_laws; l++) {
            const occ_passive_law *law = &jt->laws[l];
            int a = law->dof;
            /* the elastic part drives the next step; damping acts on the relative angular
             * velocity about the joint-frame axis */
            double rate = (jt->n_dof >= 3 && a < 3) ? w_rel[a] : qd[a];
            d->jc[j].Qel[a] = occ_passive_moment(law, q[a], 0, &d->jc[j].k_tan[a]);
            Q[a] = d->jc[j].Qel[a] - law->damping * rate;
        }
    }
    return 0;
}
