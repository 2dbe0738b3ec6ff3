"""
Greedy evaluation and batch-counting callbacks implementing the thesis protocol (section 4.2).

A *training batch* is ``batch_size`` complete episodes followed by one update; ``model._n_updates`` counts the
completed updates. :class:`GreedyEvalCallback` evaluates once before training and after every ``eval_freq``
updates (and after the last one), running all ``n_eval_episodes`` greedy episodes at once on a VecEnv with one
sub-env per episode. :class:`StopTrainingAfterNBatches` stops ``learn`` after exactly ``n_batches`` updates
(what ``learn(n_batches=...)`` of the package's algorithms does by itself).
Results are written in the format of SB3's :class:`~stable_baselines3.common.callbacks.EvalCallback`
(``evaluations.npz`` with ``timesteps``, ``results``, ``ep_lengths``, ``successes``), so rl-zoo's plotting
scripts read them, plus ``batches`` (updates done at each evaluation) and ``metadata`` (JSON text: config,
seed, package versions, git revision).
"""

from __future__ import annotations

import copy
import io
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnv

from sb3_hindsight.common.files import write_atomic
from sb3_hindsight.common.metadata import run_metadata

__all__ = [
    "BatchProgressBarCallback",
    "GreedyEvalCallback",
    "StopTrainingAfterNBatches",
    "evaluate_greedy",
    "eval_seed",
    "load_evaluations",
]


def eval_seed(seed: int | None) -> int | None:
    """
    The seed of a run's evaluation env, derived deterministically from the run seed and decorrelated from the
    training env seeds (``seed``, ``seed + 1``, ...).

    :param seed: the run seed
    :return: the evaluation seed (sub-env ``i`` is seeded ``eval_seed + i``), or ``None`` for ``None``
    """
    if seed is None:
        return None
    return int(np.random.SeedSequence([int(seed), 0x5EED]).generate_state(1)[0] % (2**31 - 2**20))


