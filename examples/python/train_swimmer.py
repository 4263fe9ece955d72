"""Train a linear policy on Swimmer-v2 with the paper's settings and plot the learning curve to a PNG."""

import os
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sges  # noqa: E402
import sges.rl  # noqa: E402

if not sges.rl.HAS_MUJOCO:
    print("sges was built without MuJoCo: nothing to train")
    raise SystemExit(0)

iterations = int(os.environ.get("SWIMMER_ITERATIONS", "20"))  # the paper's run: 400 (5e5 timesteps)
run = sges.rl.train("Swimmer-v2", algo="sges", preset="paper", seed=2016, iterations=iterations,
                    threads=2, eval_every=5, eval_episodes=3)
h = run.history
ok = ~np.isnan(h["eval_return_mean"])
fig, ax = plt.subplots(figsize=(5, 3.2))
ax.plot(h["timesteps"], h["train_return_mean"], label="training batch", alpha=0.6)
ax.plot(h["timesteps"][ok], h["eval_return_mean"][ok], "o-", label="evaluation")
ax.set_xlabel("timesteps")
ax.set_ylabel("return")
ax.set_title("SGES on Swimmer-v2, seed 2016")
ax.legend()
fig.tight_layout()
out = os.path.join(tempfile.mkdtemp(prefix="sges-swimmer-"), "swimmer.png")
fig.savefig(out, dpi=100)
run.policy.save(os.path.join(os.path.dirname(out), "policy.json"))
print("evaluation returns %s; curve in %s" % (np.round(h["eval_return_mean"][ok], 1).tolist(), out))
