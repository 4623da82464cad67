"""hns from Python: the hide-and-seek arena as a PettingZoo-style parallel
environment, a vectorised environment stepped on C++ threads, hns datasets and
trained policies.

    import hns
    env = hns.ParallelEnv(setting="3v3", seed=0)
    observations, infos = env.reset()
    while env.agents:
        actions = {agent: None for agent in env.agents}   # None: the seeker's heuristic
        observations, rewards, terminations, truncations, infos = env.step(actions)

Observations are the policies' input: uint8 [frames * 4, size, size] frame stacks
(20 channels by default). An action is a waypoint (x, y) in metres, or None.
"""
import os
import warnings
from collections.abc import Mapping

import numpy as np

from . import _core
from ._core import ConfigError, DatasetError, RenderError

__version__ = _core.__version__
__all__ = ["Box", "Config", "ParallelEnv", "parallel_env", "env", "stack_from_robomimic", "waypoints_from_robomimic", "VecEnv", "Dataset", "Episode", "Policy", "bench_env",
           "ConfigError", "DatasetError", "RenderError"]


class Box:
    """A box in R^n, shaped like gymnasium.spaces.Box (shape, dtype, low, high,
    sample, contains, seed); gymnasium's own is used when it is installed."""

    def __init__(self, low, high, shape, dtype):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        if np.issubdtype(self.dtype, np.integer):
            return self._rng.integers(self.low, self.high, endpoint=True, dtype=self.dtype)
        return self._rng.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def _box(low, high, shape, dtype):
    try:
        import gymnasium
        return gymnasium.spaces.Box(low=low, high=high, shape=shape, dtype=dtype)
    except ImportError:
        return Box(low, high, shape, dtype)


