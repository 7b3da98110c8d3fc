/* The geometric tracking controller of examples/custom_controller (Lee, Leok & McClamroch,
 * "Geometric tracking control of a quadrotor UAV on SE(3)", 2010) as a C plugin: position PD with
 * acceleration feed-forward gives the force f_I; the thrust is its component along -z_B; the
 * attitude error e_R = ½ vee(R_dᵀR − RᵀR_d) with R_d's -z along f_I and x towards the heading;
 * τ = J(−k_R e_R − k_ω ω) + ω × Jω. Frames: I NED, B FRD, thrust along −z_B. Optional (altitude_ki
 * > 0, off by default): an integrator on the altitude error.
 *
 * The arithmetic is written out scalar by scalar in a fixed order, the same in geometric.cpp and
 * geometric.py, so the three fly bit-identical runs (docs/plugins.md).
 *
 *   cc -O2 -shared -fPIC -I<prefix>/include geometric.c -o libgeometric_c.so -lm
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <mambosim/plugin.h>

typedef struct geometric {
  double kp, kd; /* 1/s², 1/s: position loop, ω_p² and 2 ζ_p ω_p */
  double kr, kw; /* 1/s², 1/s: attitude loop, ω_a² and 2 ζ_a ω_a */
  double mass, gravity, J[9];
  double ki, ts, z_int; /* 1/s³, s, m·s: the optional altitude integrator and its state */
} geometric;

static const mambosim_param kParams[] = {
    {"position_omega", 2.0, 0.1, 50.0}, /* rad/s */
    {"position_zeta", 0.9, 0.1, 5.0},
    {"attitude_omega", 20.0, 1.0, 200.0}, /* rad/s */
    {"attitude_zeta", 0.8, 0.1, 5.0},
    {"altitude_ki", 0.0, 0.0, 100.0}, /* 1/s³; 0: none, Lee et al.'s controller */
};

