/* <mambosim/plugin.h>: the C ABI of mambosim controller plugins (docs/plugins.md).
 *
 * A plugin is a shared library that exports one function, mambosim_plugin(), returning a table
 * of the controllers it holds. A scenario names the library and one controller in it:
 *
 *   controller: {type: plugin, library: build/libmine.so, name: mine, params: {kp: 4}}
 *
 * mambosim loads the library once per scenario (dlopen), checks the ABI version, validates the
 * `params:` keys against the controller's declared parameters, and then, for each run, calls
 * create() once, reset() before the first step, step() at every control instant, allocated()
 * after every step (if given) and destroy() at the end. Every call for one instance comes from
 * one thread; different runs (a sweep's threads) have different instances, so a plugin that keeps
 * its state in the instance needs no locks. A plugin must not keep mutable global state.
 *
 * A plugin is either a controller on the estimate (input MAMBOSIM_INPUT_ESTIMATE: the state the
 * onboard estimator, or the truth sensor, gives) or a whole flight code on the raw sensor readings
 * (MAMBOSIM_INPUT_SENSORS: the readings as the flight software receives them; the scenario must
 * have an estimator, whose estimate is passed too). It returns a command at the level it declares.
 *
 * Plain C99: every struct is doubles and 32-bit integers, the same layout from C, C++, Rust
 * (#[repr(C)]) or a Simulink Embedded Coder wrapper. Frames as in mambosim: I inertial (NED),
 * B body (FRD); quaternions (w, x, y, z) rotating B into I; SI units. No call may let a C++
 * exception or a Rust panic escape: report failure through the return value and `error`.
 */
#ifndef MAMBOSIM_PLUGIN_H
#define MAMBOSIM_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The version of this header's structs and calls. A library built against another version is
 * refused at load (its mambosim_plugin_table.abi_version differs). Version 2 added
 * mambosim_sensor_suite (create_args.sensors) when MAMBOSIM_INPUT_SENSORS became flyable. */
#define MAMBOSIM_PLUGIN_ABI_VERSION 2u

/* What step() reads. */
enum mambosim_input {
  MAMBOSIM_INPUT_ESTIMATE = 0, /* the estimate and the reference */
  MAMBOSIM_INPUT_SENSORS = 1   /* the raw sensor readings as well (needs an onboard estimator) */
};

/* The level of the command step() returns, and what its four numbers u[0..3] are: the engine's
 * command levels, from the motors up (docs/design.md §3.1). A level above the wrench is flown by
 * the Mambo flight control system's inner loops with their gains, a level below it past the mixer;
 * a number outside 0..6 is refused at load. */
enum mambosim_command_level {
  MAMBOSIM_COMMAND_MOTORS = 0,       /* motor commands cmd1..cmd4 (the vehicle's command units) */
  MAMBOSIM_COMMAND_ROTOR_SPEEDS = 1, /* rotor speeds ω1..ω4, rad/s */
  MAMBOSIM_COMMAND_WRENCH = 2,       /* thrust F (N, along -z_B), torque τ_B x, y, z (N·m) */
  MAMBOSIM_COMMAND_THRUST_RATES = 3, /* F (N), body rates p, q, r (rad/s) */
  MAMBOSIM_COMMAND_ATTITUDE = 4,     /* F (N), roll, pitch, yaw (rad, ZYX) */
  MAMBOSIM_COMMAND_VELOCITY = 5,     /* v_I x, y, z (m/s, NED), yaw (rad) */
  MAMBOSIM_COMMAND_POSITION = 6      /* p_I x, y, z (m, NED), yaw (rad) */
};

/* A vehicle state: the estimate the controller flies on. */
typedef struct mambosim_state {
  double p_I[3];  /* m */
  double v_I[3];  /* m/s */
  double q_IB[4]; /* w, x, y, z */
  double w_B[3];  /* rad/s */
} mambosim_state;

/* The reference's flat outputs at t (docs/design.md §4). */
typedef struct mambosim_reference {
  double p_I[3], v_I[3], a_I[3], j_I[3], s_I[3]; /* m, m/s, m/s², m/s³, m/s⁴ */
  double yaw, yaw_rate, yaw_accel;               /* rad, rad/s, rad/s² */
} mambosim_reference;

/* The raw sensor readings at t, as the flight software holds them (input MAMBOSIM_INPUT_SENSORS):
 * the latest reading of every sensor, after its delay, the same readings the onboard estimator
 * consumes at this instant. `valid`: the sensor has a good reading (the range sensor in range and
 * its echo not lost, the flow camera high enough and matching, a reading has arrived at all);
 * `fresh`: it arrived at this control instant (a sensor slower than the control rate holds its
 * last reading in between, not fresh). An invalid reading's numbers are 0. B is FRD (x forward,
 * y right, z down), I NED. Rates: mambosim_sensor_suite. */
typedef struct mambosim_sensors {
  double gyro_B[3];     /* rad/s: w_B, the body's angular velocity in B (p, q, r), with bias and noise */
  double accel_B[3];    /* m/s²: specific force in B, f_B = R_IBᵀ (a_I − g e3): (0, 0, −g) level at
                           rest, 0 in free fall (the thrust of hover reads −z_B) */
  double sonar_range;   /* m: distance from the range sensor to the ground along z_B (slant range
                           through the tilt: the height is range · cos(tilt)) */
  double flow_B[2];     /* rad/s: optical flow, the angular rate of the line of sight to the ground
                           point under the camera, in B: (v_B,y / d − p, −v_B,x / d − q), d = the
                           distance along z_B; the rotation part is removed with the gyro */
  double baro_altitude; /* m: barometric altitude above the start-up level, positive up (−z plus
                           a drifting bias) */
  double mocap_p_I[3];  /* m: motion-capture position in I (lab set-ups; else not valid) */
  double mocap_q_IB[4]; /* w, x, y, z: motion-capture attitude */
  int32_t gyro_valid, gyro_fresh, accel_valid, accel_fresh, sonar_valid, sonar_fresh;
  int32_t flow_valid, flow_fresh, baro_valid, baro_fresh, mocap_valid, mocap_fresh;
} mambosim_sensors;

