"""Linear and MLP policies trained by evolution strategies, as ``sges train`` trains them.

:func:`train` takes a built-in MuJoCo task by name (``"Swimmer-v2"``, ..., when sges was built with
MuJoCo: :data:`HAS_MUJOCO`) or your own task written in Python with the Gymnasium interface::

    reset(seed=...) -> obs, info
    step(action) -> obs, reward, terminated, truncated, info

with ``observation_space.shape`` and ``action_space.shape`` giving the sizes (1-D) and, optionally,
``spec.max_episode_steps`` or ``max_episode_steps`` the step limit (1000 otherwise).  The policy is
``a = W z`` of the filtered observation ``z = (s - mean) / std`` (the authors' code's filter), or with
``hidden=[64, 64]`` an MLP with one or two tanh hidden layers (docs/policies.md).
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
    """A policy with its frozen observation filter (the JSON of ``sges train``'s policy.json)."""

    def __init__(self, doc):
        self.doc = dict(doc)

    @property
    def env(self):
        """The task's name."""
        return self.doc["env"]

    @property
    def hidden(self):
        """The hidden layers' widths: [] for the linear policy."""
        return list(self.doc.get("hidden", []))

    @property
    def layers(self):
        """The layers as (W, b) pairs, input first; the linear policy's one layer has b = None."""
        theta = np.asarray(self.doc["weights"], dtype=np.float64)
        sizes = [self.doc["observation_size"]] + self.hidden + [self.doc["action_size"]]
        if not self.hidden:
            return [(theta.reshape(sizes[1], sizes[0]), None)]
        out, at = [], 0
        for n_in, n_out in zip(sizes[:-1], sizes[1:]):
            w = theta[at:at + n_out * n_in].reshape(n_out, n_in)
            at += n_out * n_in
            out.append((w, theta[at:at + n_out]))
            at += n_out
        return out

    @property
    def weights(self):
        """W as an (action_size, observation_size) array (the linear policy; see layers for an MLP)."""
        if self.hidden:
            raise ValueError("an MLP policy (hidden=%r) has no single W: use layers" % self.hidden)
        return self.layers[0][0]

    def act(self, observation):
        """Return the action for one observation z = (s - mean) / (std + 1e-8), 0 where std is infinite:
        W z for the linear policy, tanh hidden layers and a linear output for an MLP."""
        f = self.doc["filter"]
        mean = np.asarray(f["mean"], dtype=np.float64)
        std = np.array([np.inf if s is None else s for s in f["std"]], dtype=np.float64)
        x = (np.asarray(observation, dtype=np.float64) - mean) / (std + 1e-8)
        x[np.isinf(std)] = 0.0
        layers = self.layers
        for w, b in layers[:-1]:
            x = np.tanh(w @ x + b)
        w, b = layers[-1]
        return w @ x if b is None else w @ x + b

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
        hidden = ", hidden=%r" % self.hidden if self.hidden else ""
        return "sges.rl.Policy(env=%r, observation_size=%d, action_size=%d%s, iteration=%d)" % (
            self.env, self.doc["observation_size"], self.doc["action_size"], hidden,
            self.doc.get("iteration", 0))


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
          callback=None, hidden=None, **options):
    """Train a policy on env; return a :class:`Training` (history, policy, options).

    env is a built-in task's name or a Python task with the Gymnasium interface.  ``preset`` is
    ``"paper"`` (the paper's settings for the task, the default for built-in tasks), ``"authors-code"``
    or ``"none"`` (small settings; the default for your own task).  ``algo`` is sges, es, ges, asebo,
    cmaes, sep-cmaes or ars.  ``timesteps`` and ``iterations`` replace the preset's budget; the other
    keyword arguments are the strategy's and the trainer's options (``eval_every``, ``eval_episodes``,
    ``episode_steps``, ``pair_resets``), as ``sges train`` takes them.  ``hidden`` makes the policy an
    MLP: one width (``64``) or a list of one or two (``[64, 64]``), ``sges train``'s ``--hidden`` and
    ``--hidden2``; None or ``[]`` keeps the linear policy.  ``callback(row)`` is called after every
    iteration with the row; returning False stops.  Ctrl-C stops after the current iteration
    (with a Python task, whose code the signal interrupts, that unfinished iteration is dropped).
    """
    if preset is None:
        preset = "paper" if isinstance(env, str) else "none"
    if timesteps is not None:
        options["timesteps"] = int(timesteps)
    if iterations is not None:
        options["iterations"] = int(iterations)
    if hidden is not None:
        widths = [hidden] if isinstance(hidden, (int, np.integer)) else list(hidden)
        if len(widths) > 2:
            raise ValueError("sges.rl.train: hidden=%r has %d layers; at most 2 are supported"
                             % (hidden, len(widths)))
        if "hidden2" in options:
            raise ValueError("sges.rl.train: give hidden=[a, b] or hidden2, not both")
        for key, width in zip(("hidden", "hidden2"), widths):
            options[key] = width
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
