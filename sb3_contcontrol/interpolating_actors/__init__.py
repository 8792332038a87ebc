from sb3_contcontrol.interpolating_actors.interpolating_actors import InterpolatingActors
from sb3_contcontrol.interpolating_actors.policies import InterpolatingActor, InterpolatingActorsPolicy, MlpPolicy

__all__ = ["InterpolatingActor", "InterpolatingActors", "InterpolatingActorsPolicy", "MlpPolicy"]
