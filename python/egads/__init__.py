"""egads: end-to-end driving agents in SUMO traffic, from Python.

    import egads
    env = egads.DrivingEnv(net="networks/town03/town03.net.xml", routes="routes/town03.rou.xml",
                           obs="birdeye", image_size=64, reward="f2", seed=1)
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    policy = egads.load_policy("runs/nfrl_sc")      # a trained run: policy.act(obs)
    env.close()

The environment follows the Gymnasium API (a gymnasium.Env when gymnasium
is importable, the same methods and spaces otherwise). libsumo runs one
simulation per process: close() an environment before making the next.
"""

import numpy as np

from ._egads import ConfigError, IoError, NativeEnv, Policy, RandomPolicy, SimError

try:
    import gymnasium as _gym
    from gymnasium import spaces as _spaces

    _EnvBase = _gym.Env
except ImportError:  # the same API, duck-typed
    _gym = None
    _spaces = None
    _EnvBase = object

__all__ = ["DrivingEnv", "Box", "load_policy", "RandomPolicy", "ConfigError", "IoError", "SimError"]


class Box:
    """A box space (gymnasium.spaces.Box's fields and methods) for when gymnasium is absent."""

    def __init__(self, low, high, shape, dtype, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        if np.issubdtype(self.dtype, np.integer):
            return self._rng.integers(self.low, self.high, endpoint=True, dtype=self.dtype)
        return self._rng.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.flat[0]}, {self.high.flat[0]}, {self.shape}, {self.dtype})"


def _box(low, high, shape, dtype):
    if _spaces is not None:
        return _spaces.Box(low=low, high=high, shape=shape, dtype=dtype)
    return Box(low, high, shape, dtype)


class DrivingEnv(_EnvBase):
    """SUMO driving with the ego under the agent's (accel, steer) in [-1, 1]^2.

    Observations are (image_size, image_size, channels) uint8 arrays of the
    chosen type (birdeye, lidar, lidar_noground, semantic, fusion:a+b).
    info carries the step's reward terms, front and lateral TTC, lateral
    offset, route progress, speed, the termination reason, and at the end of
    an episode its metrics (info["episode"]). terminated: collision, out of
    lane, destination, standstill; truncated: the step limit.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, net, routes="", obs="birdeye", image_size=64, reward="f2", seed=1, vehicles=100,
                 mode="random", max_steps=500, render_mode="rgb_array"):
        self._env = NativeEnv(net=str(net), routes=str(routes or ""), obs=obs, image_size=int(image_size),
                              reward=reward, seed=int(seed), vehicles=int(vehicles), mode=mode,
                              max_steps=int(max_steps))
        self.render_mode = render_mode
        s, c = self._env.image_size, self._env.channels
        self.observation_space = _box(0, 255, (s, s, c), np.uint8)
        self.action_space = _box(-1.0, 1.0, (2,), np.float32)

    def reset(self, seed=None, options=None):
        """A new episode: (obs, info). seed=None continues the env's own seeded sequence."""
        if _gym is not None:
            super().reset(seed=seed)
        return self._env.reset(None if seed is None else int(seed))

    def step(self, action):
        """(obs, reward, terminated, truncated, info) for action (accel, steer) in [-1, 1]."""
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (2,):
            raise ValueError(f"action: expected 2 numbers (accel, steer), got shape {np.asarray(action).shape}")
        return self._env.step(float(a[0]), float(a[1]))

    def follower_action(self):
        """The route follower's (accel, steer) for the current state (pure pursuit at 7 m/s): a baseline driver."""
        return self._env.follower_action()

    def render(self):
        """The last observation as an RGB array."""
        return self._env.render()

    def close(self):
        self._env.close()


def load_policy(run_dir):
    """The trained policy of an egads run directory: act(obs) -> (accel, steer), reset() per episode."""
    return Policy(str(run_dir))
