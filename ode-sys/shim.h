/* A tiny C shim: ODE's message/debug/error handlers receive a va_list, which
 * stable Rust cannot format. These handlers format the text with vsnprintf
 * and hand Rust a finished, NUL-terminated string. */
#ifndef NEPSO_ODE_SHIM_H
#define NEPSO_ODE_SHIM_H

/* kind: 0 = message (ODE continues), 1 = debug (ODE aborts after the call),
 * 2 = error (ODE exits after the call). */
typedef void (*nepso_ode_text_sink)(int kind, int errnum, const char *text);

/* Route dSetMessageHandler/dSetDebugHandler/dSetErrorHandler to `sink`. */
void nepso_ode_install_handlers(nepso_ode_text_sink sink);

#endif
