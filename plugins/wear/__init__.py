"""Built-in wear laws: Archard, power-law and frictional-energy, with stable wear-step helpers.

Each record's factory returns an object that follows the contract in
`shoetrib.plugins.wear.base` (wear_depth, volume_removed, describe); `stepping` caps the wear per
iteration in location mode and splits slip in physical mode.
"""

from shoetrib.api import hookimpl
from shoetrib.plugins.wear.archard import ARCHARD, WearArchard
from shoetrib.plugins.wear.frictional_energy import FRICTIONAL_ENERGY, WearFrictionalEnergy
from shoetrib.plugins.wear.power_law import POWER_LAW, WearPowerLaw

__all__ = ["WearArchard", "WearFrictionalEnergy", "WearPowerLaw"]


@hookimpl
def shoetrib_wear_laws():
    return [ARCHARD, POWER_LAW, FRICTIONAL_ENERGY]
