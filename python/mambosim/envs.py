"""A Gymnasium-style environment over mambosim.Simulator (docs/stepping.md). It follows
Gymnasium's conventions — reset(seed=None, options=None) -> (obs, info), step(action) -> (obs,
reward, terminated, truncated, info), observation_space, action_space — and works without
Gymnasium installed (Debian does not package it): the spaces are then this module's Box, with the
same low, high, shape, dtype, sample() and contains(). With Gymnasium installed they are
gymnasium.spaces.Box and the class derives from gymnasium.Env.

    env = mambosim.envs.MamboEnv("scenarios/hover.yaml", level="attitude")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
"""

import math

import numpy as np

import mambosim

try:  # optional: the class needs nothing of it
    import gymnasium as _gym
except ImportError:  # pragma: no cover - Debian's default
    _gym = None


class Box:
    """A box in R^n (Gymnasium's Box's fields and methods that an agent uses)."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
        self.shape, self.dtype = shape, np.dtype(dtype)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        """Uniform in a bounded box; normal (clipped to the bounds) where a bound is infinite."""
        lo, hi = self.low, self.high
        bounded = np.isfinite(lo) & np.isfinite(hi)
        out = np.where(bounded, self._rng.uniform(np.where(bounded, lo, 0), np.where(bounded, hi, 1)),
                       self._rng.normal(size=self.shape))
        return np.clip(out, lo, hi).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def _box(low, high, shape):
    if _gym is not None:
        return _gym.spaces.Box(low=low, high=high, shape=shape, dtype=np.float64)
    return Box(low, high, shape)


# What each level's 4 numbers may be (SI; NED; the thrust along -z_B).
_INF = math.inf
_ACTION_BOUNDS = {
    "motors": ([0, 0, 0, 0], [_INF] * 4),
    "rotor_speeds": ([0, 0, 0, 0], [_INF] * 4),
    "wrench": ([0, -_INF, -_INF, -_INF], [_INF] * 4),
    "thrust_rates": ([0, -_INF, -_INF, -_INF], [_INF] * 4),
    "attitude": ([0, -math.pi / 2, -math.pi / 2, -math.pi], [_INF, math.pi / 2, math.pi / 2, math.pi]),
    "velocity": ([-_INF] * 4, [_INF] * 4),
    "position": ([-_INF] * 4, [_INF] * 4),
}

_Base = _gym.Env if _gym is not None else object


class MamboEnv(_Base):
    """The Mambo flying a scenario's reference, one control period per step. Observation: the
    estimate (p, v, q wxyz, w: 13) and the reference (p, v, a, yaw: 10), float64. Action: the
    level's 4 numbers. Reward: -|p - p_ref| (m) of the true position after the step. terminated:
    the run ended early (crashed, diverged, failed); truncated: the scenario's duration was flown.
    info: t, the true state, status and message."""

    metadata = {"render_modes": []}

    def __init__(self, scenario, level="wrench", controller=None, overrides=None):
        if level not in mambosim.COMMAND_LEVELS:
            raise ValueError(f"level: expected one of {', '.join(mambosim.COMMAND_LEVELS)}, got {level!r}")
        self._sim = mambosim.Simulator(scenario, level=level, controller=controller, overrides=overrides)
        self.level = level
        self.observation_space = _box(-_INF, _INF, (mambosim.OBSERVATION_SIZE,))
        low, high = _ACTION_BOUNDS[level]
        self.action_space = _box(np.array(low, dtype=np.float64), np.array(high, dtype=np.float64), (4,))
        self._obs = None

    @staticmethod
    def _vector(o):
        return np.concatenate([o["estimate"], o["reference"]])

    @staticmethod
    def _info(o):
        return {"t": o["t"], "state": o["state"], "status": o["status"], "message": o["message"]}

    def reset(self, seed=None, options=None):
        o = self._sim.reset(seed)
        self._obs = o
        return self._vector(o), self._info(o)

    def step(self, action):
        o = self._sim.step(np.asarray(action, dtype=np.float64))
        self._obs = o
        reward = -float(np.linalg.norm(o["state"][:3] - o["reference"][:3]))
        ended = o["done"]
        truncated = ended and mambosim.ran_to_end(o["status"])
        terminated = ended and not truncated
        return self._vector(o), reward, terminated, truncated, self._info(o)

    def close(self):
        pass
