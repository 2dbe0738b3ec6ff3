from sb3_hindsight.hahc.hahc import HAHC
from sb3_hindsight.hahc.policies import CnnPolicy, MlpPolicy, MultiInputPolicy

__all__ = ["HAHC", "CnnPolicy", "MlpPolicy", "MultiInputPolicy"]
