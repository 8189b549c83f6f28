/* The ODE step floor of biped episodes (benches/search_floor.rs): the
 * robot of biped_ref.c, built from the same flat description with the same
 * calls in the same order, replaying a torque sequence, without recording
 * any state. With `times_ns` non-NULL every part of the episode is timed on
 * CLOCK_MONOTONIC and its nanoseconds are ADDED to:
 *
 *   times_ns[0]  build (nepso_ref_init, bodies, geoms, joints)
 *   times_ns[1]  torques (dJointAddHingeTorque / dJointAddUniversalTorques)
 *   times_ns[2]  collision (dSpaceCollide with the near callback, which
 *                makes the contact joints)
 *   times_ns[3]  the stepper (dWorldStep, or dWorldQuickStep)
 *   times_ns[4]  dJointGroupEmpty
 *   times_ns[5]  destroy
 *
 * and times_ns[6] counts the intervals timed (for the clock's own cost).
 * With times_ns == NULL no clock is read. The build code is biped_ref.c's
 * (kept apart so that the parity test's reference stays as it is).
 * Returns the total contact count, or -1 on a malformed description. */
#include <time.h>
#include "ode_ref_common.h"

static inline long long nepso_floor_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (long long)t.tv_sec * 1000000000LL + t.tv_nsec;
}

/* The build of biped_ref.c; 0 on success. */
static int nepso_floor_build(nepso_ref_world *w, const double *flat, long flat_len, int *kinds,
                             dJointID *joints, int *njoints) {
    dSurfaceParameters s;
    long i = 0;
    int nb, ng, nj, k, b;
#define NEXT() (i < flat_len ? flat[i++] : (fail = 1, 0.0))
    int fail = 0;
    double g, erp, cfm;

    nepso_ref_init(w);
    g = NEXT();
    erp = NEXT();
    cfm = NEXT();
    dWorldSetGravity(w->world, 0, -g, 0);
    dWorldSetERP(w->world, erp);
    dWorldSetCFM(w->world, cfm);
    memset(&s, 0, sizeof s);
    s.mode = dContactSoftERP | dContactSoftCFM;
    s.mu = NEXT();
    s.soft_erp = NEXT();
    s.soft_cfm = NEXT();
    nepso_ref_set_surface(w, s, (int)NEXT());

    nb = (int)NEXT();
    if (nb > NEPSO_REF_MAX_OBJECTS) fail = 1;
    for (b = 0; b < nb && !fail; b++) {
        dMass m;
        double mass = NEXT(), ixx = NEXT(), iyy = NEXT(), izz = NEXT();
        double x = NEXT(), y = NEXT(), z = NEXT();
        dBodyID body = nepso_ref_body(w);
        dMassSetParameters(&m, mass, 0, 0, 0, ixx, iyy, izz, 0, 0, 0);
        dBodySetMass(body, &m);
        dBodySetPosition(body, x, y, z);
    }
    ng = (int)NEXT();
    for (k = 0; k < ng && !fail; k++) {
        int kind = (int)NEXT();
        if (kind == 0) {
            double nx = NEXT(), ny = NEXT(), nz = NEXT(), d = NEXT();
            dCreatePlane(w->space, nx, ny, nz, d);
        } else {
            int body = (int)NEXT();
            double lx = NEXT(), ly = NEXT(), lz = NEXT();
            dGeomID geom;
            if (body < 0 || body >= nb) { fail = 1; break; }
            geom = dCreateBox(w->space, lx, ly, lz);
            dGeomSetBody(geom, w->bodies[body]);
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
            dJointID j = nepso_ref_joint(w, dJointCreateHinge(w->world, 0));
            dJointAttach(j, w->bodies[c], w->bodies[p]);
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
            j = nepso_ref_joint(w, dJointCreateUniversal(w->world, 0));
            dJointAttach(j, w->bodies[c], w->bodies[p]);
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
    *njoints = nj;
    if (fail || i != flat_len) {
        nepso_ref_destroy(w);
        return -1;
    }
    return 0;
}

long nepso_floor_biped(const double *flat, long flat_len, const double *torques, int steps,
                       int quick_iters, double dt, long long *times_ns) {
    nepso_ref_world w;
    int kinds[NEPSO_REF_MAX_OBJECTS];
    dJointID joints[NEPSO_REF_MAX_OBJECTS];
    int nj = 0, k, j;
    long total = 0;
    long long t0 = 0, t1, t2, t3, t4;

    if (times_ns) t0 = nepso_floor_now();
    if (nepso_floor_build(&w, flat, flat_len, kinds, joints, &nj) != 0) return -1;
    if (quick_iters) dWorldSetQuickStepNumIterations(w.world, quick_iters);
    if (times_ns) {
        t1 = nepso_floor_now();
        times_ns[0] += t1 - t0;
        times_ns[6] += 1;
        t0 = t1;
    }
    for (k = 0; k < steps; k++) {
        const double *t = torques + (long)k * nj * 2;
        for (j = 0; j < nj; j++) {
            if (kinds[j] == 0) dJointAddHingeTorque(joints[j], t[2 * j]);
            else dJointAddUniversalTorques(joints[j], t[2 * j], t[2 * j + 1]);
        }
        if (times_ns) {
            /* nepso_ref_step's calls, with the clock read between them. */
            t1 = nepso_floor_now();
            w.last_contacts = 0;
            dSpaceCollide(w.space, &w, nepso_ref_near);
            t2 = nepso_floor_now();
            if (quick_iters) dWorldQuickStep(w.world, dt);
            else dWorldStep(w.world, dt);
            t3 = nepso_floor_now();
            dJointGroupEmpty(w.contacts);
            t4 = nepso_floor_now();
            times_ns[1] += t1 - t0;
            times_ns[2] += t2 - t1;
            times_ns[3] += t3 - t2;
            times_ns[4] += t4 - t3;
            times_ns[6] += 4;
            t0 = t4;
        } else {
            nepso_ref_step(&w, dt, quick_iters);
        }
        total += w.last_contacts;
    }
    nepso_ref_destroy(&w);
    if (times_ns) {
        t1 = nepso_floor_now();
        times_ns[5] += t1 - t0;
        times_ns[6] += 1;
    }
    return total;
}

/* The cost of one clock read, as it lands in a timed interval: the mean
 * of `n` back-to-back differences, in nanoseconds. */
double nepso_floor_clock_ns(int n) {
    long long sum = 0, a, b;
    int i;
    for (i = 0; i < n; i++) {
        a = nepso_floor_now();
        b = nepso_floor_now();
        sum += b - a;
    }
    return n > 0 ? (double)sum / n : 0.0;
}