def _override_list(overrides):
    """{"observation.size": 64} or ["observation.size=64"] -> ["observation.size=64"]."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        def text(v):
            return ("true" if v else "false") if isinstance(v, bool) else str(v)
        return [f"{k}={text(v)}" for k, v in overrides.items()]
    return [str(o) for o in overrides]


def _file_list(config):
    if config is None:
        return []
    if isinstance(config, (str, os.PathLike)):
        return [os.fspath(config)]
    return [os.fspath(c) for c in config]


def Config(config=None, overrides=None, base_yaml=None):
    """The resolved config of `hns --config F... key=value...`: defaults, the YAML
    files in order, then the overrides (a dict or key=value strings)."""
    if isinstance(config, _core.Config):
        if overrides:
            return _core.Config([], _override_list(overrides), config.yaml)
        return config
    return _core.Config(_file_list(config), _override_list(overrides), base_yaml)


def _agent_names(seekers):
    return [f"seeker_{i}" for i in range(seekers)]


class ParallelEnv:
    """The arena with the PettingZoo Parallel API: agents are the seekers, the
    hiders run their heuristic. Episode k after reset(seed=s) is episode k of
    `hns collect --setting S --seed s` (identical with all actions None).

    step() takes one action for every live agent: a waypoint (x, y) in metres
    inside the action space (the arena; outside it is an error, not clipped),
    or None for the seeker's own heuristic. An unknown or missing agent name is
    an error. Rewards: every seeker gets the team's captures of the step (+1
    each). Terminated: every hider caught; truncated: the time limit or
    max_cycles decision steps. Infos: pose (x, y, yaw), hiders_left, time,
    decision_step, episode_seed. render_mode: None, "rgb_array" (the god view
    as an array) or "human" (the god view in a window; needs a display)."""

    metadata = {"render_modes": ["human", "rgb_array"], "name": "hns_hide_and_seek_v0", "is_parallelizable": True,
                "render_fps": 5}

    def __init__(self, config=None, setting="3v3", seed=0, overrides=None, render_mode="rgb_array",
                 render_size=312, max_cycles=None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not one of {self.metadata['render_modes']} or None")
        if render_mode == "human" and not os.environ.get("DISPLAY"):
            raise RuntimeError("render_mode='human' opens a window: DISPLAY is not set (use 'rgb_array')")
        if max_cycles is not None and int(max_cycles) < 1:
            raise ValueError(f"max_cycles must be at least 1, not {max_cycles}")
        self.config = Config(config, overrides)
        self.setting = setting
        self.render_mode = render_mode
        self.render_size = int(render_size)
        self.max_cycles = None if max_cycles is None else int(max_cycles)
        self._env = _core.Env(self.config, setting, int(seed))
        self.possible_agents = _agent_names(self._env.seekers)
        self.agents = []
        half = self.config.arena_half_size
        c, n = self.config.channels, self.config.observation_size
        self._observation_space = _box(0, 255, (c, n, n), np.uint8)
        self._action_space = _box(-half, half, (2,), np.float32)
        # The state: every agent's (x, y, yaw), seekers first; yaw in [-pi, pi].
        agents = self._env.seekers + len(self._env.hider_poses())
        self.state_space = _box(np.tile(np.float32([-half, -half, -np.pi]), (agents, 1)),
                                np.tile(np.float32([half, half, np.pi]), (agents, 1)), (agents, 3), np.float32)
        self._cycles = 0
        self._started = False
        self._window = None

    @property
    def unwrapped(self):
        return self

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def observation_space(self, agent):
        self._check_agent(agent)
        return self._observation_space

    def action_space(self, agent):
        self._check_agent(agent)
        return self._action_space

    def reset(self, seed=None, options=None):
        # The first reset plays episode 0 of the constructor's seed; later ones go on.
        if seed is not None:
            self._env.reset(int(seed))
        elif self._started:
            self._env.reset()
        self._started = True
        self._cycles = 0
        self.agents = list(self.possible_agents)
        return self._observations(), self._infos()

    def step(self, actions):
        if not self.agents:
            raise RuntimeError("step() after the episode ended: call reset()")
        waypoints = self._waypoints(actions)
        r = self._env.step(waypoints)
        self._cycles += 1
        observations, infos = self._observations(), self._infos()
        rewards = {a: float(r["captures"]) for a in self.agents}
        truncated = bool(r["truncated"]) or (self.max_cycles is not None and self._cycles >= self.max_cycles
                                             and not r["terminated"])
        terminations = {a: bool(r["terminated"]) for a in self.agents}
        truncations = {a: truncated for a in self.agents}
        if r["terminated"] or truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def render(self):
        """The god view of the current step, RGB uint8 [render_size, render_size, 3]:
        returned in "rgb_array" mode, shown in a window in "human" mode."""
        if self.render_mode is None:
            warnings.warn("render() without a render_mode: pass render_mode='rgb_array' or 'human'")
            return None
        frame = self._env.render(self.render_size)
        if self.render_mode == "rgb_array":
            return frame
        self._window = f"hns {self.setting}"
        _core.show_image(self._window, frame)
        return None

    def state(self):
        """Seekers' and hiders' poses, float32 [S + H, 3] (x, y, yaw), inside state_space."""
        return np.concatenate([self._env.seeker_poses(), self._env.hider_poses()])

    def close(self):
        if self._window is not None:
            _core.close_window(self._window)
            self._window = None

    def _check_agent(self, agent):
        if agent not in self.possible_agents:
            raise KeyError(f"no agent {agent!r}: the agents are {self.possible_agents}")

    def _waypoints(self, actions):
        """One waypoint or None per seeker, in possible_agents order, checked."""
        if not isinstance(actions, Mapping):
            raise TypeError(f"step() takes a dict of actions keyed by agent, not {type(actions).__name__}")
        unknown = [a for a in actions if a not in self.possible_agents]
        if unknown:
            raise KeyError(f"step(): no agent {unknown[0]!r}: the agents are {self.possible_agents}")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise KeyError(f"step(): no action for {missing[0]!r} (give None to let its heuristic act)")
        waypoints = []
        for agent in self.possible_agents:
            a = actions.get(agent)
            if a is not None:
                a = np.asarray(a, dtype=np.float64).reshape(-1)
                if a.shape != (2,) or not np.all(np.isfinite(a)):
                    raise ValueError(f"{agent}: an action is a finite waypoint (x, y) in metres or None, got {a}")
                low, high = self._action_space.low, self._action_space.high
                if np.any(a < low) or np.any(a > high):
                    raise ValueError(f"{agent}: waypoint {a.tolist()} is outside the action space "
                                     f"[{low[0]:g}, {high[0]:g}]^2 (the arena)")
                a = (float(a[0]), float(a[1]))
            waypoints.append(a)
        return waypoints

    def _observations(self):
        stacks = self._env.observe()
        return {a: stacks[i] for i, a in enumerate(self.possible_agents)}

    def _infos(self):
        poses = self._env.seeker_poses()
        common = {"hiders_left": self._env.hiders_left, "time": self._env.time,
                  "decision_step": self._env.decision_step, "episode_seed": self._env.episode_seed}
        return {a: dict(common, pose=poses[i]) for i, a in enumerate(self.possible_agents)}


def parallel_env(**kwargs):
    """PettingZoo's module convention: hns.parallel_env(...) is ParallelEnv(...)."""
    return ParallelEnv(**kwargs)


