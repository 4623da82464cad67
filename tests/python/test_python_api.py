"""The Python package against the CLI: API shapes, determinism, a random agent,
VecEnv, datasets, the robomimic export and a policy from a smoke run.

Run by ctest (python_api) with HNS_BIN (the hns executable) and PYTHONPATH set.
"""
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

import hns

HNS = os.environ.get("HNS_BIN", "hns")
# Small and short: 32 x 32 maps, 20 s episodes.
SMALL = {"observation.size": 32, "sim.time.episode_seconds": 20}
SMALL_ARGS = [f"{k}={v}" for k, v in SMALL.items()]


def run_hns(*args, stderr=False):
    result = subprocess.run([HNS, *args], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return (result.stdout, result.stderr) if stderr else result.stdout


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    return tmp_path_factory.mktemp("hns_python")


@pytest.fixture(scope="module")
def collected(scratch):
    """`hns collect` of two 2v1 episodes with seed 7."""
    path = scratch / "d.h5"
    run_hns("collect", "--setting", "2v1", "--episodes", "2", "--seed", "7", "--out", str(path), *SMALL_ARGS)
    return path


@pytest.fixture(scope="module")
def smoke_run(scratch, collected):
    """A one-epoch IL policy trained on the collected episodes."""
    run = scratch / "run"
    _, err = run_hns("train", "--method", "il", "--data", str(collected), "--out", str(run), "train.epochs=2",
                     "train.batch=16", "train.val_fraction=0.5", "observation.size=32", stderr=True)
    # Off a terminal, train is quiet but for one line per epoch on stderr.
    lines = err.splitlines()
    assert len(lines) == 2 and lines[0].startswith("stage il epoch 0 train ") and "epochs left" in lines[1], err
    return run


def play_heuristic(env, seed=None):
    observations, infos = env.reset(seed=seed)
    frames = [np.stack([observations[a] for a in env.possible_agents])]
    while env.agents:
        observations, *_ = env.step({a: None for a in env.agents})
        frames.append(np.stack([observations[a] for a in env.possible_agents]))
    return np.stack(frames)


def infos_seed(env):
    return env._infos()["seeker_0"]["episode_seed"]


def test_parallel_env_has_the_pettingzoo_shape():
    env = hns.ParallelEnv(setting="3v2", seed=1, overrides=SMALL)
    assert env.possible_agents == ["seeker_0", "seeker_1", "seeker_2"]
    assert env.agents == []
    observations, infos = env.reset()
    assert env.agents == env.possible_agents and env.num_agents == 3 and env.max_num_agents == 3
    space = env.observation_space("seeker_0")
    assert space.shape == (20, 32, 32) and space.dtype == np.uint8
    assert env.action_space("seeker_1").shape == (2,) and env.action_space("seeker_1").high[0] == 25.0
    assert set(observations) == set(env.agents) and observations["seeker_2"].shape == space.shape
    assert observations["seeker_0"].dtype == np.uint8 and space.contains(observations["seeker_0"])
    assert infos["seeker_0"]["hiders_left"] == 2 and infos["seeker_0"]["pose"].shape == (3,)
    step = env.step({"seeker_0": (0.0, 0.0), "seeker_1": None, "seeker_2": None})
    assert len(step) == 5
    for part in step:
        assert set(part) == set(env.possible_agents)
    assert env.render().shape == (312, 312, 3)
    assert env.state().shape == (5, 3)
    with pytest.raises(ValueError):
        env.step({"seeker_0": (float("nan"), 0.0), "seeker_1": None, "seeker_2": None})
    env.close()


def test_parallel_env_refuses_what_pettingzoo_would_not_accept():
    env = hns.ParallelEnv(setting="2v1", seed=1, overrides=SMALL)
    env.reset()
    # A typo in an agent name, a missing agent and a waypoint outside the arena raise.
    with pytest.raises(KeyError, match="no agent 'seeker0'"):
        env.step({"seeker0": None, "seeker_0": None, "seeker_1": None})
    with pytest.raises(KeyError, match="no action for 'seeker_0'"):
        env.step({})
    with pytest.raises(ValueError, match="outside the action space"):
        env.step({"seeker_0": [1e3, 1e3], "seeker_1": None})
    with pytest.raises(TypeError):
        env.step(None)
    with pytest.raises(KeyError):
        env.action_space("hider_0")
    # A waypoint on the edge of the space is inside it.
    assert env.action_space("seeker_0").contains(np.float32([25.0, -25.0]))
    env.step({"seeker_0": np.float32([25.0, -25.0]), "seeker_1": None})
    # Render modes are those of metadata; "human" needs a display.
    assert env.metadata["render_modes"] == ["human", "rgb_array"]
    with pytest.raises(ValueError, match="render_mode 'ansi'"):
        hns.ParallelEnv(setting="2v1", render_mode="ansi", overrides=SMALL)
    quiet = hns.ParallelEnv(setting="2v1", render_mode=None, overrides=SMALL)
    with pytest.warns(UserWarning):
        assert quiet.render() is None


def test_parallel_env_human_mode_needs_a_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match="DISPLAY"):
        hns.ParallelEnv(setting="2v1", render_mode="human", overrides=SMALL)


