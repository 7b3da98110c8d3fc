"""Controllers written in Python, flown by the C++ loop (docs/plugins.md, "Python controllers").

A controller is an object with step(t, estimate, reference) returning 4 numbers (by default the
wrench: thrust N along -z_B, torque x, y, z N m), and optionally reset(), allocated(allocation),
a `name` and a `command_level` (one of mambosim.COMMAND_LEVELS). mambosim makes one per run from
a factory called as factory(model, control_period, **params) (a class is one), and selects it in
a scenario as `controller: {type: NAME, params: {...}}` once the factory is registered under NAME
in this process (register_controller; run and sweep do it for you).
"""
import inspect
import re

from . import _mambosim


class Estimate:
    """The state the controller flies on: p_I (m), v_I (m/s), q_IB (w, x, y, z), w_B (rad/s), as
    read-only NumPy views that mambosim refills before each call (copy what you keep)."""
    __slots__ = ("p_I", "v_I", "q_IB", "w_B")


class Reference:
    """The reference's flat outputs at t: p_I, v_I, a_I, j_I, s_I (read-only NumPy views, refilled
    before each call) and yaw (rad), yaw_rate (rad/s), yaw_accel (rad/s^2)."""
    __slots__ = ("p_I", "v_I", "a_I", "j_I", "s_I", "yaw", "yaw_rate", "yaw_accel")


class Allocation:
    """What the allocator made of the last command: motor_cmd (a read-only view of 4) and
    saturated (bool), for an anti-windup."""
    __slots__ = ("motor_cmd", "saturated")


class Sensors:
    """The raw sensor readings at t, for a controller with inputs = "sensors" (a whole flight code):
    the readings the onboard estimator received at this control instant (docs/plugins.md, "Sensor
    input"). gyro_B (rad/s), accel_B (m/s^2, specific force: (0, 0, -g) level at rest), flow_B
    (rad/s, line-of-sight rate), mocap_p_I (m), mocap_q_IB (w, x, y, z) are read-only NumPy views;
    sonar_range (m, along z_B), baro_altitude (m, up) and the flags gyro_valid, gyro_fresh,
    accel_valid, ..., mocap_fresh are read-only 0-d views (float(x), bool(x) keep a value). All are
    refilled in place before each call: copy what you keep."""
    __slots__ = ("gyro_B", "accel_B", "sonar_range", "flow_B", "baro_altitude", "mocap_p_I", "mocap_q_IB",
                 "gyro_valid", "gyro_fresh", "accel_valid", "accel_fresh", "sonar_valid", "sonar_fresh",
                 "flow_valid", "flow_fresh", "baro_valid", "baro_fresh", "mocap_valid", "mocap_fresh")


class SensorSuite:
    """What a flight code is told of its sensors (model.sensors): gyro_rate, accel_rate, sonar_rate,
    flow_rate, baro_rate, mocap_rate (Hz; 0 = not fitted), sonar_position_B and flow_position_B (m,
    in B), ground_z (m, NED: the floor the flight software measures altitude from)."""

    def __init__(self, **fields):
        self.__dict__.update(fields)

    def __repr__(self):
        return f"SensorSuite(gyro_rate={self.gyro_rate}, sonar_rate={self.sonar_rate}, flow_rate={self.flow_rate})"


class VehicleModel:
    """The vehicle the controller believes it flies (the scenario's controller.model): mass (kg),
    inertia (3x3, kg m^2), gravity (m/s^2), rotor_position_B (4x3, m), spin, thrust_coefficient,
    torque_coefficient, command_to_speed_sq, command_min, command_max, motor_time_constant, and
    sensors: the SensorSuite when the scenario flies onboard sensors, else None."""

    def __init__(self, **fields):
        self.sensors = None
        self.__dict__.update(fields)

    def __repr__(self):
        return f"VehicleModel(mass={self.mass}, gravity={self.gravity})"


_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_registry = {}    # name -> factory(model, control_period, **params)
_declared = {}    # name -> ((param, default), ...) as registered with the C++ registry