static void* create(const mambosim_create_args* a, char* error, size_t error_size) {
  geometric* g = (geometric*)calloc(1, sizeof *g);
  int i;
  if (!g) {
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  /* a->params follow kParams' order */
  g->kp = a->params[0] * a->params[0];
  g->kd = 2.0 * a->params[1] * a->params[0];
  g->kr = a->params[2] * a->params[2];
  g->kw = 2.0 * a->params[3] * a->params[2];
  g->ki = a->params[4];
  g->ts = a->control_period;
  g->mass = a->model->mass;
  g->gravity = a->model->gravity;
  for (i = 0; i < 9; ++i) g->J[i] = a->model->inertia[i];
  return g;
}

static void reset(void* self) { ((geometric*)self)->z_int = 0.0; }

static int step(void* self, const mambosim_step_input* in, mambosim_command* out, char* error, size_t error_size) {
  geometric* g = (geometric*)self;
  const double* p = in->estimate.p_I;
  const double* v = in->estimate.v_I;
  const double* w = in->estimate.w_B;
  const mambosim_reference* r = &in->reference;
  double f[3], R[9], zd[3], yd[3], xd[3], M[9], eR[3], u[3], Jw[3];
  double qw, qx, qy, qz, n, t, h0, h1;
  int i, j;
  (void)error;
  (void)error_size;
  /* The force the rotors must produce, in I: m (a_ref + kp (p_ref − p) + kd (v_ref − v) − g e3). */
  f[0] = g->mass * (r->a_I[0] + g->kp * (r->p_I[0] - p[0]) + g->kd * (r->v_I[0] - v[0]));
  f[1] = g->mass * (r->a_I[1] + g->kp * (r->p_I[1] - p[1]) + g->kd * (r->v_I[1] - v[1]));
  f[2] = g->mass * (r->a_I[2] + g->kp * (r->p_I[2] - p[2]) + g->kd * (r->v_I[2] - v[2]) - g->gravity);
  /* The altitude integrator, when on: the thrust a heavier plant or weaker rotors need, which the
   * PD alone gives only by sagging (m g Δ / (m k_p) of the missing fraction Δ). */
  if (g->ki > 0.0) {
    g->z_int += g->ts * (r->p_I[2] - p[2]);
    f[2] += g->mass * (g->ki * g->z_int);
  }
  /* R_IB of the normalised quaternion, row-major. */
  n = sqrt(in->estimate.q_IB[0] * in->estimate.q_IB[0] + in->estimate.q_IB[1] * in->estimate.q_IB[1] +
           in->estimate.q_IB[2] * in->estimate.q_IB[2] + in->estimate.q_IB[3] * in->estimate.q_IB[3]);
  qw = in->estimate.q_IB[0] / n;
  qx = in->estimate.q_IB[1] / n;
  qy = in->estimate.q_IB[2] / n;
  qz = in->estimate.q_IB[3] / n;
  R[0] = 1.0 - 2.0 * (qy * qy + qz * qz);
  R[1] = 2.0 * (qx * qy - qw * qz);
  R[2] = 2.0 * (qx * qz + qw * qy);
  R[3] = 2.0 * (qx * qy + qw * qz);
  R[4] = 1.0 - 2.0 * (qx * qx + qz * qz);
  R[5] = 2.0 * (qy * qz - qw * qx);
  R[6] = 2.0 * (qx * qz - qw * qy);
  R[7] = 2.0 * (qy * qz + qw * qx);
  R[8] = 1.0 - 2.0 * (qx * qx + qy * qy);
  /* Thrust: −f · z_B (z_B in I is R's third column), never negative. */
  t = -(f[0] * R[2] + f[1] * R[5] + f[2] * R[8]);
  out->u[0] = t > 0.0 ? t : 0.0; /* thrust, N */
  /* Desired attitude: −z_B along f, x_B towards the heading. */
  n = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  zd[0] = -f[0] / n;
  zd[1] = -f[1] / n;
  zd[2] = -f[2] / n;
  h0 = cos(r->yaw);
  h1 = sin(r->yaw);
  yd[0] = -zd[2] * h1;
  yd[1] = zd[2] * h0;
  yd[2] = zd[0] * h1 - zd[1] * h0;
  n = sqrt(yd[0] * yd[0] + yd[1] * yd[1] + yd[2] * yd[2]);
  yd[0] = yd[0] / n;
  yd[1] = yd[1] / n;
  yd[2] = yd[2] / n;
  xd[0] = yd[1] * zd[2] - yd[2] * zd[1];
  xd[1] = yd[2] * zd[0] - yd[0] * zd[2];
  xd[2] = yd[0] * zd[1] - yd[1] * zd[0];
  /* M = R_dᵀ R, with R_d = [x_d y_d z_d]; e_R = ½ vee(M − Mᵀ). */
  for (j = 0; j < 3; ++j) {
    M[0 + j] = xd[0] * R[j] + xd[1] * R[3 + j] + xd[2] * R[6 + j];
    M[3 + j] = yd[0] * R[j] + yd[1] * R[3 + j] + yd[2] * R[6 + j];
    M[6 + j] = zd[0] * R[j] + zd[1] * R[3 + j] + zd[2] * R[6 + j];
  }
  eR[0] = 0.5 * (M[7] - M[5]);
  eR[1] = 0.5 * (M[2] - M[6]);
  eR[2] = 0.5 * (M[3] - M[1]);
  /* τ_B = J (−k_R e_R − k_ω ω) + ω × J ω, u[1..3] */
  for (i = 0; i < 3; ++i) u[i] = -g->kr * eR[i] - g->kw * w[i];
  for (i = 0; i < 3; ++i) Jw[i] = g->J[3 * i] * w[0] + g->J[3 * i + 1] * w[1] + g->J[3 * i + 2] * w[2];
  out->u[1] = g->J[0] * u[0] + g->J[1] * u[1] + g->J[2] * u[2] + (w[1] * Jw[2] - w[2] * Jw[1]);
  out->u[2] = g->J[3] * u[0] + g->J[4] * u[1] + g->J[5] * u[2] + (w[2] * Jw[0] - w[0] * Jw[2]);
  out->u[3] = g->J[6] * u[0] + g->J[7] * u[1] + g->J[8] * u[2] + (w[0] * Jw[1] - w[1] * Jw[0]);
  return 0;
}

static void destroy(void* self) { free(self); }

static const mambosim_controller kControllers[] = {{
    "geometric_c", MAMBOSIM_INPUT_ESTIMATE, MAMBOSIM_COMMAND_WRENCH, kParams,
    (uint32_t)(sizeof kParams / sizeof kParams[0]), 0, create, reset, step, NULL, destroy,
}};

static const mambosim_plugin_table kTable = {MAMBOSIM_PLUGIN_ABI_VERSION, 1, kControllers};

MAMBOSIM_PLUGIN_EXPORT const mambosim_plugin_table* mambosim_plugin(uint32_t host_abi_version) {
  (void)host_abi_version;
  return &kTable;
}
