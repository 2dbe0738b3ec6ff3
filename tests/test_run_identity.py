"""Run identity: a run is what its config states (plus frozen implicit values), never the class defaults, which learn."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch as th
from torch import nn

from sb3_hindsight import ALGOS, HAC, HAHC, HPG
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.evaluation import eval_seed, evaluate_greedy
from sb3_hindsight.experiments.config import (
    IMPLICIT_HYPERPARAMS,
    IMPLICIT_POLICY_KWARGS,
    RunConfig,
    default_config_dir,
    load_config_file,
    model_arguments,
    resolve_run_config,
)
from sb3_hindsight.experiments.training import build_model

th.set_num_threads(1)
RESULTS = Path(__file__).resolve().parents[1] / "benchmarks" / "results"
ENV = "sb3_hindsight/BitFlipping8-v0"
THESIS_NET = "dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')"


def unused_arguments(algo: str, entry: dict) -> set[str]:
    """Constructor arguments with no effect on the runs of a config entry."""
    names = {"stats_window_size"}  # logging only
    if algo in ("hpg", "gcpg"):
        names.add("critic_learning_rate")  # set through baseline_learning_rate
        if not entry.get("baseline"):
            names.add("baseline_learning_rate")
    if algo == "gcpg":
        names.add("max_active_goals")  # no hindsight goals
    return names


def test_shipped_entries_state_every_hyperparameter():
    checked = 0
    for path in sorted(default_config_dir().glob("*.yml")):
        allowed = model_arguments(ALGOS[path.stem])
        assert allowed is not None
        for key, entry in load_config_file(path).items():
            if key in ("common", "continuous"):  # the anchors the entries merge
                continue
            missing = allowed - set(entry) - unused_arguments(path.stem, entry)
            assert not missing, f"{path.name} entry {key} leaves {sorted(missing)} to the class defaults"
            unstated = [name for name in IMPLICIT_POLICY_KWARGS if f"{name}=" not in entry["policy_kwargs"]]
            assert not unstated, f"{path.name} entry {key}: policy_kwargs leaves {unstated} to the class defaults"
            checked += 1
    assert checked >= 30


def thesis_config(algo: str, **hyperparams) -> RunConfig:
    return resolve_run_config(algo, ENV, seed=3, hyperparams=hyperparams, allowed_args=model_arguments(ALGOS[algo]))


def test_stating_an_implicit_value_keeps_the_identity_of_a_run():
    stated = thesis_config("hahc")
    assert {"bootstrap_cut_short", "include_pursued_goals"} <= set(stated.hyperparams)
    implicit = RunConfig.from_dict(stated.to_dict())
    for name in IMPLICIT_HYPERPARAMS:
        implicit.hyperparams.pop(name, None)
    implicit.hyperparams["policy_kwargs"] = THESIS_NET
    assert implicit.run_hash() == stated.run_hash() and implicit.setting_hash() == stated.setting_hash()
    changed = thesis_config("hahc", bootstrap_cut_short=True)
    assert changed.setting_hash() != stated.setting_hash()
    floor = thesis_config("hahc", policy_kwargs=THESIS_NET.replace(")", ", probability_floor=1e-12)"))
    assert floor.setting_hash() != stated.setting_hash()


def test_a_config_that_leaves_a_hyperparameter_out_means_the_implicit_value_not_the_class_default():
    env = make_goal_vec_env(ENV)
    small = "dict(net_arch=[16])"
    model = build_model(RunConfig("hac", ENV, 0, 2, 1, hyperparams={"critic": "mc", "policy_kwargs": small}), env)
    default = HAC("MultiInputPolicy", env, policy_kwargs={"net_arch": [16]})
    assert default.bootstrap_cut_short and default.include_pursued_goals  # the class defaults moved on
    assert not model.bootstrap_cut_short and not model.include_pursued_goals
    baseline = {"baseline": True, "policy_kwargs": small}
    model = build_model(RunConfig("hpg", ENV, 0, 2, 1, hyperparams=baseline), env)
    assert HPG("MultiInputPolicy", env, baseline=True, policy_kwargs={"net_arch": [16]}).policy.probability_floor == 1e-12
    assert model.policy.probability_floor == 0.0 and model.policy.time_scale == 1.0
    default = HPG("MultiInputPolicy", env, policy_kwargs={"net_arch": [16]}).policy
    assert default.activation_fn is nn.ReLU and default.weight_init == "default" and default.relative_goal  # HPG's own
    assert model.policy.activation_fn is nn.Tanh and model.policy.weight_init == "truncated_normal"
    assert not model.policy.relative_goal and model.policy.raw_goal


def test_committed_runs_keep_their_identity():
    summaries = [path for path in RESULTS.rglob("summary.json") if "dqn_her" not in path.parts]
    assert len(summaries) > 1000
    for path in summaries:
        summary = json.loads(path.read_text())
        config = RunConfig.from_dict(summary["config"])
        assert path.parent.name == config.run_name() and summary["setting_hash"] == config.setting_hash(), path


@pytest.mark.parametrize(
    "algo,kwargs,least",
    [
        (HPG, {"baseline": True}, 3.3),
        (HAC, {"critic": "mc"}, 4.0),
        (HAHC, {"critic": "mc"}, 4.3),
        (HAHC, {"critic": "expected_sarsa"}, 4.3),
    ],
)
def test_the_defaults_are_settings_that_learn(algo, kwargs, least):
    # The classes' earlier defaults (rates 5e-4, no floor, the thesis's episode ends) score 2.7, 3.1, 1.7 and 1.2 here.
    model = algo("MultiInputPolicy", ENV, seed=5, **kwargs).learn(n_batches=300)
    returns, _, _ = evaluate_greedy(model, make_goal_vec_env(ENV, n_envs=256, seed=eval_seed(5)))
    assert returns.mean() >= least
