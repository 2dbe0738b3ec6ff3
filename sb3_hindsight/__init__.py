"""sb3_hindsight: hindsight policy gradients and hindsight actor-critics on Stable-Baselines3."""

from importlib.metadata import PackageNotFoundError, version

from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_hindsight.envs import register_envs
from sb3_hindsight.hac import HAC
from sb3_hindsight.hahc import HAHC
from sb3_hindsight.hpg import GCPG, HPG
from sb3_hindsight.hppo import HPPO

try:
    __version__ = version("sb3_hindsight")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0"

register_envs()

ALGOS: dict[str, type[BaseAlgorithm]] = {"hpg": HPG, "gcpg": GCPG, "hac": HAC, "hahc": HAHC, "hppo": HPPO}

__all__ = ["ALGOS", "GCPG", "HAC", "HAHC", "HPG", "HPPO", "__version__", "register_envs"]
