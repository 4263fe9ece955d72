"""Linear policies trained by evolution strategies, as ``sges train`` trains them.

:func:`train` takes a built-in MuJoCo task by name (``"Swimmer-v2"``, ..., when sges was built with
MuJoCo: :data:`HAS_MUJOCO`) or your own task written in Python with the Gymnasium interface::

    reset(seed=...) -> obs, info
    step(action) -> obs, reward, terminated, truncated, info

with ``observation_space.shape`` and ``action_space.shape`` giving the sizes (1-D) and, optionally,
``spec.max_episode_steps`` or ``max_episode_steps`` the step limit (1000 otherwise).  The policy is
``a = W ((s - mean) / std)`` with the observation filter of the authors' code.
"""

import json
import os

import numpy as np

from . import _sges

_rl = _sges.rl

__all__ = ["train", "evaluate", "Policy", "Training", "HAS_MUJOCO", "TASKS", "PROGRESS_COLUMNS"]

HAS_MUJOCO = _rl.HAS_MUJOCO
TASKS = list(_rl.TASKS)
PROGRESS_COLUMNS = tuple(_rl.PROGRESS_COLUMNS)


class Policy:
    """A linear policy with its frozen observation filter (the JSON of ``sges train``'s policy.json)."""

    def __init__(self, doc):
        self.doc = dict(doc)

    @property
    def env(self):
        """The task's name."""
        return self.doc["env"]

    @property
    def weights(self):
        """W as an (action_size, observation_size) array."""
        return np.asarray(self.doc["weights"], dtype=np.float64).reshape(
            self.doc["action_size"], self.doc["observation_size"])

    def act(self, observation):
        """Return the action for one observation: W ((s - mean) / (std + 1e-8)), 0 where std is infinite."""
        f = self.doc["filter"]
        mean = np.asarray(f["mean"], dtype=np.float64)
        std = np.array([np.inf if s is None else s for s in f["std"]], dtype=np.float64)
        s = (np.asarray(observation, dtype=np.float64) - mean) / (std + 1e-8)
        s[np.isinf(std)] = 0.0
        return self.weights @ s

    def save(self, path):
        """Write the policy as JSON (``sges eval --policy`` reads it)."""
        with open(path, "w") as out:
            json.dump(self.doc, out)
            out.write("\n")

    @classmethod
    def load(cls, path):
        """Read a policy file (``sges train`` writes policy.json)."""
        with open(path) as src:
            return cls(json.load(src))

    def __repr__(self):
        return "sges.rl.Policy(env=%r, observation_size=%d, action_size=%d, iteration=%d)" % (
            self.env, self.doc["observation_size"], self.doc["action_size"], self.doc.get("iteration", 0))


class Training:
    """What :func:`train` returns: the history (progress.csv's columns), the policy and the options."""

    def __init__(self, out):
        self.history = out["history"]
        self.policy = Policy(out["policy"])
        self.stop = out["stop"]
        self.options = out["options"]
        self.seed = out["seed"]

    def __repr__(self):
        it = self.history["iteration"]
        return "sges.rl.Training(env=%r, iterations=%d, timesteps=%d)" % (
            self.policy.env, it[-1] if len(it) else 0,
            self.history["timesteps"][-1] if len(it) else 0)


def train(env, algo="sges", preset=None, seed=None, timesteps=None, iterations=None, threads=1,
          callback=None, **options):
    """Train a linear policy on env; return a :class:`Training` (history, policy, options).

    env is a built-in task's name or a Python task with the Gymnasium interface.  ``preset`` is
    ``"paper"`` (the paper's settings for the task, the default for built-in tasks), ``"authors-code"``
    or ``"none"`` (small settings; the default for your own task).  ``algo`` is sges, es, ges, asebo,
    cmaes, sep-cmaes or ars.  ``timesteps`` and ``iterations`` replace the preset's budget; the other
    keyword arguments are the strategy's and the trainer's options (``eval_every``, ``eval_episodes``,
    ``episode_steps``, ``pair_resets``), as ``sges train`` takes them.  ``callback(row)`` is called after
    every iteration with the row; returning False stops.  Ctrl-C stops after the current iteration
    (with a Python task, whose code the signal interrupts, that unfinished iteration is dropped).
    """
    if preset is None:
        preset = "paper" if isinstance(env, str) else "none"
    if timesteps is not None:
        options["timesteps"] = int(timesteps)
    if iterations is not None:
        options["iterations"] = int(iterations)
    return Training(_rl._train(env, algo, preset, seed, int(threads), callback, options))


def evaluate(policy, env=None, episodes=10, seed=0, threads=1):
    """Return the mean, std, min, max and mean_steps of a policy's returns over episodes episodes.

    policy is a :class:`Policy`, its JSON dict or a policy file's path; env defaults to the policy's
    built-in task (pass your own Python task otherwise).  The filter is frozen; nothing is learned.
    """
    if isinstance(policy, (str, os.PathLike)):
        policy = Policy.load(policy)
    doc = policy.doc if isinstance(policy, Policy) else dict(policy)
    return _rl._evaluate(json.dumps(doc), env, int(episodes), int(seed), int(threads))
