from sb3_hindsight.hppo.hppo import HPPO
from sb3_hindsight.hppo.policies import CnnPolicy, MlpPolicy, MultiInputPolicy

__all__ = ["HPPO", "CnnPolicy", "MlpPolicy", "MultiInputPolicy"]