/* What a flight code on the raw sensors is told of them at create() (create_args.sensors): the
 * scenario's sensor suite. A rate 0 is a sensor not fitted (never valid). The sensors are read on
 * the control grid: a sensor of rate f gives a reading at the first control instant at or after
 * each of its ticks n/f, `delay` control periods later. */
typedef struct mambosim_sensor_suite {
  double gyro_rate, accel_rate, sonar_rate, flow_rate, baro_rate, mocap_rate; /* Hz */
  double sonar_position_B[3]; /* m: where the range is measured from, in B */
  double flow_position_B[3];  /* m: the flow camera, in B */
  double ground_z;            /* m: the floor in I (NED z) the flight software measures altitude from */
} mambosim_sensor_suite;

/* What step() reads at one control instant. */
typedef struct mambosim_step_input {
  double t;                     /* s */
  mambosim_state estimate;      /* what the estimator (or the truth sensor) gives */
  mambosim_reference reference; /* the reference at t */
  int32_t has_sensors;          /* 1: `sensors` holds this instant's readings (input SENSORS) */
  int32_t reserved;
  mambosim_sensors sensors;
} mambosim_step_input;

/* What step() writes: the four numbers of its declared level (enum mambosim_command_level).
 * mambosim zeroes them before each call. */
typedef struct mambosim_command {
  double u[4];
} mambosim_command;

/* What the allocator made of the last command, before the next step: the motor commands it
 * holds and whether any is at an end of its range (the input of an anti-windup). */
typedef struct mambosim_allocation {
  double motor_cmd[4];
  int32_t saturated;
  int32_t reserved;
} mambosim_allocation;

/* The vehicle the controller believes it flies (the scenario's controller.model): its wrench is
 * mixed with these coefficients. Rotor i sits at rotor_position_B[i], spins spin[i] (+1 clockwise
 * seen from above); thrust b ω², torque k ω², ω² = command_to_speed_sq · command. */
typedef struct mambosim_vehicle {
  double mass;                   /* kg */
  double inertia[9];             /* kg·m², row-major, in B */
  double rotor_position_B[4][3]; /* m */
  double spin[4];
  double thrust_coefficient;     /* b, N/(rad/s)² */
  double torque_coefficient;     /* k, N·m/(rad/s)² */
  double command_to_speed_sq;    /* (rad/s)² per command unit */
  double command_min, command_max;
  double motor_time_constant;    /* s (0: rotor speeds follow the command at once) */
  double gravity;                /* m/s² */
} mambosim_vehicle;

/* One number of a controller's `params:` section. */
typedef struct mambosim_param {
  const char* name;     /* letters, digits and _ */
  double default_value; /* used when the key is absent */
  double min, max;      /* the accepted range, both ends included */
} mambosim_param;

/* What create() is given. */
typedef struct mambosim_create_args {
  const mambosim_vehicle* model;
  double control_period;   /* s */
  const double* params;    /* one value per declared parameter, in declaration order */
  const char* const* param_names; /* their names, the same order */
  uint32_t param_count;
  uint32_t reserved;
  /* The sensor suite (input MAMBOSIM_INPUT_SENSORS; NULL for a controller on the estimate). */
  const mambosim_sensor_suite* sensors;
} mambosim_create_args;

/* One controller of a library. `error` is a buffer of `error_size` bytes for a message
 * (NUL-terminated) when a call fails. */
typedef struct mambosim_controller {
  const char* name;            /* the scenario's controller.name */
  uint32_t input;              /* enum mambosim_input */
  uint32_t command_level;      /* enum mambosim_command_level */
  const mambosim_param* params;
  uint32_t param_count;
  uint32_t reserved;
  /* A new instance, or NULL with a message (a configuration error: nothing flies). */
  void* (*create)(const mambosim_create_args* args, char* error, size_t error_size);
  /* Clear every state (integrators, filters) as at creation; called before the first step. */
  void (*reset)(void* self);
  /* One control step; 0 on success, else the run ends as controller_failed with the message. */
  int (*step)(void* self, const mambosim_step_input* in, mambosim_command* out, char* error, size_t error_size);
  /* Optional (NULL: not called): the allocation of the command just returned. */
  void (*allocated)(void* self, const mambosim_allocation* allocation);
  void (*destroy)(void* self);
} mambosim_controller;

/* What mambosim_plugin() returns. abi_version comes first in every version of this header. */
typedef struct mambosim_plugin_table {
  uint32_t abi_version; /* MAMBOSIM_PLUGIN_ABI_VERSION of the header the library was built with */
  uint32_t controller_count;
  const mambosim_controller* controllers;
} mambosim_plugin_table;

#if defined(_WIN32)
#define MAMBOSIM_PLUGIN_EXPORT __declspec(dllexport)
#else
#define MAMBOSIM_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* The one symbol a plugin exports. `host_abi_version` is the loading mambosim's
 * MAMBOSIM_PLUGIN_ABI_VERSION; the table lives as long as the library. */
MAMBOSIM_PLUGIN_EXPORT const mambosim_plugin_table* mambosim_plugin(uint32_t host_abi_version);

/* The symbol's name, for the loader. */
#define MAMBOSIM_PLUGIN_SYMBOL "mambosim_plugin"

#ifdef __cplusplus
}
#endif

#endif /* MAMBOSIM_PLUGIN_H */
