from sb3_contcontrol.adhdp.adhdp import ADHDP
from sb3_contcontrol.adhdp.policies import ADHDPPolicy, MlpPolicy

__all__ = ["ADHDP", "ADHDPPolicy", "MlpPolicy"]
