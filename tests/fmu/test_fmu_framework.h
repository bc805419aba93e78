/* @file test_fmu_framework.h
 * The FMI 2.0 functions of the test FMUs (the .c files of tests/fmu/), over a model of
 * Real variables that the including file defines before including this:
 *
 *   NVARS, NX             variable and continuous-state counts
 *   STATE_VR[NX]          value references of the states, DER_VR[NX] of their derivatives
 *   START[NVARS]          start values
 *   FAIL_VR               a parameter: at t >= its value (when >= 0) the FMU
 *                         logs and returns fmi2Error (tests of run-time failures)
 *   void compute(double* v)   the derivatives and outputs from states, inputs, parameters
 *   optionally NZ (event indicators, default 0) with
 *   void indicators(const double* v, double* z)   the event indicators
 *   int on_event(double* v, double time, double* next_time)   the event
 *                         iteration's update at `time` (1: the states changed),
 *                         and the next time event (< 0: none)
 *
 * Model Exchange: the derivatives at the time and states set. Co-Simulation:
 * fmi2DoStep integrates with the classical fourth-order Runge-Kutta method
 * over CS_SUBSTEPS equal substeps per communication step, inputs held
 * (its accuracy: tests/fmu/README.md). Both interfaces in one library. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plant/fmu/fmi2_functions.h"

#define EXPORT __attribute__((visibility("default")))

#ifndef NZ
#define NZ 0
static void indicators(const double* v, double* z) { (void)v, (void)z; }
static int on_event(double* v, double time, double* next_time) {
  (void)v, (void)time;
  *next_time = -1.0;
  return 0;
}
#endif

typedef struct {
  double v[NVARS];
  double time;
  int cosimulation;
  fmi2CallbackFunctions cb;
  char name[64];
} Instance;

static void say(Instance* m, fmi2Status status, const char* category, const char* format, ...) {
  char text[512];
  va_list args;
  va_start(args, format);
  vsnprintf(text, sizeof text, format, args);
  va_end(args);
  if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, status, category, "%s", text);
}

static int failing(Instance* m, const char* function) {
  if (m->v[FAIL_VR] >= 0.0 && m->time >= m->v[FAIL_VR]) {
    say(m, fmi2Error, "logStatusError", "%s: deliberate failure at t = %g (fail_at_time = %g)", function, m->time,
        m->v[FAIL_VR]);
    return 1;
  }
  return 0;
}

EXPORT const char* fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                     fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                                     fmi2Boolean visible, fmi2Boolean loggingOn) {
  (void)fmuResourceLocation, (void)visible, (void)loggingOn;
  Instance* m = (Instance*)calloc(1, sizeof(Instance));
  if (!m) return NULL;
  memcpy((void*)&m->cb, functions, sizeof m->cb);
  snprintf(m->name, sizeof m->name, "%s", instanceName ? instanceName : "");
  if (strcmp(fmuGUID, MODEL_GUID) != 0) {
    say(m, fmi2Error, "logStatusError", "wrong GUID '%s'", fmuGUID);
    free(m);
    return NULL;
  }
  memcpy(m->v, START, sizeof m->v);
  m->cosimulation = fmuType == fmi2CoSimulation;
  say(m, fmi2OK, "logAll", "instantiated for %s", m->cosimulation ? "co-simulation" : "model exchange");
  return m;
}

EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                                      fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
  ((Instance*)c)->time = startTime;
  return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  compute(((Instance*)c)->v);
  return fmi2OK;
}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  Instance* m = (Instance*)c;
  compute(m->v);
  for (size_t i = 0; i < nvr; ++i) {
    if (vr[i] >= NVARS) {
      say(m, fmi2Error, "logStatusError", "fmi2GetReal: no variable %u", vr[i]);
      return fmi2Error;
    }
    value[i] = m->v[vr[i]];
  }
  return fmi2OK;
}
EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  Instance* m = (Instance*)c;
  for (size_t i = 0; i < nvr; ++i) {
    if (vr[i] >= NVARS) {
      say(m, fmi2Error, "logStatusError", "fmi2SetReal: no variable %u", vr[i]);
      return fmi2Error;
    }
    m->v[vr[i]] = value[i];
  }
  return fmi2OK;
}

/* ---- Model Exchange */
EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* e) {
  Instance* m = (Instance*)c;
  double next = -1.0;
  compute(m->v);
  const int changed = on_event(m->v, m->time, &next);
  compute(m->v);
  e->newDiscreteStatesNeeded = fmi2False;
  e->terminateSimulation = fmi2False;
  e->nominalsOfContinuousStatesChanged = fmi2False;
  e->valuesOfContinuousStatesChanged = changed ? fmi2True : fmi2False;
  e->nextEventTimeDefined = next >= 0.0 ? fmi2True : fmi2False;
  e->nextEventTime = next >= 0.0 ? next : 0.0;
  return fmi2OK;
}
EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                              fmi2Boolean* enterEventMode, fmi2Boolean* terminateSimulation) {
  (void)c, (void)noSetFMUStatePriorToCurrentPoint;
  *enterEventMode = fmi2False;
  *terminateSimulation = fmi2False;
  return fmi2OK;
}
EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
  ((Instance*)c)->time = time;
  return fmi2OK;
}
EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
  Instance* m = (Instance*)c;
  if (nx != NX) return fmi2Error;
  for (size_t i = 0; i < NX; ++i) m->v[STATE_VR[i]] = x[i];
  return fmi2OK;
}
EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
  Instance* m = (Instance*)c;
  if (nx != NX) return fmi2Error;
  for (size_t i = 0; i < NX; ++i) x[i] = m->v[STATE_VR[i]];
  return fmi2OK;
}
EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
  Instance* m = (Instance*)c;
  if (nx != NX) return fmi2Error;
  if (failing(m, "fmi2GetDerivatives")) return fmi2Error;
  compute(m->v);
  for (size_t i = 0; i < NX; ++i) derivatives[i] = m->v[DER_VR[i]];
  return fmi2OK;
}
EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
  Instance* m = (Instance*)c;
  if (ni != NZ) return fmi2Error;
  compute(m->v);
  indicators(m->v, eventIndicators);
  return fmi2OK;
}

