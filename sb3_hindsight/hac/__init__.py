from sb3_hindsight.hac.hac import HAC
from sb3_hindsight.hac.policies import CnnPolicy, MlpPolicy, MultiInputPolicy

__all__ = ["HAC", "CnnPolicy", "MlpPolicy", "MultiInputPolicy"]
