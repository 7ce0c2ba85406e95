"""Optional hooks a material law's Warp functions may carry, read by the kernel factories (host side).

A law gives the kernels its stress, free-energy and dissipation functions (shoetrib's MaterialLaw
contract). Two optional attributes on those functions let a kernel call faster code with the same
results; a law without them works unchanged:

- `plane_strain_variant` (any of the functions): a function of the same signature valid for
  plane-strain F (F02 = F12 = F20 = F21 = 0), which the 2-D quad kernel calls instead;
- `energy_and_dissipation` (on the free-energy and on the dissipation function, the same object on
  both): a function (material, F, point, history) -> wp.vec2 returning (free energy density, J/m^3;
  dissipation rate, W/m^3), equal to the two functions' results. A law with internal variables
  (Maxwell arms) reads each arm once for both sums instead of once for each.
"""


def energy_and_dissipation_func(free_energy_func, dissipation_func):
    """The law's fused energy-and-dissipation function when both functions name the same one, else None
    (a law that pairs its free energy with another dissipation, or gives only one of them)."""
    fused = getattr(free_energy_func, "energy_and_dissipation", None)
    if fused is None or fused is not getattr(dissipation_func, "energy_and_dissipation", None):
        return None
    return fused
