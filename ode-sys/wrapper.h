/* The ODE API as the Debian libode-dev package installs it. */
#include <ode/ode.h>
#include <ode/threading_impl.h>
#include "shim.h"