def env(**kwargs):
    """PettingZoo's module convention: the AEC form of ParallelEnv(...), through
    pettingzoo's own parallel_to_aec (pettingzoo must be importable)."""
    try:
        from pettingzoo.utils.conversions import parallel_to_aec
    except ImportError as e:
        raise ImportError("hns.env() wraps hns.parallel_env() with pettingzoo's parallel_to_aec: "
                          "pettingzoo is not importable (hns.parallel_env() needs no pettingzoo)") from e
    return parallel_to_aec(ParallelEnv(**kwargs))


class VecEnv:
    """n arenas of one setting stepped together in C++ threads (GIL released).

    reset(seed) -> observations uint8 [n, S, C, H, W].
    step(actions float32 [n, S, 2], NaN rows or None: heuristic) ->
      (observations, rewards [n, S], terminations [n], truncations [n], infos);
    a finished arena restarts at once: its last observation is in
    infos["final_observation"][i] where infos["_final_observation"][i].

    The observation arrays are VecEnv's own buffers, rewritten by the next
    reset or step (no copy per step); copy=True hands out copies instead."""

    def __init__(self, n, config=None, setting="3v3", seed=0, overrides=None, threads=0, copy=False):
        self.copy = copy
        self.config = Config(config, overrides)
        self._vec = _core.VecEnv(self.config, setting, int(n), int(seed), int(threads))
        self.num_envs = int(n)
        self.num_agents = self._vec.seekers
        half = self.config.arena_half_size
        c, size = self.config.channels, self.config.observation_size
        self.single_observation_space = _box(0, 255, (self.num_agents, c, size, size), np.uint8)
        self.single_action_space = _box(-half, half, (self.num_agents, 2), np.float32)

    def reset(self, seed=None, options=None):
        obs = self._vec.reset(None if seed is None else int(seed))
        return (obs.copy() if self.copy else obs), {}

    def step(self, actions=None):
        if actions is not None:
            actions = np.ascontiguousarray(actions, dtype=np.float32)
        obs, captures, terminated, truncated, final = self._vec.step(actions)
        rewards = np.repeat(captures.astype(np.float32)[:, None], self.num_agents, axis=1)
        done = terminated | truncated
        if self.copy:
            obs, final = obs.copy(), final.copy()
        return obs, rewards, terminated, truncated, {"final_observation": final, "_final_observation": done}

    def seeker_poses(self, i):
        return self._vec.seeker_poses(int(i))

    def close(self):
        pass


class Episode:
    """One recorded episode of a Dataset: attrs, the stored arrays, and the frame
    stacks the policies see, rendered on demand."""

    def __init__(self, dataset, name):
        self._dataset = dataset
        self.name = name
        self._arrays = None

    @property
    def attrs(self):
        return self._dataset._reader.attrs(self.name)

    @property
    def arrays(self):
        """seekers_pose [T+1,S,3], hiders_pose [T+1,H,3], hiders_alive [T+1,H],
        controller [T,S], waypoint [T,S,2], obstacles [K,4]."""
        if self._arrays is None:
            self._arrays = self._dataset._reader.arrays(self.name)
        return self._arrays

    def stacks(self, overrides=None):
        """uint8 [T+1, S, C, H, W]: every seeker's stack at every decision step,
        drawn with the dataset's config (plus overrides, e.g. observation.size)."""
        return self._dataset._reader.stacks(self.name, self._dataset.config_with(overrides))

    def __repr__(self):
        return f"Episode({self.name!r})"


