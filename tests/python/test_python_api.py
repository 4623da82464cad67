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
    step = env.step({"seeker_0": (0.0, 0.0), "seeker_1": None})
    assert len(step) == 5
    for part in step:
        assert set(part) == set(env.possible_agents)
    assert env.render().shape == (312, 312, 3)
    assert env.state().shape == (5, 3)
    with pytest.raises(ValueError):
        env.step({"seeker_0": (float("nan"), 0.0)})
    env.close()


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


def test_robomimic_export_is_trainable_without_hns(scratch, collected):
    out = scratch / "robomimic.h5"
    run_hns("export", str(collected), "--out", str(out), "--format", "robomimic", "train.val_fraction=0.5")
    with h5py.File(out, "r") as f:
        demos = sorted(f["data"].keys())
        assert len(demos) == 4  # 2 episodes x 2 seekers
        demo = f["data"][demos[0]]
        stack = demo["obs/stack"]
        assert stack.dtype == np.uint8 and stack.shape[1:] == (20, 32, 32)
        assert demo["actions"].shape == (stack.shape[0], 2)
        assert demo["dones"][-1] == 1 and demo["dones"][:-1].sum() == 0
        assert demo.attrs["num_samples"] == stack.shape[0]
        assert f["data"].attrs["total"] == sum(f["data"][d].attrs["num_samples"] for d in demos)
        train = {n.decode() for n in f["mask/train"][()]}
        valid = {n.decode() for n in f["mask/valid"][()]}
        assert train and valid and not train & valid and train | valid == set(demos)
        # Each sample is the dataset's rendered stack of that seeker at that step.
        demo = f["data/demo_1"]
        assert demo.attrs["seeker"] == 1
        t = demo["obs/step"][()]
        rendered = hns.Dataset(collected)[0].stacks()
        assert np.array_equal(demo["obs/stack"][()], rendered[t, 1])
        # The default target is IL-Long's world position, horizon_long = 5 steps ahead.
        # (or where the episode ended, for the last steps).
        poses = hns.Dataset(collected)[0].arrays["seekers_pose"]
        future = poses[np.minimum(t + 5, len(poses) - 1), 1, :2]
        assert np.allclose(demo["actions"][()], future)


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
