/* A tiny FMI 2.0 Co-Simulation FMU in plain C, with nothing of vecusim: the importer is
 * tested against it so that import is not only tested against vecusim's own export. Its
 * declarations are in fmi2_types.h, typed from the standard.
 *
 * Model: x' = k * u, forward Euler over each communication step (u held):
 *   x(t + h) = x(t) + k * u(t) * h,   n = steps taken,   positive = x > 0
 * Variables (modelDescription.xml): Real k (vr 0, parameter), u (1, input), x (2, output),
 * x0 (3, parameter: x after initialization); Integer n (0, output); Boolean positive (0,
 * output); String label (0, parameter, reported in the log on initialization). The
 * functions it does not implement are in fmi2_common.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_types.h"

#define GUID "{5b1d0c52-7a3e-4c55-9b1e-tiny-integrator}"

enum { instantiated, initializing, stepping, terminated };

typedef struct {
  char name[64];
  fmi2CallbackFunctions cb;
  int state;
  double k, u, x, x0, time;
  int n;
  char label[64];
} Tiny;

static void log_error(Tiny* t, const char* format, ...) {
  char text[256];
  va_list args;
  if (t->cb.logger == NULL) return;
  va_start(args, format);
  vsnprintf(text, sizeof text, format, args);
  va_end(args);
  t->cb.logger(t->cb.componentEnvironment, t->name, fmi2Error, "logStatusError", "%s", text);
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                     const fmi2CallbackFunctions* cb, fmi2Boolean visible, fmi2Boolean logging) {
  Tiny* t;
  (void)resources, (void)visible, (void)logging;
  if (cb == NULL || name == NULL) return NULL;
  t = calloc(1, sizeof *t);
  if (t == NULL) return NULL;
  strncpy(t->name, name, sizeof t->name - 1);
  t->cb = *cb;
  if (type != fmi2CoSimulation || guid == NULL || strcmp(guid, GUID) != 0) {
    log_error(t, "wrong fmuType or GUID: got %s, this binary is %s", guid ? guid : "NULL", GUID);
    free(t);
    return NULL;
  }
  t->k = 1.0;
  strcpy(t->label, "tiny");
  t->state = instantiated;
  return t;
}

EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start, fmi2Boolean sd,
                                      fmi2Real stop) {
  Tiny* t = c;
  (void)td, (void)tol, (void)sd, (void)stop;
  t->time = start;
  return fmi2OK;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  ((Tiny*)c)->state = initializing;
  return fmi2OK;
}

EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  Tiny* t = c;
  t->x = t->x0;
  t->state = stepping;
  if (t->cb.logger) t->cb.logger(t->cb.componentEnvironment, t->name, fmi2OK, "logEvents", "initialized %s", t->label);
  return fmi2OK;
}

EXPORT fmi2Status fmi2Terminate(fmi2Component c) {
  ((Tiny*)c)->state = terminated;
  return fmi2OK;
}

EXPORT fmi2Status fmi2Reset(fmi2Component c) {
  Tiny* t = c;
  t->state = instantiated;
  t->n = 0;
  t->time = 0;
  return fmi2OK;
}

static double* real_slot(Tiny* t, fmi2ValueReference vr) {
  switch (vr) {
    case 0: return &t->k;
    case 1: return &t->u;
    case 2: return &t->x;
    case 3: return &t->x0;
    default: return NULL;
  }
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  size_t i;
  for (i = 0; i < n; ++i) {
    double* slot = real_slot(c, vr[i]);
    if (slot == NULL) return fmi2Error;
    v[i] = *slot;
  }
  return fmi2OK;
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
  size_t i;
  for (i = 0; i < n; ++i) {
    if (vr[i] != 0) return fmi2Error;
    v[i] = ((Tiny*)c)->n;
  }
  return fmi2OK;
}

EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
  size_t i;
  for (i = 0; i < n; ++i) {
    if (vr[i] != 0) return fmi2Error;
    v[i] = ((Tiny*)c)->x > 0;
  }
  return fmi2OK;
}

EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
  size_t i;
  for (i = 0; i < n; ++i) {
    if (vr[i] != 0) return fmi2Error;
    v[i] = ((Tiny*)c)->label;
  }
  return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
  Tiny* t = c;
  size_t i;
  for (i = 0; i < n; ++i) {
    double* slot = real_slot(t, vr[i]);
    if (slot == NULL || vr[i] == 2) return fmi2Error;
    if ((vr[i] == 0 || vr[i] == 3) && t->state == stepping) {
      log_error(t, "parameter %u set after initialization", vr[i]);
      return fmi2Error;
    }
    *slot = v[i];
  }
  return fmi2OK;
}

EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
  (void)c, (void)vr, (void)v;
  return n == 0 ? fmi2OK : fmi2Error;
}

EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
  (void)c, (void)vr, (void)v;
  return n == 0 ? fmi2OK : fmi2Error;
}

EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
  Tiny* t = c;
  size_t i;
  for (i = 0; i < n; ++i) {
    if (vr[i] != 0 || v[i] == NULL) return fmi2Error;
    strncpy(t->label, v[i], sizeof t->label - 1);
  }
  return fmi2OK;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t0, fmi2Real h, fmi2Boolean no_rollback) {
  Tiny* t = c;
  (void)no_rollback;
  if (t->state != stepping || h <= 0) {
    log_error(t, "fmi2DoStep(%g, %g) refused", t0, h);
    return fmi2Error;
  }
  t->x += t->k * t->u * h;
  t->n += 1;
  t->time = t0 + h;
  return fmi2OK;
}

EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {
  if (s != fmi2LastSuccessfulTime) return fmi2Error;
  *v = ((Tiny*)c)->time;
  return fmi2OK;
}
