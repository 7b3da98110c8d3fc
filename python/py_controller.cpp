#include "py_controller.h"

#include <cmath>
#include <stdexcept>

#include <pybind11/numpy.h>

namespace mambosim {

namespace {

// Offsets into the one buffer the NumPy views see.
constexpr int kP = 0, kV = 3, kQ = 6, kW = 10;                             // the estimate: 13
constexpr int kRefP = 13, kRefV = 16, kRefA = 19, kRefJ = 22, kRefS = 25;  // the reference: 15
constexpr int kMotor = 28;                                                 // the allocation: 4
// The raw sensor readings (inputs = "sensors"): 17 doubles, then 12 flags as NumPy bools.
constexpr int kGyro = 32, kAccel = 35, kSonar = 38, kFlow = 39, kBaro = 41, kMocapP = 42, kMocapQ = 45;
constexpr int kFlags = 49;     // the flags' bytes start here (2 doubles hold 12 bools)
constexpr int kBufferSize = 51;
// The flags' names in their byte order, as mambosim_sensors (<mambosim/plugin.h>) orders them.
constexpr const char* kFlagNames[12] = {"gyro_valid", "gyro_fresh", "accel_valid", "accel_fresh",
                                        "sonar_valid", "sonar_fresh", "flow_valid", "flow_fresh",
                                        "baro_valid", "baro_fresh", "mocap_valid", "mocap_fresh"};

// A read-only view of n doubles at `data`, keeping `owner` (the buffer's capsule) alive.
py::array View(double* data, py::ssize_t n, const py::capsule& owner) {
  py::array_t<double> a({n}, {static_cast<py::ssize_t>(sizeof(double))}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return std::move(a);
}

// A read-only 0-d view of one value at `data` (a scalar refilled in place: float(x) or bool(x)
// keeps its value).
template <class T>
py::array Scalar(T* data, const py::capsule& owner) {
  py::array_t<T> a(std::vector<py::ssize_t>{}, std::vector<py::ssize_t>{}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return std::move(a);
}

void Put3(double* at, const Vector3d& v) {
  at[0] = v.x();
  at[1] = v.y();
  at[2] = v.z();
}

// The GIL for one call from the engine's loop. A C++ thread without a Python thread state (a
// sweep's worker, the thread a run flies on) gets one at its first call and keeps it until it
// ends, so that taking the GIL per control step is PyGILState_Ensure's lock, not a thread state
// made and destroyed each time. A thread that has one (Python's own) or holds the GIL already is
// served by PyGILState_Ensure as usual.
class Gil {
 public:
  Gil() {
    if (!PyGILState_GetThisThreadState()) Keep();
    state_ = PyGILState_Ensure();
  }
  ~Gil() { PyGILState_Release(state_); }
  Gil(const Gil&) = delete;
  Gil& operator=(const Gil&) = delete;

 private:
  // One more PyGILState_Ensure than Release on this thread, undone when the thread ends.
  static void Keep() {
    struct Keeper {
      Keeper() {
        PyGILState_Ensure();  // makes this thread's state and takes the GIL ...
        tstate = PyEval_SaveThread();  // ... which is given back, the state kept
      }
      ~Keeper() {
        if (!Py_IsInitialized()) return;  // the interpreter is gone, and its thread states with it
        PyEval_RestoreThread(tstate);
        PyGILState_Release(PyGILState_UNLOCKED);  // the last count: the state is deleted, the GIL released
      }
      PyThreadState* tstate = nullptr;
    };
    thread_local Keeper keeper;
  }
  PyGILState_STATE state_;
};

// Sets obj.key = float(v); false (a Python error set) when it fails.
bool SetFloat(PyObject* obj, PyObject* key, double v) {
  PyObject* f = PyFloat_FromDouble(v);
  if (!f) return false;
  const int rc = PyObject_SetAttr(obj, key, f);
  Py_DECREF(f);
  return rc == 0;
}

// inputs = "sensors" (a flight code on the raw readings) or "estimate" (the default).
bool ReadsSensors(const py::object& object) {
  const py::object inputs = py::getattr(object, "inputs", py::none());
  if (inputs.is_none()) return false;
  if (py::isinstance<py::str>(inputs)) {
    const std::string s = inputs.cast<std::string>();
    if (s == "estimate") return false;
    if (s == "sensors") return true;
  }
  throw std::invalid_argument("inputs: expected \"estimate\" or \"sensors\", got " +
                              py::repr(inputs).cast<std::string>());
}

CommandLevel LevelOf(const py::object& object) {
  const py::object level = py::getattr(object, "command_level", py::none());
  if (level.is_none()) return CommandLevel::kWrench;
  if (py::isinstance<py::str>(level))
    if (const auto l = ParseCommandLevel(level.cast<std::string>())) return *l;
  std::string known;
  for (const char* n : CommandLevelNames()) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("command_level: expected one of " + known + ", got " +
                              py::repr(level).cast<std::string>());
}

}  // namespace

struct PyController::Views {
  py::object object, step, reset, allocated;
  double* buffer = nullptr;  // owned by `owner`, which every view keeps
  py::capsule owner;
  py::object estimate, reference, allocation, sensors;
  py::object yaw_key, yaw_rate_key, yaw_accel_key, saturated_key;
};

std::string FormatPythonError(py::error_already_set& e) {
  try {
    const py::object format = py::module_::import("traceback").attr("format_exception");
    std::string text;
    for (const py::handle line : format(e.type(), e.value(), e.trace())) text += line.cast<std::string>();
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  } catch (...) {
    return e.what();
  }
}

py::object VehicleModelObject(const VehicleParams& v, const std::optional<SensorSuiteInfo>& sensors) {
  py::array_t<double> inertia({3, 3});
  py::array_t<double> rotors({4, 3});
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) inertia.mutable_at(r, c) = v.inertia(r, c);
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c) rotors.mutable_at(i, c) = v.rotor_position_B[static_cast<std::size_t>(i)][c];
  py::list spin;
  for (double s : v.spin) spin.append(s);
  const py::module_ m = py::module_::import("mambosim._controllers");
  py::object suite = py::none();
  if (sensors) {
    const SensorSuiteInfo& s = *sensors;
    auto vec = [](const Vector3d& x) {
      py::array_t<double> a(3);
      for (int i = 0; i < 3; ++i) a.mutable_at(i) = x[i];
      return a;
    };
    suite = m.attr("SensorSuite")(py::arg("gyro_rate") = s.gyro_rate, py::arg("accel_rate") = s.accel_rate,
                                  py::arg("sonar_rate") = s.sonar_rate, py::arg("flow_rate") = s.flow_rate,
                                  py::arg("baro_rate") = s.baro_rate, py::arg("mocap_rate") = s.mocap_rate,
                                  py::arg("sonar_position_B") = vec(s.sonar_position_B),
                                  py::arg("flow_position_B") = vec(s.flow_position_B),
                                  py::arg("ground_z") = s.ground_z);
  }
  return m.attr("VehicleModel")(py::arg("sensors") = suite, py::arg("mass") = v.mass, py::arg("inertia") = inertia, py::arg("gravity") = v.gravity,
                            py::arg("rotor_position_B") = rotors, py::arg("spin") = spin,
                            py::arg("thrust_coefficient") = v.thrust_coefficient,
                            py::arg("torque_coefficient") = v.torque_coefficient,
                            py::arg("command_to_speed_sq") = v.command_to_speed_sq,
                            py::arg("command_min") = v.command_min, py::arg("command_max") = v.command_max,
                            py::arg("motor_time_constant") = v.motor_time_constant);
}

PyController::PyController(py::object object, const VehicleParams& model) : model_(model), views_(new Views) {
  Gil gil;
  Views& w = *views_;
  w.object = std::move(object);
  if (!py::hasattr(w.object, "step") || !PyCallable_Check(w.object.attr("step").ptr()))
    throw std::invalid_argument("a Python controller needs a step(t, estimate, reference) method, and " +
                                py::repr(w.object).cast<std::string>() + " has none");
  level_ = LevelOf(w.object);
  sensors_ = ReadsSensors(w.object);
  w.step = w.object.attr("step");
  w.reset = py::getattr(w.object, "reset", py::none());
  w.allocated = py::getattr(w.object, "allocated", py::none());
  const py::object name = py::getattr(w.object, "name", py::none());
  name_ = py::isinstance<py::str>(name) ? name.cast<std::string>()
                                        : py::type::handle_of(w.object).attr("__name__").cast<std::string>();
  w.buffer = new double[kBufferSize]();
  w.owner = py::capsule(w.buffer, [](void* p) { delete[] static_cast<double*>(p); });
  const py::module_ m = py::module_::import("mambosim._controllers");
  w.estimate = m.attr("Estimate")();
  w.estimate.attr("p_I") = View(w.buffer + kP, 3, w.owner);
  w.estimate.attr("v_I") = View(w.buffer + kV, 3, w.owner);
  w.estimate.attr("q_IB") = View(w.buffer + kQ, 4, w.owner);
  w.estimate.attr("w_B") = View(w.buffer + kW, 3, w.owner);
  w.reference = m.attr("Reference")();
  w.reference.attr("p_I") = View(w.buffer + kRefP, 3, w.owner);
  w.reference.attr("v_I") = View(w.buffer + kRefV, 3, w.owner);
  w.reference.attr("a_I") = View(w.buffer + kRefA, 3, w.owner);
  w.reference.attr("j_I") = View(w.buffer + kRefJ, 3, w.owner);
  w.reference.attr("s_I") = View(w.buffer + kRefS, 3, w.owner);
  w.allocation = m.attr("Allocation")();
  w.allocation.attr("motor_cmd") = View(w.buffer + kMotor, 4, w.owner);
  if (sensors_) {
    w.sensors = m.attr("Sensors")();
    w.sensors.attr("gyro_B") = View(w.buffer + kGyro, 3, w.owner);
    w.sensors.attr("accel_B") = View(w.buffer + kAccel, 3, w.owner);
    w.sensors.attr("sonar_range") = Scalar(w.buffer + kSonar, w.owner);
    w.sensors.attr("flow_B") = View(w.buffer + kFlow, 2, w.owner);
    w.sensors.attr("baro_altitude") = Scalar(w.buffer + kBaro, w.owner);
    w.sensors.attr("mocap_p_I") = View(w.buffer + kMocapP, 3, w.owner);
    w.sensors.attr("mocap_q_IB") = View(w.buffer + kMocapQ, 4, w.owner);
    bool* flags = reinterpret_cast<bool*>(w.buffer + kFlags);
    for (int i = 0; i < 12; ++i) w.sensors.attr(kFlagNames[i]) = Scalar(flags + i, w.owner);
  }
  w.yaw_key = py::str("yaw");
  w.yaw_rate_key = py::str("yaw_rate");
  w.yaw_accel_key = py::str("yaw_accel");
  w.saturated_key = py::str("saturated");
  w.reference.attr(w.yaw_key) = 0.0;
  w.reference.attr(w.yaw_rate_key) = 0.0;
  w.reference.attr(w.yaw_accel_key) = 0.0;
  w.allocation.attr(w.saturated_key) = false;
}

PyController::~PyController() {
  Gil gil;
  views_.reset();
}

Vector4d PyController::Call(double t, const State& x, const FlatOutput& ref) {
  if (!pending_error_.empty()) throw std::runtime_error(pending_error_);
  Gil gil;
  Views& w = *views_;
  double* b = w.buffer;
  Put3(b + kP, x.p_I);
  Put3(b + kV, x.v_I);
  b[kQ] = x.q_IB.w();
  b[kQ + 1] = x.q_IB.x();
  b[kQ + 2] = x.q_IB.y();
  b[kQ + 3] = x.q_IB.z();
  Put3(b + kW, x.w_B);
  Put3(b + kRefP, ref.p_I);
  Put3(b + kRefV, ref.v_I);
  Put3(b + kRefA, ref.a_I);
  Put3(b + kRefJ, ref.j_I);
  Put3(b + kRefS, ref.s_I);
  if (sensors_) {
    if (!readings_) throw std::runtime_error("Python controller '" + name_ + "' reads the raw sensors, and none were given");
    FillSensors(*readings_);
    readings_ = nullptr;
  }
  PyObject* r = w.reference.ptr();
  PyObject* result = nullptr;
  if (SetFloat(r, w.yaw_key.ptr(), ref.yaw) && SetFloat(r, w.yaw_rate_key.ptr(), ref.yaw_rate) &&
      SetFloat(r, w.yaw_accel_key.ptr(), ref.yaw_accel)) {
    if (PyObject* time = PyFloat_FromDouble(t)) {
      result = sensors_ ? PyObject_CallFunctionObjArgs(w.step.ptr(), time, w.estimate.ptr(), r, w.sensors.ptr(), nullptr)
                        : PyObject_CallFunctionObjArgs(w.step.ptr(), time, w.estimate.ptr(), r, nullptr);
      Py_DECREF(time);
    }
  }
  if (!result) {
    py::error_already_set e;
    throw std::runtime_error("Python controller '" + name_ + "' raised:\n" + FormatPythonError(e));
  }
  Vector4d u;
  bool ok = false;
  if (PyObject* seq = PySequence_Fast(result, "")) {
    if (PySequence_Fast_GET_SIZE(seq) == 4) {
      ok = true;
      for (int i = 0; i < 4 && ok; ++i) {
        PyObject* item = PySequence_Fast_GET_ITEM(seq, i);
        // Numbers only: a bool or a str that happens to convert is a mistake.
        ok = !PyBool_Check(item) && (PyFloat_Check(item) || PyLong_Check(item) || PyNumber_Check(item));
        if (ok) {
          u[i] = PyFloat_AsDouble(item);
          ok = !(u[i] == -1.0 && PyErr_Occurred());
        }
      }
    }
    Py_DECREF(seq);
  }
  if (!ok) {
    PyErr_Clear();
    std::string got;
    try {
      got = py::repr(py::handle(result)).cast<std::string>();
    } catch (py::error_already_set&) {
      got = "an object without a repr";
    }
    Py_DECREF(result);
    if (got.size() > 200) got = got.substr(0, 200) + "...";
    throw std::runtime_error("Python controller '" + name_ + "': step() must return 4 numbers at level " +
                             ToString(level_) + ", got " + got);
  }
  Py_DECREF(result);
  return u;
}

Wrench PyController::Step(double t, const State& x, const FlatOutput& ref) {
  if (level_ != CommandLevel::kWrench)
    throw std::runtime_error("Python controller '" + name_ + "' commands at level " + ToString(level_) +
                             ", not a wrench");
  const Vector4d u = Call(t, x, ref);
  Wrench out;
  out.thrust = u[0];
  out.tau_B = Vector3d(u[1], u[2], u[3]);
  return out;
}

Command PyController::StepCommand(double t, const State& x, const FlatReference& ref) {
  return {level_, Call(t, x, ref.flat)};
}

void PyController::Allocated(const Allocation& allocation) {
  if (views_->allocated.is_none()) return;
  Gil gil;
  Views& w = *views_;
  for (int i = 0; i < 4; ++i) w.buffer[kMotor + i] = allocation.motor_cmd[i];
  if (PyObject_SetAttr(w.allocation.ptr(), w.saturated_key.ptr(), allocation.saturated ? Py_True : Py_False) == 0) {
    if (PyObject* r = PyObject_CallFunctionObjArgs(w.allocated.ptr(), w.allocation.ptr(), nullptr)) {
      Py_DECREF(r);
      return;
    }
  }
  // Allocated has no error channel: the error fails the next step instead.
  py::error_already_set e;
  pending_error_ = "Python controller '" + name_ + "': allocated() raised:\n" + FormatPythonError(e);
}

void PyController::ReadSensors(const SensorReadings& readings) { readings_ = &readings; }

void PyController::FillSensors(const SensorReadings& r) {
  double* b = views_->buffer;
  Put3(b + kGyro, r.gyro_B);
  Put3(b + kAccel, r.accel_B);
  b[kSonar] = r.sonar_range;
  b[kFlow] = r.flow_B.x();
  b[kFlow + 1] = r.flow_B.y();
  b[kBaro] = r.baro_altitude;
  Put3(b + kMocapP, r.mocap_p_I);
  b[kMocapQ] = r.mocap_q_IB.w();
  b[kMocapQ + 1] = r.mocap_q_IB.x();
  b[kMocapQ + 2] = r.mocap_q_IB.y();
  b[kMocapQ + 3] = r.mocap_q_IB.z();
  bool* f = reinterpret_cast<bool*>(b + kFlags);
  const bool flags[12] = {r.gyro_valid,  r.gyro_fresh,  r.accel_valid, r.accel_fresh, r.sonar_valid, r.sonar_fresh,
                          r.flow_valid,  r.flow_fresh,  r.baro_valid,  r.baro_fresh,  r.mocap_valid, r.mocap_fresh};
  for (int i = 0; i < 12; ++i) f[i] = flags[i];
}

void PyController::Reset() {
  pending_error_.clear();
  if (views_->reset.is_none()) return;
  Gil gil;
  if (PyObject* r = PyObject_CallNoArgs(views_->reset.ptr())) {
    Py_DECREF(r);
    return;
  }
  // Nor has Reset: the first step fails with it.
  py::error_already_set e;
  pending_error_ = "Python controller '" + name_ + "': reset() raised:\n" + FormatPythonError(e);
}

}  // namespace mambosim
