#include <stdarg.h>
#include <stdio.h>
#include <ode/ode.h>
#include "shim.h"

static nepso_ode_text_sink g_sink = 0;

static void forward(int kind, int errnum, const char *fmt, va_list ap) {
    char buf[1024];
    vsnprintf(buf, sizeof buf, fmt, ap);
    if (g_sink) g_sink(kind, errnum, buf);
}

static void on_message(int errnum, const char *fmt, va_list ap) { forward(0, errnum, fmt, ap); }
static void on_debug(int errnum, const char *fmt, va_list ap) { forward(1, errnum, fmt, ap); }
static void on_error(int errnum, const char *fmt, va_list ap) { forward(2, errnum, fmt, ap); }

void nepso_ode_install_handlers(nepso_ode_text_sink sink) {
    g_sink = sink;
    dSetMessageHandler(on_message);
    dSetDebugHandler(on_debug);
    dSetErrorHandler(on_error);
}
