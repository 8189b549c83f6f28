//! Safe wrapper over the `ode-sys` bindings.
//! STUB: the ODE work replaces this file.
