/* C reference: an 11-body, 10-hinge two-legged figure (torso; per leg a
 * hip-roll link, thigh, shank, ankle link and box foot) under PD control
 * toward a triangle-wave target, feet and torso colliding with the ground
 * only. Biped-sized load for the parity benchmark (not the paper's robot).
 * Mirrors nepso::ode::scenes::legs11 call for call. */
#include "ode_ref_common.h"

#define L11_BODIES 11
#define L11_JOINTS 10
#define L11_KP 50.0
#define L11_KD 2.0
#define L11_GROUND 1UL
#define L11_ROBOT 2UL

static double legs_wave(int k, int j) {
    double phase = (double)((k + 37 * j) % 400) / 400.0;
    double d = phase - 0.5;
    if (d < 0) d = -d;
    return 4.0 * d - 1.0;
}

static dBodyID l11_body(nepso_ref_world *w, double mass, double lx, double ly, double lz,
                        int point, double x, double y, double z) {
    dMass m;
    dBodyID b = nepso_ref_body(w);
    if (point) dMassSetParameters(&m, mass, 0, 0, 0, 1e-3, 1e-3, 1e-3, 0, 0, 0);
    else dMassSetBoxTotal(&m, mass, lx, ly, lz);
    dBodySetMass(b, &m);
    dBodySetPosition(b, x, y, z);
    return b;
}

static void l11_geom(nepso_ref_world *w, dBodyID b, double lx, double ly, double lz) {
    dGeomID g = dCreateBox(w->space, lx, ly, lz);
    dGeomSetBody(g, b);
    dGeomSetCategoryBits(g, L11_ROBOT);
    dGeomSetCollideBits(g, L11_GROUND);
}

static dJointID l11_hinge(nepso_ref_world *w, dBodyID b1, dBodyID b2, double x, double y,
                          double z, double ax, double ay) {
    dJointID h = nepso_ref_joint(w, dJointCreateHinge(w->world, 0));
    dJointAttach(h, b1, b2);
    dJointSetHingeAnchor(h, x, y, z);
    dJointSetHingeAxis(h, ax, ay, 0);
    dJointSetHingeParam(h, dParamLoStop, -1.2);
    dJointSetHingeParam(h, dParamHiStop, 1.2);
    return h;
}

/* Writes 11*13 body-state doubles to `out`; returns the total number of
 * contact joints. */
long nepso_ref_legs11(int quick_iters, int steps, double *out) {
    nepso_ref_world w;
    dSurfaceParameters s;
    dBodyID torso;
    dJointID h[L11_JOINTS];
    dGeomID ground;
    long total = 0;
    int i, k, side;

    nepso_ref_init(&w);
    memset(&s, 0, sizeof s);
    s.mode = dContactSoftERP | dContactSoftCFM;
    s.mu = 1.0;
    s.soft_erp = 0.2;
    s.soft_cfm = 1e-5;
    nepso_ref_set_surface(&w, s, 4);

    dWorldSetGravity(w.world, 0, 0, -9.81);
    dWorldSetERP(w.world, 0.2);
    dWorldSetCFM(w.world, 1e-5);
    ground = dCreatePlane(w.space, 0, 0, 1, 0);
    dGeomSetCategoryBits(ground, L11_GROUND);
    dGeomSetCollideBits(ground, L11_ROBOT);

    torso = l11_body(&w, 10.0, 0.3, 0.2, 0.4, 0, 0, 0, 1.08);
    l11_geom(&w, torso, 0.3, 0.2, 0.4);
    for (side = 0; side < 2; side++) {
        double y = side == 0 ? 0.1 : -0.1;
        dBodyID hip = l11_body(&w, 0.5, 0, 0, 0, 1, 0, y, 0.88);
        dBodyID thigh = l11_body(&w, 3.0, 0.05, 0.05, 0.4, 0, 0, y, 0.68);
        dBodyID shank = l11_body(&w, 2.0, 0.05, 0.05, 0.4, 0, 0, y, 0.28);
        dBodyID ankle = l11_body(&w, 0.2, 0, 0, 0, 1, 0, y, 0.08);
        dBodyID foot = l11_body(&w, 1.0, 0.2, 0.1, 0.05, 0, 0, y, 0.025);
        l11_geom(&w, foot, 0.2, 0.1, 0.05);
        h[5 * side + 0] = l11_hinge(&w, torso, hip, 0, y, 0.88, 1, 0);
        h[5 * side + 1] = l11_hinge(&w, hip, thigh, 0, y, 0.88, 0, 1);
        h[5 * side + 2] = l11_hinge(&w, thigh, shank, 0, y, 0.48, 0, 1);
        h[5 * side + 3] = l11_hinge(&w, shank, ankle, 0, y, 0.08, 0, 1);
        h[5 * side + 4] = l11_hinge(&w, ankle, foot, 0, y, 0.08, 1, 0);
    }
    if (quick_iters) dWorldSetQuickStepNumIterations(w.world, quick_iters);

    for (k = 0; k < steps; k++) {
        for (i = 0; i < L11_JOINTS; i++) {
            double target = 0.3 * legs_wave(k, i);
            double a = dJointGetHingeAngle(h[i]);
            double r = dJointGetHingeAngleRate(h[i]);
            dJointAddHingeTorque(h[i], L11_KP * (target - a) - L11_KD * r);
        }
        nepso_ref_step(&w, 0.001, quick_iters);
        total += w.last_contacts;
    }
    for (i = 0; i < L11_BODIES; i++) nepso_ref_state(w.bodies[i], out + 13 * i);
    nepso_ref_destroy(&w);
    return total;
}