def _parameters(factory):
    """The factory's numeric parameters after (model, control_period): (name, default) pairs.
    A factory that cannot be called as factory(model, control_period) is refused here, before
    anything flies, rather than with the TypeError of its first run."""
    try:
        sig = inspect.signature(factory)  # a class: its constructor's, without self
    except (TypeError, ValueError):
        return ()
    params = list(sig.parameters.values())
    positional = [p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    if len(positional) < 2 and not any(p.kind == p.VAR_POSITIONAL for p in params):
        what = getattr(factory, "__name__", repr(factory))
        raise TypeError(f"controller factory {what}{sig}: mambosim calls it once per run as "
                        f"{what}(model, control_period, **params); give it those two parameters, "
                        f"or pass an instance (controller={what}()) to fly one object in every run")
    out = []
    for p in params[2:]:
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        if p.default is p.empty or isinstance(p.default, bool) or not isinstance(p.default, (int, float)):
            raise ValueError(f"controller parameter {p.name!r} of {factory!r}: give it a numeric default "
                             "(parameters after (model, control_period) are the YAML params: numbers)")
        out.append((p.name, float(p.default)))
    return tuple(out)


def register_controller(factory, name=None):
    """Make `factory` a controller type of this process: `controller: {type: NAME, params: {...}}`
    in a scenario, an override, a sweep, a baseline or a tune file flown from Python. Its numeric
    keyword parameters after (model, control_period) are the section's `params:` (an unknown key
    is an error naming file, line and key). NAME: `name`, else the factory's `name` attribute,
    else its __name__. Registering a name again replaces its factory (it must declare the same
    parameters). Returns NAME."""
    if not callable(factory):
        raise TypeError(f"controller factory {factory!r}: expected a class or a callable "
                        "factory(model, control_period, **params)")
    name = name or getattr(factory, "name", None) or getattr(factory, "__name__", None)
    if not isinstance(name, str) or not _NAME.match(name):
        raise ValueError(f"controller name {name!r}: expected letters, digits and _")
    params = _parameters(factory)
    if name in _declared:
        if tuple(k for k, _ in _declared[name]) != tuple(k for k, _ in params):
            raise ValueError(f"controller '{name}' is registered already with parameters "
                             f"{[k for k, _ in _declared[name]]}; register this one under another name")
    else:
        if name in _mambosim.registered_controller_types():
            raise ValueError(f"controller type '{name}' is mambosim's own (or a library's): name yours otherwise")
        _mambosim.register_python_controller(name, list(params))
        _declared[name] = params
    _registry[name] = factory
    return name


def _make(name, model, control_period, params):
    """One run's controller (called by the C++ side, the GIL held)."""
    factory = _registry[name]
    controller = factory(model, control_period, **params)
    if not callable(getattr(controller, "step", None)):
        raise TypeError(f"the factory of '{name}' made {controller!r}, which has no step(t, estimate, reference)")
    return controller


def _yaml_number(v):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise TypeError(f"controller parameter value {v!r}: expected a number")
    return repr(float(v))


def is_python_controller(controller):
    """A Python controller (a factory, class or instance), not a controller NAME or file."""
    return controller is not None and not isinstance(controller, (str, bytes)) and not hasattr(controller, "__fspath__")


def resolve(controller, params=None):
    """(NAME, section) for controller=: a factory (registered under its name) or an instance
    (every run flies that one object, reset() first). `section` is the controller section as a
    YAML flow mapping, for the override `controller=SECTION`."""
    params = dict(params or {})
    if callable(getattr(controller, "step", None)) and not isinstance(controller, type):
        instance = controller
        if params:
            raise ValueError("controller_params need a factory (a class), not an instance")
        name = getattr(instance, "name", None) or type(instance).__name__

        def same_instance(model, control_period):
            return instance
        name = register_controller(same_instance, name)
    else:
        name = register_controller(controller)
    body = ", ".join(f"{k}: {_yaml_number(v)}" for k, v in params.items())
    return name, f"{{type: {name}, name: {name}, params: {{{body}}}}}"
