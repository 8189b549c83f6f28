/* C reference: a chain of 5 capsule links hanging from a hinge to the
 * world, alternating hinge axes, stops with ERP/CFM, a motor on the first
 * joint and torques added every step; non-adjacent links may collide.
 * Mirrors nepso::ode::scenes::hinge_chain call for call. */
#include "ode_ref_common.h"

#define LINKS 5

/* The torque added to joint j at step k: a triangle wave of amplitude 1.0
 * N m, computed with exact integer arithmetic and one rounding per
 * operation so that Rust reproduces it bit for bit. */
static double chain_torque(int k, int j) {
    double phase = (double)((k + 37 * j) % 400) / 400.0;
    double d = phase - 0.5;
    if (d < 0) d = -d;
    return 4.0 * d - 1.0;
}

/* Writes LINKS*13 body-state doubles, then LINKS hinge angles, then LINKS
 * hinge rates, to `out`; returns the total number of contact joints. */
long nepso_ref_hinge_chain(int quick_iters, int steps, double *out) {
    nepso_ref_world w;
    dSurfaceParameters s;
    dMass m;
    dBodyID b[LINKS];
    dJointID h[LINKS];
    long total = 0;
    int i, k;

    nepso_ref_init(&w);
    memset(&s, 0, sizeof s);
    s.mode = dContactSoftERP | dContactSoftCFM;
    s.mu = 0.5;
    s.soft_erp = 0.2;
    s.soft_cfm = 1e-5;
    nepso_ref_set_surface(&w, s, 4);

    dWorldSetGravity(w.world, 0, 0, -9.81);
    dWorldSetERP(w.world, 0.2);
    dWorldSetCFM(w.world, 1e-5);
    dCreatePlane(w.space, 0, 0, 1, 0);
    for (i = 0; i < LINKS; i++) {
        dGeomID g;
        b[i] = nepso_ref_body(&w);
        dMassSetBoxTotal(&m, 0.5, 0.05, 0.05, 0.3);
        dBodySetMass(b[i], &m);
        dBodySetPosition(b[i], 0, 0, 1.5 - 0.15 - 0.3 * i);
        g = dCreateCapsule(w.space, 0.03, 0.24);
        dGeomSetBody(g, b[i]);
    }
    dBodySetAngularVel(b[0], 0, 2.0, 0);
    for (i = 0; i < LINKS; i++) {
        dReal ax = (i % 2 == 0) ? 0 : 1;
        dReal ay = (i % 2 == 0) ? 1 : 0;
        h[i] = nepso_ref_joint(&w, dJointCreateHinge(w.world, 0));
        dJointAttach(h[i], b[i], i == 0 ? 0 : b[i - 1]);
        dJointSetHingeAnchor(h[i], 0, 0, 1.5 - 0.3 * i);
        dJointSetHingeAxis(h[i], ax, ay, 0);
        if (i > 0) {
            dJointSetHingeParam(h[i], dParamLoStop, -0.5);
            dJointSetHingeParam(h[i], dParamHiStop, 0.5);
            dJointSetHingeParam(h[i], dParamStopERP, 0.3);
            dJointSetHingeParam(h[i], dParamStopCFM, 1e-4);
        }
    }
    dJointSetHingeParam(h[0], dParamVel, 0.5);
    dJointSetHingeParam(h[0], dParamFMax, 0.3);
    if (quick_iters) dWorldSetQuickStepNumIterations(w.world, quick_iters);

    for (k = 0; k < steps; k++) {
        for (i = 0; i < LINKS; i++) dJointAddHingeTorque(h[i], chain_torque(k, i));
        nepso_ref_step(&w, 0.001, quick_iters);
        total += w.last_contacts;
    }
    for (i = 0; i < LINKS; i++) nepso_ref_state(b[i], out + 13 * i);
    for (i = 0; i < LINKS; i++) out[13 * LINKS + i] = dJointGetHingeAngle(h[i]);
    for (i = 0; i < LINKS; i++) out[14 * LINKS + i] = dJointGetHingeAngleRate(h[i]);
    nepso_ref_destroy(&w);
    return total;
}
