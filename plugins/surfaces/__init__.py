"""Built-in rough surfaces: sawtooth, sinusoid, self-affine random, measured topography files, and the
single-asperity floors (cylinder, sphere) with the flat block bottom they slide against.

Every record's factory returns an object that follows the contract in
`shoetrib.plugins.surfaces.base` (profile, height_map, period_m, describe); the readers are in
`topography_readers` and the roughness statistics in `statistics`.
"""

from shoetrib.api import hookimpl
from shoetrib.plugins.surfaces.measured import MEASURED
from shoetrib.plugins.surfaces.sawtooth import SAWTOOTH
from shoetrib.plugins.surfaces.self_affine import SELF_AFFINE
from shoetrib.plugins.surfaces.single_asperity import CYLINDER, FLAT, SPHERE
from shoetrib.plugins.surfaces.sinusoid import SINUSOID


@hookimpl
def shoetrib_surfaces():
    return [SAWTOOTH, SINUSOID, SELF_AFFINE, MEASURED, CYLINDER, SPHERE, FLAT]
