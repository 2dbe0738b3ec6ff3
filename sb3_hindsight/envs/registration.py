"""Registration of the package's env ids with gymnasium."""

from __future__ import annotations

import contextlib
import importlib.util
import io
from typing import Any

import gymnasium as gym

NAMESPACE = "sb3_hindsight"


def _register(env_id: str, entry_point: str, kwargs: dict | None = None) -> None:
    """Register ``env_id`` unless it already is (idempotent)."""
    if env_id not in gym.registry:
        gym.register(id=env_id, entry_point=entry_point, kwargs=kwargs or {})


def register_envs() -> None:
    """
    Register the package's env ids with gymnasium (idempotent; called on ``import sb3_hindsight``).

    Time limits are handled inside the envs (they know ``time_step`` and truncate themselves), so no
    ``max_episode_steps`` / ``TimeLimit`` wrapper is registered.
    """
    _register(f"{NAMESPACE}/BitFlipping-v0", "sb3_hindsight.envs.bit_flipping:BitFlippingEnv", {"n_bits": 8})
    _register(f"{NAMESPACE}/BitFlipping8-v0", "sb3_hindsight.envs.bit_flipping:BitFlippingEnv", {"n_bits": 8})
    _register(f"{NAMESPACE}/BitFlipping16-v0", "sb3_hindsight.envs.bit_flipping:BitFlippingEnv", {"n_bits": 16})
    _register(f"{NAMESPACE}/EmptyRoom-v0", "sb3_hindsight.envs.grid_world:GridWorldEnv", {"layout": "empty_room"})
    _register(f"{NAMESPACE}/FourRooms-v0", "sb3_hindsight.envs.grid_world:GridWorldEnv", {"layout": "four_rooms"})

    # --- FetchPushDiscrete-v0 and MsPacmanGoal-v0 (sb3_hindsight/envs/fetch_push.py, ms_pacman.py) ---------------
    # Registered here by their owner. Use string entry points so that importing sb3_hindsight never imports
    # MuJoCo / ALE (they are imported only by gym.make):
    _register(f"{NAMESPACE}/FetchPushDiscrete-v0", "sb3_hindsight.envs.fetch_push:FetchPushDiscreteEnv")
    _register(f"{NAMESPACE}/MsPacmanGoal-v0", "sb3_hindsight.envs.ms_pacman:MsPacmanGoalEnv")
    # --- end of the FetchPush / Ms. Pac-man block ------------------------------------------------------------
    # SB3's own BitFlippingEnv with continuous actions (bit i flips where action i > 0), for the CLI and the configs:
    _register(
        f"{NAMESPACE}/SB3BitFlippingContinuous-v0",
        "stable_baselines3.common.envs:BitFlippingEnv",
        {"n_bits": 8, "max_steps": 8, "continuous": True, "render_mode": None},  # it renders nothing by default
    )


def import_gymnasium_robotics() -> Any:
    """
    Import ``gymnasium_robotics`` (which registers the Fetch envs), silencing its import-time notice.

    :return: the module.
    :raises ImportError: when gymnasium-robotics (or MuJoCo) is not installed.
    """
    with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
        import gymnasium_robotics
    gym.register_envs(gymnasium_robotics)
    return gymnasium_robotics


def register_third_party(env_id: str) -> None:
    """
    Register gymnasium-robotics' envs (Fetch, PointMaze, ...) when ``env_id`` is not registered and that optional
    dependency is installed, so that its ids work wherever ours do.

    :param env_id: a gymnasium id.
    """
    if env_id not in gym.registry and importlib.util.find_spec("gymnasium_robotics") is not None:
        import_gymnasium_robotics()
