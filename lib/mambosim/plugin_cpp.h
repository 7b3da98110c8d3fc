#pragma once
/// <mambosim/plugin_cpp.h>: a mambosim::Controller subclass exported as a plugin through the C
/// ABI of <mambosim/plugin.h> in a few lines (docs/plugins.md). Header-only: a plugin includes it
/// and links nothing of mambosim (target mambosim::plugin gives the include paths).
///
///   std::unique_ptr<mambosim::Controller> MakeMine(const mambosim::plugin::Args& a) {
///     return std::make_unique<Mine>(a.param("kp"), a.model);
///   }
///   static const mambosim_param kMineParams[] = {{"kp", 4.0, 0.0, 100.0}};
///   MAMBOSIM_PLUGIN_CONTROLLERS(mambosim::plugin::Describe<MakeMine>("mine", kMineParams));
///
/// A whole flight code on the raw sensors is a Controller whose reads_sensors() is true and whose
/// ReadSensors(readings) takes each instant's readings before its Step; it is exported with
/// DescribeFlightCode<MakeMine>(...) instead (input MAMBOSIM_INPUT_SENSORS; Args::sensors holds the
/// sensor suite).
///
/// Every call into the controller is guarded: an exception becomes the call's error (create: a
/// configuration error; step: the run ends controller_failed with its what()), never crossing the
/// C boundary.

#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mambosim/control/controller.h>
#include <mambosim/plugin.h>

