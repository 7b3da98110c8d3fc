/*
 * flight_code.c
 *
 * The Mambo flight code of flight_code.h: estimator and controller on the raw sensors, one step
 * per 5 ms tick (see flight_code.h for its structure and interface).
 */
#include "flight_code.h"

#include <math.h>

#define PI_ 3.14159265358979323846

static real_T wrap_angle(real_T a) {
  while (a > PI_) a -= 2.0 * PI_;
  while (a < -PI_) a += 2.0 * PI_;
  return a;
}

static real_T sat(real_T v, real_T lo, real_T hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* R_IB of ZYX Euler angles (roll, pitch, yaw), row-major. */
static void euler_to_dcm(const real_T e[3], real_T R[9]) {
  const real_T cf = cos(e[0]), sf = sin(e[0]), ct = cos(e[1]), st = sin(e[1]), cp = cos(e[2]), sp = sin(e[2]);
  R[0] = cp * ct;
  R[1] = cp * st * sf - sp * cf;
  R[2] = cp * st * cf + sp * sf;
  R[3] = sp * ct;
  R[4] = sp * st * sf + cp * cf;
  R[5] = sp * st * cf - cp * sf;
  R[6] = -st;
  R[7] = ct * sf;
  R[8] = ct * cf;
}

void flight_code_initialize(RT_MODEL_flight_code_T *const rtM, ExtU_flight_code_T *rtU, ExtY_flight_code_T *rtY) {
  const P_flight_code_T *rtP = rtM->defaultParam;
  DW_flight_code_T *rtDW = rtM->dwork;
  int i;
  (void)rtU;
  rtM->errorStatus = (const char_T *)0;
  for (i = 0; i < 3; i++) {
    rtDW->euler[i] = rtP->init_euler[i];
    rtDW->pos[i] = rtP->init_pos[i];
    rtDW->vel[i] = rtP->init_vel[i];
    rtDW->accel_lp[i] = 0.0;
    if (i < 2) rtDW->acc_bias[i] = 0.0;
    rtDW->last_gyro[i] = 0.0;
    rtDW->last_accel[i] = 0.0;
    rtY->torque[i] = 0.0;
    rtY->pos_est[i] = rtDW->pos[i];
    rtY->vel_est[i] = rtDW->vel[i];
    rtY->euler_est[i] = rtDW->euler[i];
  }
  rtDW->baro_bias = 0.0;
  rtDW->z_int = 0.0;
  rtDW->sonar_age = 0.0;
  rtDW->have_imu = false;
  rtDW->have_accel_lp = false;
  rtDW->have_baro = false;
  rtY->thrust = 0.0;
}

/* Estimator: propagate with the IMU held over the last period, then correct with what arrived. */
static void estimator_step(const P_flight_code_T *rtP, DW_flight_code_T *rtDW, const ExtU_flight_code_T *rtU,
                           real_T R[9]) {
  const real_T Ts = rtP->Ts;
  real_T *e = rtDW->euler;
  int i;
  if (rtDW->have_imu) {
    /* ZYX Euler-angle rates from the body rates. */
    const real_T *w = rtDW->last_gyro, *f = rtDW->last_accel;
    const real_T sf = sin(e[0]), cf = cos(e[0]), tt = tan(e[1]), ct = cos(e[1]);
    real_T a[3];
    euler_to_dcm(e, R);
    /* a_I = R_IB f_B + g e3 */
    for (i = 0; i < 3; i++) a[i] = R[3 * i] * f[0] + R[3 * i + 1] * f[1] + R[3 * i + 2] * f[2];
    a[2] += rtP->g;
    a[0] -= rtDW->acc_bias[0];
    a[1] -= rtDW->acc_bias[1];
    e[0] += Ts * (w[0] + sf * tt * w[1] + cf * tt * w[2]);
    e[1] += Ts * (cf * w[1] - sf * w[2]);
    e[2] += Ts * (sf * w[1] + cf * w[2]) / ct;
    /* Near the floor the flow is blind: hold the horizontal velocity (as the MathWorks code does). */
    if (rtP->ground_z - rtDW->pos[2] < rtP->min_flow_height) a[0] = a[1] = 0.0;
    for (i = 0; i < 3; i++) {
      rtDW->pos[i] += Ts * rtDW->vel[i] + 0.5 * Ts * Ts * a[i];
      rtDW->vel[i] += Ts * a[i];
    }
  }

  /* Roll and pitch towards the accelerometer's gravity direction: the low-passed specific force
   * less what the reference's acceleration explains (f_B = R_IB^T (a_I - g e3)). */
  euler_to_dcm(e, R);
  if (rtU->accel_valid && rtU->accel_fresh) {
    const real_T alpha = 1.0 - exp(-2.0 * PI_ * rtP->acc_lp_hz / rtP->accel_rate);
    real_T fg[3], n;
    if (!rtDW->have_accel_lp) {
      for (i = 0; i < 3; i++) rtDW->accel_lp[i] = rtU->accel[i];
      rtDW->have_accel_lp = true;
    }
    for (i = 0; i < 3; i++) rtDW->accel_lp[i] += alpha * (rtU->accel[i] - rtDW->accel_lp[i]);
    for (i = 0; i < 3; i++)
      fg[i] = rtDW->accel_lp[i] - (R[i] * rtU->acc_ref[0] + R[3 + i] * rtU->acc_ref[1] + R[6 + i] * rtU->acc_ref[2]);
    n = sqrt(fg[0] * fg[0] + fg[1] * fg[1] + fg[2] * fg[2]);
    if (fabs(n / rtP->g - 1.0) < rtP->acc_gate) {
      const real_T k = 1.0 - exp(-1.0 / (rtP->accel_rate * rtP->att_tau));
      e[0] += k * wrap_angle(atan2(-fg[1], -fg[2]) - e[0]);
      e[1] += k * (atan2(fg[0], sqrt(fg[1] * fg[1] + fg[2] * fg[2])) - e[1]);
    }
  }
  e[0] = wrap_angle(e[0]);
  e[2] = wrap_angle(e[2]);
  euler_to_dcm(e, R);

  /* Altitude: the sonar through the tilt, the barometer (less its learnt offset) when it is out. */
  rtDW->sonar_age += Ts;
  if (rtU->sonar_valid && rtU->sonar_fresh && R[8] > 0.5) {
    const real_T dt = 1.0 / rtP->sonar_rate, w = rtP->alt_omega;
    const real_T err = (rtP->ground_z - rtU->sonar * R[8]) - rtDW->pos[2];
    if (fabs(err) < 0.5) { /* an echo off something else is not the floor */
      rtDW->pos[2] += sat(2.0 * 0.7 * w * dt, 0.0, 1.0) * err;
      rtDW->vel[2] += w * w * dt * err;
      rtDW->sonar_age = 0.0;
    }
  }
  if (rtU->baro_valid && rtU->baro_fresh) {
    const real_T offset = rtU->baro + rtDW->pos[2]; /* baro = -z + offset */
    if (!rtDW->have_baro) {
      rtDW->baro_bias = offset;
      rtDW->have_baro = true;
    } else if (rtDW->sonar_age < 0.2) {
      rtDW->baro_bias += (1.0 - exp(-1.0 / (rtP->baro_rate * 2.0))) * (offset - rtDW->baro_bias);
    } else {
      const real_T dt = 1.0 / rtP->baro_rate, w = rtP->baro_omega;
      const real_T err = -(rtU->baro - rtDW->baro_bias) - rtDW->pos[2];
      rtDW->pos[2] += 2.0 * 0.7 * w * dt * err;
      rtDW->vel[2] += w * w * dt * err;
    }
  }

  /* Horizontal velocity: the flow de-rotated with the gyro, scaled by the distance along z_B. */
  if (rtU->flow_valid && rtU->flow_fresh && rtU->gyro_valid && R[8] > 0.5) {
    const real_T h = rtP->ground_z - rtDW->pos[2];
    if (h > rtP->min_flow_height) {
      const real_T d = h / R[8], k = 1.0 - exp(-rtP->flow_omega / rtP->flow_rate);
      const real_T *v = rtDW->vel;
      const real_T ex = -(rtU->flow[1] + rtU->gyro[1]) * d - (R[0] * v[0] + R[3] * v[1] + R[6] * v[2]);
      const real_T ey = (rtU->flow[0] + rtU->gyro[0]) * d - (R[1] * v[0] + R[4] * v[1] + R[7] * v[2]);
      const real_T kb = rtP->flow_bias_omega * rtP->flow_bias_omega / rtP->flow_rate;
      const real_T dvx = R[0] * ex + R[1] * ey, dvy = R[3] * ex + R[4] * ey; /* the innovation in I */
      rtDW->vel[0] += k * dvx;
      rtDW->vel[1] += k * dvy;
      /* A lasting velocity innovation is a biased acceleration: learn it. */
      rtDW->acc_bias[0] -= kb * dvx;
      rtDW->acc_bias[1] -= kb * dvy;
    }
  }

  if (rtU->gyro_valid && rtU->accel_valid) {
    for (i = 0; i < 3; i++) {
      rtDW->last_gyro[i] = rtU->gyro[i];
      rtDW->last_accel[i] = rtU->accel[i];
    }
    rtDW->have_imu = true;
  }
}

void flight_code_step(RT_MODEL_flight_code_T *const rtM, ExtU_flight_code_T *rtU, ExtY_flight_code_T *rtY) {
  const P_flight_code_T *rtP = rtM->defaultParam;
  DW_flight_code_T *rtDW = rtM->dwork;
  real_T R[9], a[3], ep[3], ev[3], w[3], att_d[3], tau[3], Jw[3];
  real_T kp, kd, ka, kw, fv, ab_x, ab_y, cp, sp;
  int i;

  estimator_step(rtP, rtDW, rtU, R);

  /* Position loop: PD with the reference's acceleration fed forward, an integrator on altitude. */
  for (i = 0; i < 3; i++) {
    const real_T omega = i < 2 ? rtP->pos_omega : rtP->z_omega, zeta = i < 2 ? rtP->pos_zeta : rtP->z_zeta;
    kp = omega * omega;
    kd = 2.0 * zeta * omega;
    ep[i] = rtU->pos_ref[i] - rtDW->pos[i];
    ev[i] = rtU->vel_ref[i] - rtDW->vel[i];
    a[i] = rtU->acc_ref[i] + kp * ep[i] + kd * ev[i];
  }
  rtDW->z_int = sat(rtDW->z_int + rtP->Ts * ep[2], -0.5 * rtP->g / (rtP->alt_ki + 1e-9),
                    0.5 * rtP->g / (rtP->alt_ki + 1e-9));
  a[2] += rtP->alt_ki * rtDW->z_int;

  /* Thrust: the commanded specific force along the thrust axis -z_B (F = m (a - g e3)). */
  fv = rtP->g - a[2];
  if (fv < 0.3 * rtP->g) fv = 0.3 * rtP->g;
  rtY->thrust = rtP->mass * (-R[2] * a[0] - R[5] * a[1] + R[8] * fv);
  if (rtY->thrust < 0.0) rtY->thrust = 0.0;

  /* Roll and pitch set-points tilting the thrust towards the horizontal acceleration. */
  cp = cos(rtDW->euler[2]);
  sp = sin(rtDW->euler[2]);
  ab_x = cp * a[0] + sp * a[1];
  ab_y = -sp * a[0] + cp * a[1];
  att_d[1] = sat(atan2(-ab_x, fv), -rtP->max_tilt, rtP->max_tilt);
  att_d[0] = sat(atan2(ab_y * cos(att_d[1]), fv), -rtP->max_tilt, rtP->max_tilt);
  att_d[2] = rtU->yaw_ref;

  /* Attitude loop: PD on the Euler errors and the gyro's rates (w x J w added). */
  for (i = 0; i < 3; i++) w[i] = rtU->gyro_valid ? rtU->gyro[i] : rtDW->last_gyro[i];
  ka = rtP->att_omega * rtP->att_omega;
  kw = 2.0 * rtP->att_zeta * rtP->att_omega;
  tau[0] = ka * (att_d[0] - rtDW->euler[0]) - kw * w[0];
  tau[1] = ka * (att_d[1] - rtDW->euler[1]) - kw * w[1];
  tau[2] = ka * wrap_angle(att_d[2] - rtDW->euler[2]) + kw * (rtU->yaw_rate_ref - w[2]);
  for (i = 0; i < 3; i++) Jw[i] = rtP->J[i] * w[i];
  rtY->torque[0] = rtP->J[0] * tau[0] + (w[1] * Jw[2] - w[2] * Jw[1]);
  rtY->torque[1] = rtP->J[1] * tau[1] + (w[2] * Jw[0] - w[0] * Jw[2]);
  rtY->torque[2] = rtP->J[2] * tau[2] + (w[0] * Jw[1] - w[1] * Jw[0]);

  for (i = 0; i < 3; i++) {
    rtY->pos_est[i] = rtDW->pos[i];
    rtY->vel_est[i] = rtDW->vel[i];
    rtY->euler_est[i] = rtDW->euler[i];
  }
}