def test_parallel_env_state_space_and_max_cycles():
    env = hns.parallel_env(setting="3v2", seed=3, overrides=SMALL, max_cycles=4)
    assert env.unwrapped is env
    env.reset(seed=3)
    assert env.state_space.shape == (5, 3) and env.state_space.contains(env.state())
    rng = np.random.default_rng(0)
    for cycle in range(4):
        assert env.agents, cycle
        _, _, terminations, truncations, _ = env.step({a: rng.uniform(-25, 25, 2) for a in env.agents})
        assert env.state_space.contains(env.state())
    # Truncated at max_cycles decision steps (an episode is 100 here), every agent at once.
    assert all(truncations.values()) and not any(terminations.values()) and env.agents == []
    env.reset()
    assert env.agents == env.possible_agents


@pytest.mark.skipif(__import__("importlib").util.find_spec("pettingzoo") is not None, reason="pettingzoo importable")
def test_aec_env_names_what_it_needs():
    with pytest.raises(ImportError, match="parallel_to_aec"):
        hns.env(setting="2v1")


def test_parallel_env_plays_the_episodes_of_hns_collect(collected):
    data = hns.Dataset(collected)
    assert len(data) == 2
    env = hns.ParallelEnv(setting="2v1", seed=7, overrides=SMALL)
    live = [play_heuristic(env), play_heuristic(env)]
    for k, episode in enumerate(data):
        stored = episode.stacks()
        assert stored.shape == live[k].shape, episode.name
        assert np.array_equal(stored, live[k]), episode.name
    assert data[1].attrs["seed"] == infos_seed(env)
    # reset(seed=7) starts the sequence again: episode 0 once more.
    again = play_heuristic(env, seed=7)
    assert np.array_equal(again, live[0])


def test_a_random_agent_is_deterministic_and_rewarded_per_capture():
    def play(seed):
        env = hns.ParallelEnv(setting="3v3", seed=seed, overrides=SMALL)
        rng = np.random.default_rng(0)
        observations, infos = env.reset()
        total, last = 0.0, infos
        digest = []
        while env.agents:
            actions = {a: rng.uniform(-25, 25, 2) for a in env.agents}
            observations, rewards, terminations, truncations, last = env.step(actions)
            total += rewards["seeker_0"]
            assert len(set(rewards.values())) == 1  # one team reward
            digest.append(int(observations["seeker_1"].sum()))
        caught = 3 - last["seeker_0"]["hiders_left"]
        return total, caught, digest

    total, caught, digest = play(3)
    assert total == caught
    assert play(3)[2] == digest
    assert play(4)[2] != digest


def test_vec_env_steps_like_its_threads_do_not_matter():
    def run(threads):
        vec = hns.VecEnv(4, setting="2v2", seed=5, overrides=SMALL, threads=threads)
        obs, _ = vec.reset()
        assert obs.shape == (4, 2, 20, 32, 32)
        rng = np.random.default_rng(1)
        sums, finals = [], 0
        for step in range(120):
            actions = rng.uniform(-25, 25, (4, 2, 2)).astype(np.float32)
            actions[:, 1] = np.nan  # seeker 1 of every arena: its heuristic
            obs, rewards, term, trunc, infos = vec.step(actions)
            assert rewards.shape == (4, 2)
            finals += int(infos["_final_observation"].sum())
            sums.append(int(obs.sum()))
        return sums, finals

    one, finals = run(1)
    assert run(2) == (one, finals)
    assert finals >= 4  # 20 s episodes = 100 steps: every arena restarted once


def test_dataset_arrays_match_the_file(collected):
    data = hns.Dataset(collected)
    episode = data[0]
    with h5py.File(collected, "r") as f:
        group = f["episodes"][episode.name]
        assert np.array_equal(episode.arrays["seekers_pose"], group["seekers_pose"][()])
        assert np.array_equal(episode.arrays["controller"], group["controller"][()])
        assert episode.attrs["num_steps"] == group.attrs["num_steps"]
    assert episode.stacks({"observation.size": 48}).shape[-1] == 48
    with pytest.raises(IndexError):
        data[2]
    with pytest.raises(hns.DatasetError):
        hns.Dataset(collected.parent / "missing.h5")


