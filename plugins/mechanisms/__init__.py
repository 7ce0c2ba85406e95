"""Built-in friction mechanisms."""

from shoetrib.api import hookimpl
from shoetrib.plugins.mechanisms.adhesion import ADHESION
from shoetrib.plugins.mechanisms.hydrodynamic_wedge import HYDRODYNAMIC_WEDGE
from shoetrib.plugins.mechanisms.hysteresis import HYSTERESIS
from shoetrib.plugins.mechanisms.persson import PERSSON


@hookimpl
def shoetrib_friction_mechanisms():
    return [ADHESION, HYDRODYNAMIC_WEDGE, HYSTERESIS, PERSSON]
