"""Policy aliases of HPG and GCPG."""

from sb3_hindsight.common.policies import CnnPolicy, MlpPolicy, MultiInputPolicy

__all__ = ["CnnPolicy", "MlpPolicy", "MultiInputPolicy"]
