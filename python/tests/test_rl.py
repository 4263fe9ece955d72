"""Policy training: a custom Python task with the Gymnasium interface, and a short Swimmer run."""

import os
import textwrap
from pathlib import Path

import numpy as np
import pytest

import sges
import sges.rl
from conftest import ROOT, interrupted_output


class Box:
    """The part of gymnasium.spaces.Box that sges reads: shape."""

    def __init__(self, n):
        self.shape = (n,)


class Target:
    """Steer a point to the origin: obs is the position, the action the velocity, reward -|x|^2."""

    max_episode_steps = 30

    def __init__(self):
        self.observation_space = Box(3)
        self.action_space = Box(3)
        self.rng = np.random.default_rng(0)
        self.x = np.zeros(3)
        self.t = 0

    def reset(self, seed=None):
        self.rng = np.random.default_rng(seed)
        self.x = self.rng.uniform(-1, 1, 3)
        self.t = 0
        return self.x.copy(), {}

    def step(self, action):
        self.x = self.x + 0.1 * np.clip(action, -1, 1)
        self.t += 1
        reward = -float(self.x @ self.x)
        return self.x.copy(), reward, False, self.t >= 30, {}


def test_custom_python_task_trains():
    out = sges.rl.train(Target(), algo="sges", seed=3, iterations=30, pop=8, k=3, lr=0.05, sigma=0.1,
                        eval_every=10, eval_episodes=5)
    h = out.history
    assert list(h) == list(sges.rl.PROGRESS_COLUMNS)
    assert h["iteration"].tolist() == list(range(1, 31))
    evals = h["eval_return_mean"][~np.isnan(h["eval_return_mean"])]
    assert len(evals) == 3
    assert out.policy.weights.shape == (3, 3)
    before = sges.rl.evaluate({**out.policy.doc, "weights": [0.0] * 9}, Target(), episodes=10, seed=1)
    after = sges.rl.evaluate(out.policy, Target(), episodes=10, seed=1)
    assert after["mean"] > before["mean"] + 1.0, (before, after)
    assert after["episodes"] == 10 and after["mean_steps"] == 30


def test_task_exception_keeps_its_type():
    class Broken(Target):
        def step(self, action):
            raise RuntimeWarning("the task broke")

    with pytest.raises(RuntimeWarning, match="the task broke"):
        sges.rl.train(Broken(), iterations=2, pop=2, k=1)


def test_unknown_keyword_and_refused_value():
    with pytest.raises(TypeError, match="unexpected keyword argument 'popp'"):
        sges.rl.train(Target(), popp=3)
    with pytest.raises(ValueError, match="eval_every=0"):
        sges.rl.train(Target(), iterations=1, eval_every=0)


@pytest.fixture
def models(monkeypatch):
    if not sges.rl.HAS_MUJOCO:
        pytest.skip("sges was built without MuJoCo")
    if not os.environ.get("SGES_MODEL_DIR"):
        monkeypatch.setenv("SGES_MODEL_DIR", str(ROOT / "models"))


def test_short_swimmer_training_improves(models, tmp_path):
    rows = []
    # The paper's Swimmer-v2 settings (P = 1: two 1000-step episodes an iteration), ten iterations: the
    # run is a function of the seed, and this one goes from -23 (the policy W = 0) to 15.
    out = sges.rl.train("Swimmer-v2", algo="sges", preset="paper", seed=2016, iterations=10, threads=2,
                        eval_every=10, eval_episodes=3, callback=rows.append)
    h = out.history
    assert len(rows) == 10 and rows[-1]["iteration"] == 10
    assert h["timesteps"][-1] == 10 * 2 * 1000
    zero = {**out.policy.doc, "weights": [0.0] * out.policy.weights.size}
    start = sges.rl.evaluate(zero, episodes=3, seed=0)
    end = sges.rl.evaluate(out.policy, episodes=3, seed=0)
    assert end["mean"] > start["mean"] + 5.0, (start, end)
    path = tmp_path / "policy.json"
    out.policy.save(path)
    assert sges.rl.evaluate(str(path), episodes=3, seed=0) == end