def evaluate_greedy(
    model: BaseAlgorithm, env: VecEnv, deterministic: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Run exactly one episode in every sub-env of ``env`` at once (one policy forward per step for all sub-envs);
    the episodes that sub-envs auto-reset into after their first one ends are ignored.

    :param model: the agent; actions from ``model.predict(obs, deterministic=...)``
    :param env: a VecEnv with one sub-env per evaluation episode
    :param deterministic: greedy (argmax) actions
    :return: ``(returns, lengths, successes)``, each of shape ``(env.num_envs,)``
    """
    n = env.num_envs
    returns = np.zeros(n, dtype=np.float64)
    lengths = np.zeros(n, dtype=np.int64)
    successes = np.zeros(n, dtype=bool)
    finished = np.zeros(n, dtype=bool)
    obs = env.reset()
    with th.no_grad():
        while not finished.all():
            actions, _ = model.predict(obs, deterministic=deterministic)  # type: ignore[arg-type]
            obs, rewards, dones, infos = env.step(actions)
            active = ~finished
            returns[active] += rewards[active]
            lengths[active] += 1
            for i in np.flatnonzero(dones & active):
                successes[i] = bool(infos[i].get("is_success", infos[i].get("success", False)))  # PointMaze: "success"
            finished |= dones
    return returns, lengths, successes


def success_by_goal_group(model: BaseAlgorithm, env_id: str, n_episodes: int = 2000, seed: int = 0) -> dict[str, dict]:
    """
    Greedy success of one episode per sub-env of a grid world, by where the goal lies from the start (same room, an
    adjacent room, a far room, a door: :func:`~sb3_hindsight.envs.grid_world.goal_groups`).

    :param model: the agent.
    :param env_id: a grid-world id (``sb3_hindsight/FourRooms-v0``, ``sb3_hindsight/EmptyRoom-v0``).
    :param n_episodes: greedy episodes.
    :param seed: seed of the evaluation envs.
    :return: ``{group: {"episodes": n, "success_rate": rate}}`` for every group with an episode, nearest first.
    """
    import gymnasium as gym

    from sb3_hindsight.envs import make_goal_vec_env
    from sb3_hindsight.envs.grid_world import GOAL_GROUPS, goal_groups

    layout = gym.make(env_id).unwrapped.layout  # type: ignore[attr-defined]
    first = make_goal_vec_env(env_id, n_envs=n_episodes, seed=seed).reset()  # the episodes evaluate_greedy runs
    assert isinstance(first, dict)

    def cells(positions: np.ndarray) -> np.ndarray:
        rows, cols = np.asarray(positions, dtype=np.int64).T
        return rows * layout.shape[1] + cols

    groups = goal_groups(layout, cells(first["observation"]), cells(first["desired_goal"]))
    _, _, successes = evaluate_greedy(model, make_goal_vec_env(env_id, n_envs=n_episodes, seed=seed))
    return {
        group: {"episodes": int((groups == group).sum()), "success_rate": float(successes[groups == group].mean())}
        for group in GOAL_GROUPS
        if (groups == group).any()
    }


def load_evaluations(path: str | os.PathLike) -> dict[str, Any]:
    """
    :param path: an ``evaluations.npz`` file (or the folder that holds it)
    :return: its arrays, with ``metadata`` parsed from JSON (``{}`` when absent, e.g. SB3's EvalCallback files)
    """
    path = Path(path)
    if path.is_dir():
        path = path / "evaluations.npz"
    with np.load(path, allow_pickle=False) as data:
        out: dict[str, Any] = {key: data[key] for key in data.files}
    out["metadata"] = json.loads(str(out["metadata"])) if "metadata" in out else {}
    return out


class GreedyEvalCallback(BaseCallback):
    """
    Evaluate greedily before training, every ``eval_freq`` training batches, and after the last batch.

    With ``n_batches`` updates and ``eval_freq`` dividing it, a run has ``n_batches / eval_freq + 1`` evaluation
    points (101 in the thesis). Each point runs ``n_eval_episodes`` episodes at once (:func:`evaluate_greedy`);
    the evaluation env is seeded once, from the run seed, so a run's evaluations are reproducible and do not
    touch the training RNGs. Logs ``eval/mean_reward``, ``eval/success_rate`` and ``eval/mean_ep_length``.

    :param eval_env: a VecEnv with ``n_eval_episodes`` sub-envs, or an env id (built at training start with
        :func:`sb3_hindsight.envs.make_goal_vec_env`, seeded :func:`eval_seed` of ``seed``)
    :param eval_freq: training batches (updates) between evaluations
    :param n_eval_episodes: episodes per evaluation; with a VecEnv, it must equal ``eval_env.num_envs``
    :param log_path: folder for ``evaluations.npz`` (rewritten atomically after every evaluation); ``None``: none
    :param seed: run seed for the evaluation env built from an env id (default: the model's seed)
    :param env_kwargs: keyword arguments for the evaluation env built from an env id
    :param metadata: JSON-serialisable provenance stored as ``metadata`` in ``evaluations.npz`` (default: seed,
        package versions and git revision from :func:`sb3_hindsight.common.metadata.run_metadata`)
    :param deterministic: greedy actions (argmax)
    :param verbose: 1 prints one line per evaluation
    """

    def __init__(
        self,
        eval_env: VecEnv | str,
        eval_freq: int,
        n_eval_episodes: int = 256,
        log_path: str | os.PathLike | None = None,
        seed: int | None = None,
        env_kwargs: dict[str, Any] | None = None,
        metadata: dict[str, Any] | None = None,
        deterministic: bool = True,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose=verbose)
        if eval_freq < 1:
            raise ValueError(f"eval_freq must be a positive number of training batches, got {eval_freq}.")
        if isinstance(eval_env, VecEnv) and eval_env.num_envs != n_eval_episodes:
            raise ValueError(
                f"The evaluation VecEnv has {eval_env.num_envs} sub-envs but n_eval_episodes={n_eval_episodes}; "
                "each sub-env runs exactly one episode."
            )
        self.eval_env: VecEnv | str = eval_env
        self.eval_freq = int(eval_freq)
        self.n_eval_episodes = int(n_eval_episodes)
        self.log_path = Path(log_path) if log_path is not None else None
        self.seed = seed
        self.env_kwargs = env_kwargs
        self.metadata = metadata or {}
        self.deterministic = deterministic
        self.evaluations_timesteps: list[int] = []
        self.evaluations_batches: list[int] = []
        self.evaluations_results: list[np.ndarray] = []
        self.evaluations_length: list[np.ndarray] = []
        self.evaluations_successes: list[np.ndarray] = []
        self._evaluated: set[int] = set()

    def _init_callback(self) -> None:
        if isinstance(self.eval_env, str):
            from sb3_hindsight.envs import make_goal_vec_env

            seed = self.seed if self.seed is not None else self.model.seed
            self.eval_env = make_goal_vec_env(
                self.eval_env, n_envs=self.n_eval_episodes, seed=eval_seed(seed), env_kwargs=self.env_kwargs
            )
        if not self.metadata:
            self.metadata = run_metadata(seed=self.seed if self.seed is not None else self.model.seed)
        if self.log_path is not None:
            self.log_path.mkdir(parents=True, exist_ok=True)

    @property
    def n_updates(self) -> int:
        """Completed training batches (updates) of the model."""
        return int(getattr(self.model, "_n_updates", 0))

    @property
    def n_evaluations(self) -> int:
        """Evaluation points so far."""
        return len(self.evaluations_results)

    @property
    def average_performance(self) -> float:
        """Mean over evaluation points of the mean evaluation return (``nan`` before the first evaluation)."""
        if not self.evaluations_results:
            return float("nan")
        return float(np.mean([r.mean() for r in self.evaluations_results]))

    def _maybe_evaluate(self, force: bool = False) -> None:
        k = self.n_updates
        if k in self._evaluated or not (force or k % self.eval_freq == 0):
            return
        self.evaluate()

    def evaluate(self) -> tuple[float, float]:
        """
        Run one evaluation point now and record it.

        :return: ``(mean return, success rate)``
        """
        assert isinstance(self.eval_env, VecEnv), "the callback is not initialised"
        returns, lengths, successes = evaluate_greedy(self.model, self.eval_env, deterministic=self.deterministic)
        k = self.n_updates
        self._evaluated.add(k)
        self.evaluations_timesteps.append(int(self.num_timesteps))
        self.evaluations_batches.append(k)
        self.evaluations_results.append(returns)
        self.evaluations_length.append(lengths)
        self.evaluations_successes.append(successes)
        mean_reward, success_rate = float(returns.mean()), float(successes.mean())
        if self.log_path is not None:
            self.save(self.log_path / "evaluations.npz")
        if self.verbose >= 1:
            print(
                f"Eval batches={k} num_timesteps={self.num_timesteps}: mean return {mean_reward:.3f}, "
                f"success rate {100 * success_rate:.1f}%"
            )
        self.logger.record("eval/mean_reward", mean_reward)
        self.logger.record("eval/success_rate", success_rate)
        self.logger.record("eval/mean_ep_length", float(lengths.mean()))
        self.logger.record("eval/n_batches", k)
        self.logger.record("time/total_timesteps", self.num_timesteps, exclude="tensorboard")
        self.logger.dump(self.num_timesteps)
        return mean_reward, success_rate

    def save(self, path: str | os.PathLike) -> None:
        """
        Write the evaluations so far atomically, in SB3's ``EvalCallback`` format plus ``batches`` and ``metadata``,
        compressed (``np.load`` reads it as it reads SB3's uncompressed files, at about a fourteenth of the size).

        :param path: the ``.npz`` file
        """
        buffer = io.BytesIO()
        np.savez_compressed(
            buffer,
            timesteps=np.asarray(self.evaluations_timesteps, dtype=np.int64),
            results=np.asarray(self.evaluations_results, dtype=np.float64).reshape(-1, self.n_eval_episodes),
            ep_lengths=np.asarray(self.evaluations_length, dtype=np.int64).reshape(-1, self.n_eval_episodes),
            successes=np.asarray(self.evaluations_successes, dtype=bool).reshape(-1, self.n_eval_episodes),
            batches=np.asarray(self.evaluations_batches, dtype=np.int64),
            metadata=np.asarray(json.dumps(self.metadata, sort_keys=True, default=str)),
        )
        write_atomic(Path(path), buffer.getvalue())

    def get_state(self) -> dict[str, Any]:
        """
        :return: the evaluations so far and the evaluation env's state (``None`` when it has no ``get_state``),
            for :meth:`set_state` in a run that continues this one
        """
        env = self.eval_env
        state = copy.deepcopy(
            {
                "timesteps": self.evaluations_timesteps,
                "batches": self.evaluations_batches,
                "results": self.evaluations_results,
                "length": self.evaluations_length,
                "successes": self.evaluations_successes,
                "evaluated": self._evaluated,
            }
        )
        state["env"] = env.get_state() if isinstance(env, VecEnv) and hasattr(env, "get_state") else None  # a copy already
        return state

    def set_state(self, state: dict[str, Any]) -> None:
        """
        Continue from :meth:`get_state`'s evaluations (points already evaluated are not repeated).

        :param state: the saved state; its env state is restored into ``eval_env``, which must be a VecEnv then
        """
        env_state = state["env"]  # set_state copies it
        state = copy.deepcopy({key: value for key, value in state.items() if key != "env"})
        self.evaluations_timesteps = state["timesteps"]
        self.evaluations_batches = state["batches"]
        self.evaluations_results = state["results"]
        self.evaluations_length = state["length"]
        self.evaluations_successes = state["successes"]
        self._evaluated = state["evaluated"]
        if env_state is not None:
            if not (isinstance(self.eval_env, VecEnv) and hasattr(self.eval_env, "set_state")):
                raise ValueError("The saved evaluation env state needs an evaluation VecEnv with set_state.")
            self.eval_env.set_state(env_state)

    def _on_training_start(self) -> None:
        self._maybe_evaluate(force=not self.evaluations_results)  # a resumed run evaluates on its schedule only

    def _on_rollout_start(self) -> None:
        self._maybe_evaluate()

    def _on_step(self) -> bool:
        return True

    def _on_training_end(self) -> None:
        self._maybe_evaluate(force=True)


class StopTrainingAfterNBatches(BaseCallback):
    """
    Stop ``learn`` once the model has completed exactly ``n_batches`` training batches (updates), for code that calls
    ``learn`` with a timestep budget of its own, such as rl-zoo. Elsewhere ``learn(n_batches=...)`` is simpler, and it
    makes learning-rate schedules follow the batches (with this callback they follow the timestep budget).

    ``learn`` stops at the first environment step after update ``n_batches``, so that step's transition is
    collected but never trained on; give ``learn`` a timestep budget that training does not reach first.

    :param n_batches: number of training batches
    :param verbose: 1 prints a line when training is stopped
    """

    def __init__(self, n_batches: int, verbose: int = 0) -> None:
        super().__init__(verbose=verbose)
        if n_batches < 0:
            raise ValueError(f"n_batches must be non-negative, got {n_batches}.")
        self.n_batches = int(n_batches)

    def _on_step(self) -> bool:
        if int(getattr(self.model, "_n_updates", 0)) >= self.n_batches:
            if self.verbose >= 1:
                print(f"Stopping training after {self.n_batches} training batches.")
            return False
        return True


class BatchProgressBarCallback(BaseCallback):
    """
    A tqdm progress bar over the training batches of a run.

    :param n_batches: total training batches
    :param desc: label of the bar
    :param postfix: optional function returning a short status text (e.g. the last evaluation)
    :param position: line of the bar (1 below an outer bar, e.g. a sweep's); a bar below another is cleared at the end
    """

    def __init__(
        self, n_batches: int, desc: str = "batches", postfix: Callable[[], str] | None = None, position: int = 0
    ) -> None:
        super().__init__()
        self.n_batches = int(n_batches)
        self.desc = desc
        self.postfix = postfix
        self.position = position
        self.pbar: Any = None

    def _on_training_start(self) -> None:
        from tqdm.auto import tqdm

        self.pbar = tqdm(
            total=self.n_batches,
            initial=min(int(getattr(self.model, "_n_updates", 0)), self.n_batches),  # a resumed run starts part-way
            desc=self.desc,
            unit="batch",
            dynamic_ncols=True,
            position=self.position,
            leave=self.position == 0,
        )

    def _update(self) -> None:
        if self.pbar is None:
            return
        done = min(int(getattr(self.model, "_n_updates", 0)), self.n_batches)
        if done > self.pbar.n:
            self.pbar.update(done - self.pbar.n)
        if self.postfix is not None:
            self.pbar.set_postfix_str(self.postfix(), refresh=False)

    def _on_rollout_start(self) -> None:
        self._update()

    def _on_step(self) -> bool:
        return True

    def _on_training_end(self) -> None:
        self._update()
        if self.pbar is not None:
            self.pbar.close()
            self.pbar = None
