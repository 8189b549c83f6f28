/* Shared helpers of the C reference programs (linked into tests and
 * benches only). They make exactly the ODE calls that nepso::ode::World
 * makes, in the same order, so that Rust and C results are bit-identical:
 *
 *   create:  dWorldCreate, dThreadingAllocateSelfThreadedImplementation,
 *            dWorldSetStepThreadingImplementation, dSimpleSpaceCreate(0),
 *            dJointGroupCreate(0)
 *   step:    dSpaceCollide (near callback below), dWorldStep or
 *            dWorldQuickStep, dJointGroupEmpty
 *   destroy: dJointGroupDestroy, dSpaceDestroy, dJointDestroy (each, in
 *            creation order), dBodyDestroy (each), dWorldDestroy,
 *            dThreadingFreeImplementation
 *
 * ODE must already be initialised (nepso::ode::init()); these programs never
 * call dInitODE2/dCloseODE, whose counters the Rust side owns. */
#ifndef NEPSO_ODE_REF_COMMON_H
#define NEPSO_ODE_REF_COMMON_H

#include <string.h>
#include <ode/ode.h>

#define NEPSO_REF_MAX_CONTACTS 64
#define NEPSO_REF_MAX_OBJECTS 64

typedef struct {
    dWorldID world;
    dSpaceID space;
    dJointGroupID contacts;
    dThreadingImplementationID threading;
    dBodyID bodies[NEPSO_REF_MAX_OBJECTS];
    int nbodies;
    dJointID joints[NEPSO_REF_MAX_OBJECTS];
    int njoints;
    /* surface of every contact, as nepso::ode::SurfaceParams */
    dSurfaceParameters surface;
    int max_contacts;
    long last_contacts;
    dContact buf[NEPSO_REF_MAX_CONTACTS];
} nepso_ref_world;

static inline void nepso_ref_init(nepso_ref_world *w) {
    memset(w, 0, sizeof *w);
    w->world = dWorldCreate();
    w->threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(
        w->world, dThreadingImplementationGetFunctions(w->threading), w->threading);
    w->space = dSimpleSpaceCreate(0);
    w->contacts = dJointGroupCreate(0);
}

/* The wrapper fills its contact buffer once with the surface (zero
 * elsewhere); dCollide writes only the geom part. */
static inline void nepso_ref_set_surface(nepso_ref_world *w, dSurfaceParameters s, int max_contacts) {
    int i;
    w->surface = s;
    w->max_contacts = max_contacts;
    memset(w->buf, 0, sizeof w->buf);
    for (i = 0; i < max_contacts; i++) w->buf[i].surface = s;
}

static inline dBodyID nepso_ref_body(nepso_ref_world *w) {
    dBodyID b = dBodyCreate(w->world);
    w->bodies[w->nbodies++] = b;
    return b;
}

static inline dJointID nepso_ref_joint(nepso_ref_world *w, dJointID j) {
    w->joints[w->njoints++] = j;
    return j;
}

static inline void nepso_ref_near(void *data, dGeomID o1, dGeomID o2) {
    nepso_ref_world *w = (nepso_ref_world *)data;
    dBodyID b1 = dGeomGetBody(o1);
    dBodyID b2 = dGeomGetBody(o2);
    int n, i;
    if (b1 && b1 == b2) return;
    if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;
    n = dCollide(o1, o2, w->max_contacts, &w->buf[0].geom, sizeof(dContact));
    for (i = 0; i < n; i++) {
        dJointID c = dJointCreateContact(w->world, w->contacts, &w->buf[i]);
        dJointAttach(c, b1, b2);
    }
    w->last_contacts += n;
}

/* quick_iters == 0: dWorldStep, else dWorldQuickStep (iterations set by
 * the caller once, as the wrapper does). */
static inline void nepso_ref_step(nepso_ref_world *w, dReal dt, int quick_iters) {
    w->last_contacts = 0;
    dSpaceCollide(w->space, w, nepso_ref_near);
    if (quick_iters) dWorldQuickStep(w->world, dt);
    else dWorldStep(w->world, dt);
    dJointGroupEmpty(w->contacts);
}

static inline void nepso_ref_state(dBodyID b, double *out13) {
    const dReal *p = dBodyGetPosition(b);
    const dReal *q = dBodyGetQuaternion(b);
    const dReal *v = dBodyGetLinearVel(b);
    const dReal *a = dBodyGetAngularVel(b);
    int i;
    for (i = 0; i < 3; i++) out13[i] = p[i];
    for (i = 0; i < 4; i++) out13[3 + i] = q[i];
    for (i = 0; i < 3; i++) out13[7 + i] = v[i];
    for (i = 0; i < 3; i++) out13[10 + i] = a[i];
}

static inline void nepso_ref_destroy(nepso_ref_world *w) {
    int i;
    dJointGroupDestroy(w->contacts);
    dSpaceDestroy(w->space);
    for (i = 0; i < w->njoints; i++) dJointDestroy(w->joints[i]);
    for (i = 0; i < w->nbodies; i++) dBodyDestroy(w->bodies[i]);
    dWorldDestroy(w->world);
    dThreadingFreeImplementation(w->threading);
}

#endif
