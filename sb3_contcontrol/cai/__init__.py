from sb3_contcontrol.cai.cai import CAI
from sb3_contcontrol.cai.policies import CAIPolicy, MlpPolicy

__all__ = ["CAI", "CAIPolicy", "MlpPolicy"]
