/* The Embedded-Coder-style flight code (flight_code.h/.c: its own estimator and controller on the
 * raw sensors) as a mambosim plugin on input MAMBOSIM_INPUT_SENSORS: create() allocates the
 * model's data and sets its parameters, step() copies the readings and the reference into rtU,
 * calls flight_code_step() and copies rtY's thrust and torque out. The built-in estimate is read
 * once, at the first step, as the flight code's start-up state (the known pose a flight starts
 * from); from then on it flies on its own estimate.
 *
 *   cc -O2 -shared -fPIC -I<prefix>/include flight_code.c flight_code_plugin.c -o libflight_code.so -lm
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <mambosim/plugin.h>

#include "flight_code.h"

typedef struct {
  RT_MODEL_flight_code_T M;
  P_flight_code_T P;
  DW_flight_code_T DW;
  ExtU_flight_code_T U;
  ExtY_flight_code_T Y;
  int started;
} instance;

static const mambosim_param kParams[] = {{"position_omega", 1.5, 0.1, 10.0}, {"position_zeta", 0.9, 0.1, 5.0},
                                         {"attitude_omega", 12.0, 1.0, 100.0}, {"attitude_zeta", 0.8, 0.1, 5.0},
                                         {"altitude_omega", 3.0, 0.1, 20.0}, {"altitude_ki", 8.0, 0.0, 100.0}};

static void* create(const mambosim_create_args* a, char* error, size_t n) {
  instance* s = (instance*)calloc(1, sizeof *s);
  P_flight_code_T* P;
  if (!s) return NULL;
  (void)error;
  (void)n;
  P = &s->P;
  P->Ts = a->control_period;
  P->mass = a->model->mass;
  P->J[0] = a->model->inertia[0], P->J[1] = a->model->inertia[4], P->J[2] = a->model->inertia[8];
  P->g = a->model->gravity;
  P->accel_rate = a->sensors->accel_rate, P->sonar_rate = a->sensors->sonar_rate;
  P->flow_rate = a->sensors->flow_rate, P->baro_rate = a->sensors->baro_rate;
  P->ground_z = a->sensors->ground_z;
  P->min_flow_height = 0.4, P->att_tau = 5.0, P->acc_gate = 0.02, P->acc_lp_hz = 2.0;
  P->alt_omega = 4.0, P->baro_omega = 0.5, P->flow_omega = 6.0, P->flow_bias_omega = 1.5, P->max_tilt = 0.5;
  P->pos_omega = a->params[0], P->pos_zeta = a->params[1];
  P->att_omega = a->params[2], P->att_zeta = a->params[3];
  P->z_omega = a->params[4], P->z_zeta = 0.9, P->alt_ki = a->params[5];
  s->M.defaultParam = P;
  s->M.dwork = &s->DW;
  return s;
}

static void reset(void* self) { ((instance*)self)->started = 0; }

static int step(void* self, const mambosim_step_input* in, mambosim_command* out, char* error, size_t n) {
  instance* s = (instance*)self;
  ExtU_flight_code_T* U = &s->U;
  const mambosim_sensors* r = &in->sensors;
  (void)error;
  (void)n;
  if (!s->started) { /* the start-up state: position, velocity, ZYX Euler angles of q_IB */
    const double* q = in->estimate.q_IB;
    memcpy(s->P.init_pos, in->estimate.p_I, sizeof s->P.init_pos);
    memcpy(s->P.init_vel, in->estimate.v_I, sizeof s->P.init_vel);
    s->P.init_euler[0] = atan2(2.0 * (q[0] * q[1] + q[2] * q[3]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
    s->P.init_euler[1] = asin(fmax(-1.0, fmin(1.0, 2.0 * (q[0] * q[2] - q[3] * q[1]))));
    s->P.init_euler[2] = atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
    flight_code_initialize(&s->M, &s->U, &s->Y);
    s->started = 1;
  }
  memcpy(U->gyro, r->gyro_B, sizeof U->gyro);
  memcpy(U->accel, r->accel_B, sizeof U->accel);
  memcpy(U->flow, r->flow_B, sizeof U->flow);
  U->sonar = r->sonar_range, U->baro = r->baro_altitude;
  U->gyro_valid = r->gyro_valid, U->gyro_fresh = r->gyro_fresh, U->accel_valid = r->accel_valid;
  U->accel_fresh = r->accel_fresh, U->sonar_valid = r->sonar_valid, U->sonar_fresh = r->sonar_fresh;
  U->flow_valid = r->flow_valid, U->flow_fresh = r->flow_fresh, U->baro_valid = r->baro_valid;
  U->baro_fresh = r->baro_fresh;
  memcpy(U->pos_ref, in->reference.p_I, sizeof U->pos_ref);
  memcpy(U->vel_ref, in->reference.v_I, sizeof U->vel_ref);
  memcpy(U->acc_ref, in->reference.a_I, sizeof U->acc_ref);
  U->yaw_ref = in->reference.yaw, U->yaw_rate_ref = in->reference.yaw_rate;
  flight_code_step(&s->M, U, &s->Y);
  out->u[0] = s->Y.thrust;
  memcpy(&out->u[1], s->Y.torque, sizeof s->Y.torque);
  return 0;
}

static void destroy(void* self) { free(self); }

static const mambosim_controller kControllers[] = {{"flight_code", MAMBOSIM_INPUT_SENSORS, MAMBOSIM_COMMAND_WRENCH,
                                                    kParams, 6, 0, create, reset, step, NULL, destroy}};
static const mambosim_plugin_table kTable = {MAMBOSIM_PLUGIN_ABI_VERSION, 1, kControllers};

MAMBOSIM_PLUGIN_EXPORT const mambosim_plugin_table* mambosim_plugin(uint32_t host_abi_version) {
  (void)host_abi_version;
  return &kTable;
}
