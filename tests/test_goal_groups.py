"""Where a grid world's goal lies from the start, and greedy success by that group."""

import numpy as np
import pytest
import torch as th

from sb3_hindsight import HPG
from sb3_hindsight.envs import make_goal_vec_env
from sb3_hindsight.envs.grid_world import empty_room_layout, four_rooms_layout, goal_groups, room_labels
from sb3_hindsight.evaluation import evaluate_greedy, success_by_goal_group

th.set_num_threads(1)
FOUR_ROOMS = "sb3_hindsight/FourRooms-v0"


def cell(row: int, col: int) -> int:
    return row * 11 + col


def test_four_rooms_has_four_rooms_and_its_four_doors():
    labels = room_labels(four_rooms_layout())
    assert sorted(zip(*np.nonzero(labels == -2), strict=True)) == [(2, 5), (5, 1), (6, 8), (9, 5)]
    assert labels.max() == 3 and (labels == -1).sum() == four_rooms_layout().walls.sum()
    corners = [labels[0, 0], labels[0, 10], labels[10, 0], labels[10, 10]]
    assert sorted(corners) == [0, 1, 2, 3]  # one corner per room
    assert (room_labels(empty_room_layout()) == 0).all()


def test_goal_groups_of_the_top_left_corner():
    goals = [cell(4, 4), cell(0, 6), cell(10, 2), cell(10, 10), cell(5, 1), cell(9, 5)]
    groups = goal_groups(four_rooms_layout(), np.full(len(goals), cell(0, 0)), np.array(goals))
    assert groups.tolist() == ["same room", "adjacent room", "adjacent room", "far room", "door", "door"]
    with pytest.raises(ValueError, match="must lie in a room"):
        goal_groups(four_rooms_layout(), np.array([cell(5, 1)]), np.array([cell(0, 0)]))


def test_success_by_goal_group_splits_the_greedy_evaluation():
    model = HPG("MultiInputPolicy", FOUR_ROOMS, seed=0, policy_kwargs={"net_arch": [16]}).learn(2_000)
    groups = success_by_goal_group(model, FOUR_ROOMS, n_episodes=200, seed=3)
    assert sum(g["episodes"] for g in groups.values()) == 200 and set(groups) <= {
        "same room",
        "adjacent room",
        "far room",
        "door",
    }
    _, _, successes = evaluate_greedy(model, make_goal_vec_env(FOUR_ROOMS, n_envs=200, seed=3))
    weighted = sum(g["episodes"] * g["success_rate"] for g in groups.values()) / 200
    assert weighted == pytest.approx(successes.mean())
    assert groups["same room"]["success_rate"] > groups["far room"]["success_rate"]  # near goals are learned first
