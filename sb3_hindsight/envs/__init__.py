"""Goal-conditional environments of the thesis (4.1), their numpy-batched VecEnvs and gymnasium registration."""

from __future__ import annotations

from sb3_hindsight.envs.bit_flipping import BitFlippingEnv
from sb3_hindsight.envs.core import OBS_KEYS, GoalEnv
from sb3_hindsight.envs.grid_world import EmptyRoomEnv, FourRoomsEnv, GridLayout, GridWorldEnv, get_layout
from sb3_hindsight.envs.registration import register_envs
from sb3_hindsight.envs.vec import BitFlippingVecEnv, GoalVecEnv, GridWorldVecEnv, StatefulDummyVecEnv, make_goal_vec_env

__all__ = [
    "OBS_KEYS",
    "BitFlippingEnv",
    "BitFlippingVecEnv",
    "EmptyRoomEnv",
    "FourRoomsEnv",
    "GoalEnv",
    "GoalVecEnv",
    "GridLayout",
    "GridWorldEnv",
    "GridWorldVecEnv",
    "StatefulDummyVecEnv",
    "get_layout",
    "make_goal_vec_env",
    "register_envs",
]

register_envs()
