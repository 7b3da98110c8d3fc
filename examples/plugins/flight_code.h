/*
 * flight_code.h
 *
 * A whole flight code for the Parrot Mambo on its raw sensors, written the way Simulink Embedded
 * Coder emits a model with the code interface packaging "Reusable function" and root-level I/O
 * passed as structure references: the model's inputs (ExtU_flight_code_T rtU: IMU, sonar, optical
 * flow, barometer, the reference), outputs (ExtY_flight_code_T rtY: the thrust and body torque,
 * the model's own estimate), states (DW_flight_code_T) and parameters (P_flight_code_T) in
 * structures, and flight_code_initialize() / flight_code_step() called once and at every 5 ms tick.
 * It is an example, not generated code: plain C99, hand-written in that shape (docs/plugins.md,
 * "Sensor input").
 *
 * Its estimator follows the structure of the MathWorks minidrone flight software's: a
 * complementary filter for roll and pitch (gyro-integrated ZYX Euler angles pulled towards the
 * accelerometer's gravity direction), yaw from the gyro, altitude from the sonar through the tilt
 * with the barometer as its fallback (a fixed-gain filter on the accelerometer's vertical
 * acceleration), and horizontal velocity from the optical flow de-rotated with the gyro and scaled
 * by the height (fused with the accelerometer), the position integrated from it. Its controller is
 * a cascade: position PD with feed-forward acceleration and an altitude integrator, giving the
 * thrust and the roll/pitch set-points; attitude PD giving the body torque.
 *
 * Frames: I inertial NED, B body FRD; SI units. Sensors as <mambosim/plugin.h> gives them.
 */
#ifndef RTW_HEADER_flight_code_h_
#define RTW_HEADER_flight_code_h_

#include "rtwtypes.h"

/* External inputs (root inport signals) */
typedef struct {
  real_T gyro[3];         /* rad/s, body rates in B */
  real_T accel[3];        /* m/s^2, specific force in B ((0, 0, -g) level at rest) */
  real_T sonar;           /* m, range along z_B */
  real_T flow[2];         /* rad/s, line-of-sight rate of the ground in B */
  real_T baro;            /* m, altitude above the start-up level (up) */
  boolean_T gyro_valid, gyro_fresh, accel_valid, accel_fresh;
  boolean_T sonar_valid, sonar_fresh, flow_valid, flow_fresh, baro_valid, baro_fresh;
  real_T pos_ref[3];      /* m, NED */
  real_T vel_ref[3];      /* m/s */
  real_T acc_ref[3];      /* m/s^2 */
  real_T yaw_ref;         /* rad */
  real_T yaw_rate_ref;    /* rad/s */
} ExtU_flight_code_T;

/* External outputs (root outport signals) */
typedef struct {
  real_T thrust;          /* N, along -z_B */
  real_T torque[3];       /* N m, in B */
  real_T pos_est[3];      /* m, the model's own estimate */
  real_T vel_est[3];      /* m/s */
  real_T euler_est[3];    /* rad, roll, pitch, yaw (ZYX) */
} ExtY_flight_code_T;

/* Block states (default storage) */
typedef struct {
  real_T euler[3];        /* attitude estimate */
  real_T pos[3];          /* position estimate */
  real_T vel[3];          /* velocity estimate */
  real_T baro_bias;       /* m, barometer minus the altitude estimate */
  real_T acc_bias[2];     /* m/s^2, the horizontal acceleration's bias in I (tilt, accelerometer) */
  real_T accel_lp[3];     /* m/s^2, low-passed accelerometer (attitude correction) */
  real_T last_gyro[3];    /* the IMU held over the last period (zero-order hold) */
  real_T last_accel[3];
  real_T z_int;           /* m s, the altitude integrator */
  real_T sonar_age;       /* s since the last valid sonar reading */
  boolean_T have_imu;
  boolean_T have_accel_lp;
  boolean_T have_baro;
} DW_flight_code_T;

/* Parameters (default storage): set before flight_code_initialize */
typedef struct {
  real_T Ts;              /* s, the step period */
  real_T mass;            /* kg */
  real_T J[3];            /* kg m^2, principal inertia */
  real_T g;               /* m/s^2 */
  real_T accel_rate;      /* Hz */
  real_T sonar_rate;      /* Hz */
  real_T flow_rate;       /* Hz */
  real_T baro_rate;       /* Hz */
  real_T ground_z;        /* m, the floor (NED z) */
  real_T min_flow_height; /* m, below it the flow is not used */
  real_T att_tau;         /* s, complementary filter time constant */
  real_T acc_gate;        /* | |f|/g - 1 | above it: no attitude correction */
  real_T acc_lp_hz;       /* Hz, the attitude correction's accelerometer low-pass */
  real_T alt_omega;       /* rad/s, altitude filter bandwidth on the sonar */
  real_T baro_omega;      /* rad/s, on the barometer when the sonar is out */
  real_T flow_omega;      /* rad/s, velocity filter bandwidth on the flow */
  real_T flow_bias_omega; /* rad/s, the acceleration bias's bandwidth on the flow */
  real_T pos_omega, pos_zeta;   /* position loop, horizontal */
  real_T z_omega, z_zeta;       /* position loop, altitude */
  real_T alt_ki;          /* 1/s^3, altitude integrator */
  real_T att_omega, att_zeta;   /* attitude loop */
  real_T max_tilt;        /* rad, set-point limit */
  real_T init_pos[3], init_vel[3], init_euler[3]; /* the start-up state */
} P_flight_code_T;

/* Real-time Model Data Structure */
typedef struct tag_RTM_flight_code_T {
  const char_T *errorStatus;
  P_flight_code_T *defaultParam;
  DW_flight_code_T *dwork;
} RT_MODEL_flight_code_T;

/* Model entry point functions */
extern void flight_code_initialize(RT_MODEL_flight_code_T *const rtM, ExtU_flight_code_T *rtU,
                                   ExtY_flight_code_T *rtY);
extern void flight_code_step(RT_MODEL_flight_code_T *const rtM, ExtU_flight_code_T *rtU, ExtY_flight_code_T *rtY);

#endif /* RTW_HEADER_flight_code_h_ */