TRAIN_SCRIPT = textwrap.dedent("""
    import sys
    import sges.rl
    sys.path.insert(0, sys.argv[2])
    from test_rl import Target
    task = "Swimmer-v2" if sys.argv[1] == "mujoco" else Target()
    def started(row):  # after the first iteration, so that there is a training to return
        if row["iteration"] == 1:
            print("started", flush=True)
    out = sges.rl.train(task, algo="es", preset="none", seed=1, iterations=10**6, timesteps=10**12,
                        callback=started)
    print("done", out.stop.replace(" ", "_"), out.history["iteration"][-1], len(out.history["iteration"]),
          flush=True)
""")


@pytest.mark.parametrize("kind", ["python", "mujoco"])
def test_sigint_returns_the_training_so_far(tmp_path, kind):
    if kind == "mujoco" and not sges.rl.HAS_MUJOCO:
        pytest.skip("sges was built without MuJoCo")
    script = tmp_path / "train.py"
    script.write_text(TRAIN_SCRIPT)
    words = interrupted_output(script, kind, Path(__file__).parent, wait=1.0)
    assert words[0] == "done" and words[1] == "interrupted_(KeyboardInterrupt)", words
    last, rows = int(words[2]), int(words[3])
    assert last >= 1 and rows == last, words  # every iteration run is in the history, the last one included


class Recording(Target):
    """Target that keeps every (observation, action) pair the policy saw and chose."""

    def __init__(self):
        super().__init__()
        self.pairs = []
        self.last = None

    def reset(self, seed=None):
        obs, info = super().reset(seed)
        self.last = obs
        return obs, info

    def step(self, action):
        self.pairs.append((self.last.copy(), np.array(action, dtype=np.float64)))
        obs, reward, terminated, truncated, info = super().step(action)
        self.last = obs
        return obs, reward, terminated, truncated, info


def test_mlp_policy_trains_and_acts_as_its_layers_say():
    out = sges.rl.train(Target(), algo="es", seed=3, iterations=8, pop=8, lr=0.05, sigma=0.1,
                        eval_every=4, eval_episodes=2, hidden=[8, 4])
    p = out.policy
    assert p.hidden == [8, 4]
    assert out.options["hidden"] == 8 and out.options["hidden2"] == 4
    assert [(w.shape, b.shape) for w, b in p.layers] == [((8, 3), (8,)), ((4, 8), (4,)), ((3, 4), (3,))]
    assert len(p.doc["weights"]) == (8 * 3 + 8) + (4 * 8 + 4) + (3 * 4 + 3)
    with pytest.raises(ValueError, match="use layers"):
        p.weights
    # The C++ forward pass (what the task is given during sges.rl.evaluate) equals Policy.act's numpy one:
    # the filter, then tanh(W x + b) per hidden layer, then W x + b. Tolerance: tanh's last bits may
    # differ between Eigen and numpy (1e-12 is thousands of ulp at these magnitudes, and a layout error
    # changes the action in its first digits).
    task = Recording()
    sges.rl.evaluate(p, task, episodes=2, seed=1)
    assert len(task.pairs) == 60
    for obs, action in task.pairs:
        np.testing.assert_allclose(action, p.act(obs), rtol=0, atol=1e-12)
    assert any(np.abs(a).max() > 1e-3 for _, a in task.pairs), "the MLP still acts 0: it did not train"


def test_hidden_takes_one_width_or_two():
    one = sges.rl.train(Target(), algo="es", seed=3, iterations=1, pop=2, hidden=5)
    assert one.policy.hidden == [5]
    linear = sges.rl.train(Target(), algo="es", seed=3, iterations=1, pop=2, hidden=[])
    assert linear.policy.hidden == [] and "hidden" not in linear.policy.doc
    with pytest.raises(ValueError, match="at most 2"):
        sges.rl.train(Target(), iterations=1, hidden=[4, 4, 4])
    with pytest.raises(ValueError, match="hidden2=3"):
        sges.rl.train(Target(), iterations=1, hidden2=3)
