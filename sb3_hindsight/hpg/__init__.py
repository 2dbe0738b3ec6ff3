from sb3_hindsight.hpg.hpg import GCPG, HPG
from sb3_hindsight.hpg.policies import CnnPolicy, MlpPolicy, MultiInputPolicy

__all__ = ["GCPG", "HPG", "CnnPolicy", "MlpPolicy", "MultiInputPolicy"]
