from sb3_contcontrol.wire_fitting.policies import MlpPolicy, WireFittingPolicy, WireNetwork, wire_interpolation
from sb3_contcontrol.wire_fitting.wire_fitting import WireFitting

__all__ = ["MlpPolicy", "WireFitting", "WireFittingPolicy", "WireNetwork", "wire_interpolation"]
