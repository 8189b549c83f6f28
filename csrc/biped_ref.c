/* C reference for the biped: builds the robot from the flat description
 * that nepso::biped::model::ModelSpec::to_flat writes, with exactly the ODE
 * calls of nepso::biped::model::Robot::build (through nepso::ode::World),
 * in the same order, then replays a torque sequence and records every
 * body's 13-double state after every step.
 *
 * Flat layout (all doubles):
 *   gravity, erp, cfm, mu, soft_erp, soft_cfm, max_contacts,
 *   nbodies, then per body: mass, ixx, iyy, izz, x, y, z
 *   ngeoms, then per geom: kind (0 plane: nx ny nz d | 1 box: body lx ly lz)
 *   njoints, then per joint: kind
 *     0 hinge:     child parent ax ay az (anchor) ux uy uz (axis) lo hi
 *     1 universal: child parent anchor(3) axis1(3) axis2(3) lo1 hi1 lo2 hi2
 * Torques: per step and joint two doubles (hinge: the first only; universal:
 * axis 1, axis 2), joints in creation order.
 * Returns the total contact count, or -1 on a malformed description. */
#include "ode_ref_common.h"

long nepso_ref_biped(const double *flat, long flat_len, const double *torques, int steps,
                     int quick_iters, double dt, double *out_states) {
    nepso_ref_world w;
    dSurfaceParameters s;
    long i = 0, total = 0;
    int nb, ng, nj, k, b;
    int kinds[NEPSO_REF_MAX_OBJECTS];
    dJointID joints[NEPSO_REF_MAX_OBJECTS];
#define NEXT() (i < flat_len ? flat[i++] : (fail = 1, 0.0))
    int fail = 0;
    double g, erp, cfm;

    nepso_ref_init(&w);
    /* World::new installs the default surface first; set_surface replaces it. */
    g = NEXT();
    erp = NEXT();
    cfm = NEXT();
    dWorldSetGravity(w.world, 0, -g, 0);
    dWorldSetERP(w.world, erp);
    dWorldSetCFM(w.world, cfm);
    memset(&s, 0, sizeof s);
    s.mode = dContactSoftERP | dContactSoftCFM;
    s.mu = NEXT();
    s.soft_erp = NEXT();
    s.soft_cfm = NEXT();
    nepso_ref_set_surface(&w, s, (int)NEXT());

    nb = (int)NEXT();
    if (nb > NEPSO_REF_MAX_OBJECTS) fail = 1;
    for (b = 0; b < nb && !fail; b++) {
        dMass m;
        double mass = NEXT(), ixx = NEXT(), iyy = NEXT(), izz = NEXT();
        double x = NEXT(), y = NEXT(), z = NEXT();
        dBodyID body = nepso_ref_body(&w);
        dMassSetParameters(&m, mass, 0, 0, 0, ixx, iyy, izz, 0, 0, 0);
        dBodySetMass(body, &m);
        dBodySetPosition(body, x, y, z);
    }
    ng = (int)NEXT();
    for (k = 0; k < ng && !fail; k++) {
        int kind = (int)NEXT();
        if (kind == 0) {
            double nx = NEXT(), ny = NEXT(), nz = NEXT(), d = NEXT();
            dCreatePlane(w.space, nx, ny, nz, d);
        } else {
            int body = (int)NEXT();
            double lx = NEXT(), ly = NEXT(), lz = NEXT();
            dGeomID geom;
            if (body < 0 || body >= nb) { fail = 1; break; }
            geom = dCreateBox(w.space, lx, ly, lz);
            dGeomSetBody(geom, w.bodies[body]);
        }
    }
    nj = (int)NEXT();
    if (nj > NEPSO_REF_MAX_OBJECTS) fail = 1;
    for (k = 0; k < nj && !fail; k++) {
        int kind = (int)NEXT();
        int c = (int)NEXT(), p = (int)NEXT();
        double a[3], u[3], v[3];
        int q;
        if (c < 0 || c >= nb || p < 0 || p >= nb) { fail = 1; break; }
        for (q = 0; q < 3; q++) a[q] = NEXT();
        for (q = 0; q < 3; q++) u[q] = NEXT();
        kinds[k] = kind;
        if (kind == 0) {
            double lo = NEXT(), hi = NEXT();
            dJointID j = nepso_ref_joint(&w, dJointCreateHinge(w.world, 0));
            dJointAttach(j, w.bodies[c], w.bodies[p]);
            dJointSetHingeAnchor(j, a[0], a[1], a[2]);
            dJointSetHingeAxis(j, u[0], u[1], u[2]);
            dJointSetHingeParam(j, dParamLoStop, lo);
            dJointSetHingeParam(j, dParamHiStop, hi);
            joints[k] = j;
        } else {
            double lo1, hi1, lo2, hi2;
            dJointID j;
            for (q = 0; q < 3; q++) v[q] = NEXT();
            lo1 = NEXT(); hi1 = NEXT(); lo2 = NEXT(); hi2 = NEXT();
            j = nepso_ref_joint(&w, dJointCreateUniversal(w.world, 0));
            dJointAttach(j, w.bodies[c], w.bodies[p]);
            dJointSetUniversalAnchor(j, a[0], a[1], a[2]);
            dJointSetUniversalAxis1(j, u[0], u[1], u[2]);
            dJointSetUniversalAxis2(j, v[0], v[1], v[2]);
            dJointSetUniversalParam(j, dParamLoStop, lo1);
            dJointSetUniversalParam(j, dParamHiStop, hi1);
            dJointSetUniversalParam(j, dParamLoStop2, lo2);
            dJointSetUniversalParam(j, dParamHiStop2, hi2);
            joints[k] = j;
        }
    }
#undef NEXT
    if (fail || i != flat_len) {
        nepso_ref_destroy(&w);
        return -1;
    }
    if (quick_iters) dWorldSetQuickStepNumIterations(w.world, quick_iters);
    for (k = 0; k < steps; k++) {
        const double *t = torques + (long)k * nj * 2;
        int j;
        for (j = 0; j < nj; j++) {
            if (kinds[j] == 0) dJointAddHingeTorque(joints[j], t[2 * j]);
            else dJointAddUniversalTorques(joints[j], t[2 * j], t[2 * j + 1]);
        }
        nepso_ref_step(&w, dt, quick_iters);
        total += w.last_contacts;
        for (b = 0; b < nb; b++) nepso_ref_state(w.bodies[b], out_states + ((long)k * nb + b) * 13);
    }
    nepso_ref_destroy(&w);
    return total;
}
