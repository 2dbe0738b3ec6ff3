"""Registration of the package's env ids with gymnasium."""

from __future__ import annotations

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