class Dataset:
    """An hns dataset (.h5): dataset.episodes (names), len(dataset), dataset[i]
    or dataset["3v3_0000"] -> Episode, dataset.config (its stored config)."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self._reader = _core.DatasetReader(self.path)
        self.config = _core.Config([], [], self._reader.config_yaml)

    @property
    def episodes(self):
        return list(self._reader.episodes)

    @property
    def attrs(self):
        return {"format": "hns-dataset", "config": self._reader.config_yaml}

    def config_with(self, overrides=None):
        return Config(self.config, overrides)

    def __len__(self):
        return len(self._reader.episodes)

    def __getitem__(self, key):
        names = self._reader.episodes
        if isinstance(key, str):
            if key not in names:
                raise KeyError(f"{self.path}: no episode {key!r}")
            return Episode(self, key)
        if not -len(names) <= key < len(names):
            raise IndexError(f"{self.path}: episode {key} out of range ({len(names)} episodes)")
        return Episode(self, names[key])

    def __iter__(self):
        return (Episode(self, n) for n in self._reader.episodes)


class Policy:
    """A trained policy: a run folder (its policy.pt and config.yaml) or a
    checkpoint. predict(stacks uint8 [n, C, H, W], positions [n, 2]) -> the
    waypoints [n, 2] in metres that hns eval would give those seekers."""

    def __init__(self, run, config=None, overrides=None):
        if not _core.has_torch:
            raise RuntimeError("this hns was built without LibTorch (HNS_WITH_TORCH=OFF)")
        run = os.fspath(run)
        folder = run if os.path.isdir(run) else os.path.dirname(run)
        stored = os.path.join(folder, "config.yaml")
        base = open(stored).read() if config is None and os.path.isfile(stored) else None
        self.config = _core.Config(_file_list(config), _override_list(overrides), base)
        self._policy = _core.LearnedPolicy(run, self.config)
        self.method = self._policy.method
        self.path = run

    def predict(self, stacks, positions):
        stacks = np.ascontiguousarray(stacks, dtype=np.uint8)
        positions = np.ascontiguousarray(positions, dtype=np.float32)
        if stacks.ndim == 3:
            return self._policy.predict(stacks[None], positions.reshape(1, 2))[0]
        return self._policy.predict(stacks, positions)

    def act(self, observations, infos):
        """ParallelEnv observations and infos -> an action for every seeker."""
        agents = list(observations)
        stacks = np.stack([observations[a] for a in agents])
        positions = np.stack([infos[a]["pose"][:2] for a in agents])
        targets = self.predict(stacks, positions)
        return {a: targets[i] for i, a in enumerate(agents)}


def stack_from_robomimic(obs):
    """The policy's input from an `hns export --format robomimic` observation
    group (obs or next_obs of a demo, or a dict of its arrays): frame_<f> [T, N, N, 3]
    and frame_<f>_self [T, N, N, 1] back to uint8 [T, frames*4, N, N]."""
    keys = sorted((k for k in obs if k.startswith("frame_") and not k.endswith("_self")),
                  key=lambda k: int(k.split("_")[1]))
    if not keys:
        raise KeyError("no frame_<f> keys: not an hns robomimic export's obs group")
    parts = []
    for key in keys:
        parts.append(np.moveaxis(np.asarray(obs[key]), -1, 1))
        parts.append(np.moveaxis(np.asarray(obs[key + "_self"]), -1, 1))
    return np.ascontiguousarray(np.concatenate(parts, axis=1))


def waypoints_from_robomimic(actions, positions, export):
    """Actions in an export's units (e.g. a robomimic policy's outputs, [n, 2])
    -> waypoints in metres for ParallelEnv.step: times the export's
    action_scale, plus the seekers' positions [n, 2] for relative targets.
    `export` is the export's path or its data.attrs["env_args"] (JSON)."""
    import json
    if isinstance(export, (str, os.PathLike)) and os.path.exists(export):
        import h5py
        with h5py.File(export, "r") as f:
            export = f["data"].attrs["env_args"]
    kwargs = json.loads(export)["env_kwargs"]
    if kwargs["targets"] == "direction":
        raise ValueError("direction targets are headings, not waypoints: act along them (train.direction_step)")
    waypoints = np.asarray(actions, dtype=np.float64) * float(kwargs["action_scale"])
    if kwargs["targets"] == "relative":
        waypoints = waypoints + np.asarray(positions, dtype=np.float64)
    return waypoints


def bench_env(n, steps=50, config=None, setting="3v3", overrides=None, threads=0):
    """The C++ loop alone (no Python between steps), for comparison with VecEnv."""
    return _core.bench_env(Config(config, overrides), setting, int(n), int(steps), int(threads))
