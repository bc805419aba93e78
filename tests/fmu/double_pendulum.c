/* @file double_pendulum.c
 * Test FMU: chapter 6's plant (scenarios/ch6_containment.yaml), three
 * coupled inverted double pendulum pairs (6.77), body b = 1..3:
 *   q_b1'' = M1_b sin q_b1 - M2_b u_b1 + M3_b rho_1(q_b),
 *   q_b2'' = M1_b sin q_b2 - M2_b u_b2 + M3_b rho_2(q_b),
 *   rho_1 = sin q_b2 cos q_b2 - sin q_b1 cos q_b1 = -rho_2,
 * y_b = [q_b1; q_b2] (outputs y<b>_1, y<b>_2), inputs u<b>_1, u<b>_2. States per body
 * f<b>.y1, f<b>.y2, f<b>.y1dot, f<b>.y2dot: the names of plant kind double_pendulum_group. */
#include <math.h>

#define MODEL_GUID "{0c6a2d4e-resbed-double-pendulum-1}"
#define NVARS 46
#define NX 12
#define FAIL_VR 45
#ifndef CS_SUBSTEPS
#define CS_SUBSTEPS 10
#endif

enum { Q = 0, DER = 12, U = 24, Y = 30, M = 36 };

static const unsigned STATE_VR[NX] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
static const unsigned DER_VR[NX] = {12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23};
static const double START[NVARS] = {
    0.1, 0.4, 0, 0, 0.6, 0.3, 0, 0, 0, 0.2, 0, 0, /* states: the thesis' x_b(0) */
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,           /* derivatives */
    0, 0, 0, 0, 0, 0,                             /* u */
    0, 0, 0, 0, 0, 0,                             /* y */
    1, 1, 0.25, 1, 1, 0.5, 1, 1, 0.3,             /* M1, M2, M3 per body */
    -1};                                          /* fail_at_time */

static void compute(double* v) {
  for (int b = 0; b < 3; ++b) {
    const double* q = v + Q + 4 * b;
    const double m1 = v[M + 3 * b], m2 = v[M + 3 * b + 1], m3 = v[M + 3 * b + 2];
    const double rho = sin(q[1]) * cos(q[1]) - sin(q[0]) * cos(q[0]);
    v[DER + 4 * b] = q[2];
    v[DER + 4 * b + 1] = q[3];
    v[DER + 4 * b + 2] = m1 * sin(q[0]) - m2 * v[U + 2 * b] + m3 * rho;
    v[DER + 4 * b + 3] = m1 * sin(q[1]) - m2 * v[U + 2 * b + 1] + m3 * -rho;
    v[Y + 2 * b] = q[0];
    v[Y + 2 * b + 1] = q[1];
  }
}

#include "test_fmu_framework.h"
