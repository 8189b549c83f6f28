/* C reference: a tumbling box dropped on a plane, settling with contacts.
 * Mirrors nepso::ode::scenes::box_on_plane call for call. */
#include "ode_ref_common.h"

/* Runs `steps` steps (quick_iters 0: dWorldStep, else dWorldQuickStep with
 * that many iterations), writes the body state (13 doubles: position,
 * quaternion, linear and angular velocity) to out13 and returns the total
 * number of contact joints created. */
long nepso_ref_box_on_plane(int quick_iters, int steps, double *out13) {
    nepso_ref_world w;
    dSurfaceParameters s;
    dMass m;
    dBodyID b;
    dGeomID g;
    long total = 0;
    int k;
    const dReal q[4] = {0.9, 0.3, 0.2, 0.1};

    nepso_ref_init(&w);
    memset(&s, 0, sizeof s);
    s.mode = dContactSoftERP | dContactSoftCFM | dContactBounce;
    s.mu = 0.8;
    s.soft_erp = 0.2;
    s.soft_cfm = 1e-4;
    s.bounce = 0.2;
    s.bounce_vel = 0.1;
    nepso_ref_set_surface(&w, s, 4);

    dWorldSetGravity(w.world, 0, 0, -9.81);
    dWorldSetERP(w.world, 0.2);
    dWorldSetCFM(w.world, 1e-5);
    dCreatePlane(w.space, 0, 0, 1, 0);
    b = nepso_ref_body(&w);
    dMassSetBoxTotal(&m, 1.0, 0.2, 0.3, 0.1);
    dBodySetMass(b, &m);
    dBodySetPosition(b, 0, 0, 0.4);
    dBodySetQuaternion(b, q);
    dBodySetLinearVel(b, 0.3, 0, 0);
    dBodySetAngularVel(b, 1.0, -2.0, 0.5);
    g = dCreateBox(w.space, 0.2, 0.3, 0.1);
    dGeomSetBody(g, b);
    if (quick_iters) dWorldSetQuickStepNumIterations(w.world, quick_iters);

    for (k = 0; k < steps; k++) {
        nepso_ref_step(&w, 0.001, quick_iters);
        total += w.last_contacts;
    }
    nepso_ref_state(b, out13);
    nepso_ref_destroy(&w);
    return total;
}