/* ---- Co-Simulation: RK4 over CS_SUBSTEPS substeps */
static void rates(Instance* m, const double* x, double* k) {
  for (int i = 0; i < NX; ++i) m->v[STATE_VR[i]] = x[i];
  compute(m->v);
  for (int i = 0; i < NX; ++i) k[i] = m->v[DER_VR[i]];
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                             fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
  (void)noSetFMUStatePriorToCurrentPoint;
  Instance* m = (Instance*)c;
  m->time = currentCommunicationPoint;
  if (failing(m, "fmi2DoStep")) return fmi2Error;
  const double h = communicationStepSize / CS_SUBSTEPS;
  double x[NX], xs[NX], k1[NX], k2[NX], k3[NX], k4[NX];
  for (int i = 0; i < NX; ++i) x[i] = m->v[STATE_VR[i]];
  for (int s = 0; s < CS_SUBSTEPS; ++s) {
    rates(m, x, k1);
    for (int i = 0; i < NX; ++i) xs[i] = x[i] + 0.5 * h * k1[i];
    rates(m, xs, k2);
    for (int i = 0; i < NX; ++i) xs[i] = x[i] + 0.5 * h * k2[i];
    rates(m, xs, k3);
    for (int i = 0; i < NX; ++i) xs[i] = x[i] + h * k3[i];
    rates(m, xs, k4);
    for (int i = 0; i < NX; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  for (int i = 0; i < NX; ++i) m->v[STATE_VR[i]] = x[i];
  compute(m->v);
  m->time = currentCommunicationPoint + communicationStepSize;
  return fmi2OK;
}