def test_policy_from_a_smoke_run_acts(smoke_run):
    policy = hns.Policy(smoke_run)
    assert policy.method == "il"
    env = hns.ParallelEnv(setting="2v1", seed=2, overrides=SMALL)
    observations, infos = env.reset()
    targets = policy.act(observations, infos)
    assert targets["seeker_0"].shape == (2,) and np.all(np.isfinite(targets["seeker_0"]))
    stacks = np.stack([observations[a] for a in env.agents])
    positions = np.stack([infos[a]["pose"][:2] for a in env.agents])
    assert np.array_equal(policy.predict(stacks, positions), policy.predict(stacks, positions))
    # Stacks of another size than it was trained on are refused, not misread.
    with pytest.raises(ValueError, match="takes stacks of 20 x 32 x 32"):
        policy.predict(np.zeros((2, 20, 48, 48), np.uint8), positions)
    steps = 0
    while env.agents:
        observations, _, _, _, infos = env.step(policy.act(observations, infos))
        steps += 1
    assert steps <= 100


def test_robomimic_export_has_robomimics_layout(scratch, collected):
    out = scratch / "robomimic.h5"
    run_hns("export", str(collected), "--out", str(out), "--format", "robomimic", "train.val_fraction=0.5")
    with h5py.File(out, "r") as f:
        demos = sorted(f["data"].keys())
        assert len(demos) == 4  # 2 episodes x 2 seekers
        # robomimic's dataset layout: obs and next_obs with the same keys, image keys
        # uint8 (H, W, 3) (or (H, W, 1)), actions (T, D) in [-1, 1], dones, rewards.
        demo = f["data"][demos[0]]
        T = demo.attrs["num_samples"]
        assert set(demo.keys()) == {"obs", "next_obs", "actions", "rewards", "dones", "human", "step"}
        frames = [f"frame_{k}" for k in range(5)]
        assert set(demo["obs"].keys()) == set(frames) | {k + "_self" for k in frames} | {"pose"}
        assert set(demo["next_obs"].keys()) == set(demo["obs"].keys())
        assert demo["obs/pose"].shape == (T, 3) and demo["human"].shape == (T,) and demo["step"].shape == (T,)
        for key in frames:
            for group in ("obs", "next_obs"):
                assert demo[group][key].dtype == np.uint8 and demo[group][key].shape == (T, 32, 32, 3)
                assert demo[group][key + "_self"].shape == (T, 32, 32, 1)
        assert demo["actions"].shape == (T, 2) and demo["actions"].dtype == np.float32
        assert demo["dones"][-1] == 1 and demo["dones"][:-1].sum() == 0
        assert f["data"].attrs["total"] == sum(f["data"][d].attrs["num_samples"] for d in demos)
        actions = np.concatenate([f["data"][d]["actions"][()] for d in demos])
        assert actions.min() >= -1.0 and actions.max() <= 1.0 and np.abs(actions).max() > 0.1
        env_args = __import__("json").loads(f["data"].attrs["env_args"])
        assert set(env_args) >= {"env_name", "type", "env_kwargs"} and env_args["env_kwargs"]["action_scale"] == 25.0
        train = {n.decode() for n in f["mask/train"][()]}
        valid = {n.decode() for n in f["mask/valid"][()]}
        assert train and valid and not train & valid and train | valid == set(demos)
        # Each sample is the dataset's rendered stack of that seeker at that step,
        # and next_obs the stack one decision step later.
        demo = f["data/demo_1"]
        assert demo.attrs["seeker"] == 1
        t = demo["step"][()]
        rendered = hns.Dataset(collected)[0].stacks()
        assert np.array_equal(hns.stack_from_robomimic(demo["obs"]), rendered[t, 1])
        assert np.array_equal(hns.stack_from_robomimic(demo["next_obs"]), rendered[t + 1, 1])
        poses = hns.Dataset(collected)[0].arrays["seekers_pose"]
        assert np.allclose(demo["next_obs/pose"][()], poses[t + 1, 1])
        # The default target is IL-Long's world position, horizon_long = 5 steps ahead
        # (or where the episode ended, for the last steps), over the arena's half size.
        future = poses[np.minimum(t + 5, len(poses) - 1), 1, :2]
        assert np.allclose(demo["actions"][()] * 25.0, future, atol=1e-5)
        assert np.allclose(hns.waypoints_from_robomimic(demo["actions"][()], None, out), future, atol=1e-5)
        assert np.allclose(hns.waypoints_from_robomimic(demo["actions"][()], None, f["data"].attrs["env_args"]),
                           future, atol=1e-5)
        scaled = demo["actions"][()]
    # --actions metres keeps the raw targets.
    raw = scratch / "robomimic_metres.h5"
    run_hns("export", str(collected), "--out", str(raw), "--format", "robomimic", "train.val_fraction=0.5",
            "--actions", "metres")
    with h5py.File(raw, "r") as f:
        assert f["data"].attrs["action_scale"] == 1.0
        assert np.allclose(f["data/demo_1/actions"][()], scaled * 25.0, atol=1e-5)


