/* @file bouncing_ball.c
 * Test FMU of the Model Exchange event handling (Model Exchange only): a
 * ball falling from h(0) = 1 under gravity g, h' = v, v' = -g. Event
 * indicator z = h: where it falls through zero the ball bounces, v := -e v,
 * h := |h| (valuesOfContinuousStatesChanged), bounces += 1. A time event at
 * t_mark (nextEventTime) sets mark_time := t and marks += 1. Outputs
 * height, bounces, marks, mark_time. */
#include <math.h>

#define MODEL_GUID "{3e9a71c2-resbed-bouncing-ball-1}"
#define NVARS 12
#define NX 2
#define NZ 1
#define FAIL_VR 11
#define CS_SUBSTEPS 10

enum { H = 0, V, DH, DV, HEIGHT, BOUNCES, MARKS, MARK_TIME, E, G, T_MARK };

static const unsigned STATE_VR[NX] = {H, V};
static const unsigned DER_VR[NX] = {DH, DV};
static const double START[NVARS] = {1, 0, 0, 0, 0, 0, 0, -1, 0.8, 9.81, 0.3005, -1};

static void compute(double* v) {
  v[DH] = v[V];
  v[DV] = -v[G];
  v[HEIGHT] = v[H];
}

static void indicators(const double* v, double* z) { z[0] = v[H]; }

static int on_event(double* v, double time, double* next_time) {
  int changed = 0;
  if (v[H] <= 1e-6 && v[V] < 0.0) {
    v[V] = -v[E] * v[V];
    v[H] = fabs(v[H]);
    v[BOUNCES] += 1.0;
    changed = 1;
  }
  if (v[MARKS] == 0.0 && time >= v[T_MARK]) {
    v[MARKS] = 1.0;
    v[MARK_TIME] = time;
  }
  *next_time = v[MARKS] == 0.0 ? v[T_MARK] : -1.0;
  return changed;
}

#include "test_fmu_framework.h"