namespace mambosim::plugin {

/// What a controller is made from: its parameters (declared order), its vehicle model, Ts.
struct Args {
  std::vector<std::string> names;
  std::vector<double> values;
  VehicleParams model;
  double control_period = 0.0;  // s
  /// The sensor suite, for a flight code on the raw sensors (DescribeFlightCode); else none.
  std::optional<SensorSuiteInfo> sensors;
  /// The value of parameter `name` (std::out_of_range if it was not declared).
  double param(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return values[i];
    throw std::out_of_range("no parameter '" + name + "'");
  }
};

using Maker = std::unique_ptr<Controller> (*)(const Args& args);

inline VehicleParams ToVehicle(const mambosim_vehicle& v) {
  VehicleParams out;
  out.mass = v.mass;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.inertia(r, c) = v.inertia[3 * r + c];
  for (std::size_t i = 0; i < 4; ++i) {
    out.rotor_position_B[i] = Vector3d(v.rotor_position_B[i][0], v.rotor_position_B[i][1], v.rotor_position_B[i][2]);
    out.spin[i] = v.spin[i];
  }
  out.thrust_coefficient = v.thrust_coefficient;
  out.torque_coefficient = v.torque_coefficient;
  out.command_to_speed_sq = v.command_to_speed_sq;
  out.command_min = v.command_min;
  out.command_max = v.command_max;
  out.motor_time_constant = v.motor_time_constant;
  out.gravity = v.gravity;
  return out;
}

inline State ToState(const mambosim_state& s) {
  State x;
  x.p_I = Vector3d(s.p_I[0], s.p_I[1], s.p_I[2]);
  x.v_I = Vector3d(s.v_I[0], s.v_I[1], s.v_I[2]);
  x.q_IB = Quaterniond(s.q_IB[0], s.q_IB[1], s.q_IB[2], s.q_IB[3]);
  x.w_B = Vector3d(s.w_B[0], s.w_B[1], s.w_B[2]);
  return x;
}

inline FlatOutput ToFlatOutput(const mambosim_reference& r) {
  FlatOutput f;
  f.p_I = Vector3d(r.p_I[0], r.p_I[1], r.p_I[2]);
  f.v_I = Vector3d(r.v_I[0], r.v_I[1], r.v_I[2]);
  f.a_I = Vector3d(r.a_I[0], r.a_I[1], r.a_I[2]);
  f.j_I = Vector3d(r.j_I[0], r.j_I[1], r.j_I[2]);
  f.s_I = Vector3d(r.s_I[0], r.s_I[1], r.s_I[2]);
  f.yaw = r.yaw;
  f.yaw_rate = r.yaw_rate;
  f.yaw_accel = r.yaw_accel;
  return f;
}

inline SensorSuiteInfo ToSensorSuite(const mambosim_sensor_suite& s) {
  SensorSuiteInfo out;
  out.gyro_rate = s.gyro_rate;
  out.accel_rate = s.accel_rate;
  out.sonar_rate = s.sonar_rate;
  out.flow_rate = s.flow_rate;
  out.baro_rate = s.baro_rate;
  out.mocap_rate = s.mocap_rate;
  out.sonar_position_B = Vector3d(s.sonar_position_B[0], s.sonar_position_B[1], s.sonar_position_B[2]);
  out.flow_position_B = Vector3d(s.flow_position_B[0], s.flow_position_B[1], s.flow_position_B[2]);
  out.ground_z = s.ground_z;
  return out;
}

/// The readings as the engine's SensorReadings (model/sensor_readings.h), bit for bit.
inline SensorReadings ToSensorReadings(const mambosim_sensors& s) {
  SensorReadings r;
  r.gyro_B = Vector3d(s.gyro_B[0], s.gyro_B[1], s.gyro_B[2]);
  r.accel_B = Vector3d(s.accel_B[0], s.accel_B[1], s.accel_B[2]);
  r.sonar_range = s.sonar_range;
  r.flow_B = Vector2d(s.flow_B[0], s.flow_B[1]);
  r.baro_altitude = s.baro_altitude;
  r.mocap_p_I = Vector3d(s.mocap_p_I[0], s.mocap_p_I[1], s.mocap_p_I[2]);
  r.mocap_q_IB = Quaterniond(s.mocap_q_IB[0], s.mocap_q_IB[1], s.mocap_q_IB[2], s.mocap_q_IB[3]);
  r.gyro_valid = s.gyro_valid != 0;
  r.gyro_fresh = s.gyro_fresh != 0;
  r.accel_valid = s.accel_valid != 0;
  r.accel_fresh = s.accel_fresh != 0;
  r.sonar_valid = s.sonar_valid != 0;
  r.sonar_fresh = s.sonar_fresh != 0;
  r.flow_valid = s.flow_valid != 0;
  r.flow_fresh = s.flow_fresh != 0;
  r.baro_valid = s.baro_valid != 0;
  r.baro_fresh = s.baro_fresh != 0;
  r.mocap_valid = s.mocap_valid != 0;
  r.mocap_fresh = s.mocap_fresh != 0;
  return r;
}

namespace detail {

inline void CopyError(const char* what, char* error, std::size_t size) {
  if (size == 0) return;
  std::snprintf(error, size, "%s", what);
}

template <Maker make>
struct Thunks {
  static void* Create(const mambosim_create_args* a, char* error, std::size_t size) {
    try {
      Args args;
      for (std::uint32_t i = 0; i < a->param_count; ++i) {
        args.names.emplace_back(a->param_names[i]);
        args.values.push_back(a->params[i]);
      }
      args.model = ToVehicle(*a->model);
      args.control_period = a->control_period;
      if (a->sensors) args.sensors = ToSensorSuite(*a->sensors);
      std::unique_ptr<Controller> controller = make(args);
      if (!controller) {
        CopyError("the factory made no controller", error, size);
        return nullptr;
      }
      return controller.release();
    } catch (const std::exception& e) {
      CopyError(e.what(), error, size);
    } catch (...) {
      CopyError("an exception that is not a std::exception", error, size);
    }
    return nullptr;
  }
  static void Reset(void* self) {
    try {
      static_cast<Controller*>(self)->Reset();
    } catch (...) {
      // Reset() has no error channel: a controller whose reset throws fails its first step.
    }
  }
  static int Step(void* self, const mambosim_step_input* in, mambosim_command* out, char* error, std::size_t size) {
    try {
      Controller* c = static_cast<Controller*>(self);
      if (in->has_sensors) {
        const SensorReadings readings = ToSensorReadings(in->sensors);  // valid until Step returns
        c->ReadSensors(readings);
        Put(c->Step(in->t, ToState(in->estimate), ToFlatOutput(in->reference)), out);
      } else {
        Put(c->Step(in->t, ToState(in->estimate), ToFlatOutput(in->reference)), out);
      }
      return 0;
    } catch (const std::exception& e) {
      CopyError(e.what(), error, size);
    } catch (...) {
      CopyError("an exception that is not a std::exception", error, size);
    }
    return 1;
  }
  static void Put(const Wrench& w, mambosim_command* out) {
    out->u[0] = w.thrust;
    out->u[1] = w.tau_B.x();
    out->u[2] = w.tau_B.y();
    out->u[3] = w.tau_B.z();
  }
  static void Allocated(void* self, const mambosim_allocation* a) {
    Allocation allocation;
    allocation.motor_cmd = Vector4d(a->motor_cmd[0], a->motor_cmd[1], a->motor_cmd[2], a->motor_cmd[3]);
    allocation.saturated = a->saturated != 0;
    try {
      static_cast<Controller*>(self)->Allocated(allocation);
    } catch (...) {
    }
  }
  static void Destroy(void* self) { delete static_cast<Controller*>(self); }
};

}  // namespace detail

/// The C ABI's description of the controller `make` builds (a wrench on the estimate), under
/// `name` with the `params` it declares (an array that lives as long as the library).
template <Maker make, std::size_t N>
mambosim_controller Describe(const char* name, const mambosim_param (&params)[N]) {
  mambosim_controller c{};
  c.name = name;
  c.input = MAMBOSIM_INPUT_ESTIMATE;
  c.command_level = MAMBOSIM_COMMAND_WRENCH;
  c.params = params;
  c.param_count = static_cast<std::uint32_t>(N);
  c.create = &detail::Thunks<make>::Create;
  c.reset = &detail::Thunks<make>::Reset;
  c.step = &detail::Thunks<make>::Step;
  c.allocated = &detail::Thunks<make>::Allocated;
  c.destroy = &detail::Thunks<make>::Destroy;
  return c;
}

/// The same for a whole flight code on the raw sensors (input MAMBOSIM_INPUT_SENSORS): its
/// ReadSensors gets each instant's readings before its Step (which returns the wrench); the
/// scenario must fly an onboard estimator, whose estimate Step still gets.
template <Maker make, std::size_t N>
mambosim_controller DescribeFlightCode(const char* name, const mambosim_param (&params)[N]) {
  mambosim_controller c = Describe<make>(name, params);
  c.input = MAMBOSIM_INPUT_SENSORS;
  return c;
}

/// The same for a controller without parameters.
template <Maker make>
mambosim_controller Describe(const char* name) {
  static const mambosim_param kNone[1] = {{"", 0.0, 0.0, 0.0}};
  mambosim_controller c = Describe<make>(name, kNone);
  c.params = nullptr;
  c.param_count = 0;
  return c;
}

}  // namespace mambosim::plugin

/// Defines the library's mambosim_plugin() returning the controllers given (each a Describe<...>).
#define MAMBOSIM_PLUGIN_CONTROLLERS(...)                                                               \
  extern "C" MAMBOSIM_PLUGIN_EXPORT const mambosim_plugin_table* mambosim_plugin(uint32_t) {           \
    static const mambosim_controller controllers[] = {__VA_ARGS__};                                    \
    static const mambosim_plugin_table table = {                                                       \
        MAMBOSIM_PLUGIN_ABI_VERSION, static_cast<uint32_t>(sizeof(controllers) / sizeof(controllers[0])), \
        controllers};                                                                                  \
    return &table;                                                                                     \
  }