@pytest.mark.skipif(not __import__("importlib").util.find_spec("torch"), reason="needs python3-torch")
def test_train_pytorch_learns_from_the_export(scratch, collected):
    out = scratch / "robomimic_train.h5"
    run_hns("export", str(collected), "--out", str(out), "--format", "robomimic", "train.val_fraction=0.5",
            "train.subset=0.5")
    script = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "train_pytorch.py")
    result = subprocess.run([sys.executable, script, str(out), "--epochs", "2", "--batch", "32",
                             "--bn-recalibrate", "2", "--threads", "1", "--out", str(scratch / "pt.pt")],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    values = dict(line.split("=") for line in result.stdout.splitlines() if "=" in line)
    assert np.isfinite(float(values["best_val"])) and values["best_epoch"] in ("1", "2")
    assert (scratch / "pt.pt").stat().st_size > 1_000_000


def test_replay_names_its_codec(scratch, collected):
    video = scratch / "v.mp4"
    out = run_hns("replay", str(collected), "--episode", "0", "--video", str(video))
    assert "(H.264, 5 frames/s)" in out or "(MPEG-4 part 2, 5 frames/s)" in out, out
    assert video.stat().st_size > 1000


def test_paired_diff_gives_the_paired_interval(scratch):
    import json
    script = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "paired_diff.py")

    def write(name, wins, setting="3v3"):
        episodes = [{"seed": 1000 + k // 4, "episode": k % 4, "success": w, "last_capture_s": 1.0}
                    for k, w in enumerate(wins)]
        path = scratch / name
        path.write_text(json.dumps({"setting": setting, "episodes": episodes}))
        return str(path)

    # A wins 6 of 8 where B wins 2: d = +1 on 4 pairs, 0 on 4 -> mean 0.5, sd 0.5345.
    a = write("a.json", [True] * 6 + [False] * 2)
    b = write("b.json", [True] * 2 + [False] * 6)
    out = subprocess.run([sys.executable, script, a, b], capture_output=True, text=True, check=True).stdout
    values = dict(item.split("=") for item in out.split())
    assert values["diff_points"] == "50.0" and values["pairs"] == "8" and values["resolved"] == "yes"
    assert abs(float(values["ci95_points"]) - 100 * 1.96 * 0.5345 / 8 ** 0.5) < 0.1
    # The same outcomes: no difference, not resolved.
    out = subprocess.run([sys.executable, script, a, a], capture_output=True, text=True, check=True).stdout
    assert "diff_points=0.0" in out and "resolved=no" in out
    # Other settings or other episodes are refused.
    other = write("c.json", [True] * 8, setting="2v1")
    assert subprocess.run([sys.executable, script, a, other], capture_output=True, text=True).returncode != 0
    fewer = write("d.json", [True] * 4)
    assert subprocess.run([sys.executable, script, a, fewer], capture_output=True, text=True).returncode != 0
    # --common pairs the episodes both hold: d's 4 are a's first 4 (seed 1000), all won by both.
    out = subprocess.run([sys.executable, script, a, fewer, "--common"], capture_output=True, text=True,
                         check=True).stdout
    assert "pairs=4" in out and "diff_points=0.0" in out and "a=100.0" in out
    # Two training seeds: their games pooled (16 pairs, mean 0.25), each seed's sign
    # checked against the pooled one's.
    out = subprocess.run([sys.executable, script, a, b, a, a], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    pooled = dict(item.split("=") for item in out[-1].split()[1:])
    assert pooled["pairs"] == "16" and pooled["diff_points"] == "25.0" and pooled["train_seeds"] == "2"
    assert pooled["sign_agrees"] == "no"  # the second seed's difference is 0, not positive
    out = subprocess.run([sys.executable, script, a, b, a, b], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    assert out[-1].endswith("sign_agrees=yes") and "resolved=yes" in out[-1]
    assert subprocess.run([sys.executable, script, a, b, a], capture_output=True, text=True).returncode != 0
