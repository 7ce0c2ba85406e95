"""Finite-strain generalized-Maxwell viscoelasticity on a compressible Neo-Hookean base, as Warp functions.

The law (Simo 1987 type: internal variables in the reference configuration with linear rate
equations, integrated exactly). With J = det F, F_bar = J^(-1/3) F, C_bar = F_bar^T F_bar,
b_bar = F_bar F_bar^T, the Kirchhoff stress is

    tau = G_inf dev(b_bar) + sum_m G_m dev(F_bar A_m F_bar^T) + J p I,   p = K/2 (J - 1/J),

where A_m (reference configuration, A_m = I in the virgin state) obeys the linear rate equation
dA_m/dt = (C_bar^-1 - A_m) / tau_m. Because the equation is linear, a held strain relaxes arm m
exactly as exp(-t/tau_m) times the Neo-Hookean stress of modulus G_m, so G(t) = G_inf + sum G_m
exp(-t/tau_m) holds at any strain, and at small strain the law is linear viscoelasticity with
G*(w) = G_inf + sum G_m i w tau_m / (1 + i w tau_m). The stored energy of an arm is the
conformation-tensor energy G_m/2 (tr c - 3 - ln det c) with c = C_bar A_m; its dissipation rate
G_m/(2 tau_m) tr(c + c^-1 - 2 I) >= 0 follows from the same internal variable, so
stress power = d(free energy)/dt + dissipation holds exactly at finite strain in continuous time.

Float32 care: the arms store D_m = A_m - C_bar^-1 (small, zero at equilibrium) rather than A_m
(near I), the driving increment comes from a stored C_bar^-1 - I so increments telescope exactly,
and exp(-dt/tau) ~ 1 is handled with an expm1-accurate weight.

History layout, per material point (shape (points, HISTORY_SLOTS), dtype wp.mat33):
    slot 0      C_bar^-1 - I at the end of the last step (zero in the reference configuration)
    slot m      D_m = A_m - C_bar^-1 of Maxwell arm m = 1..8 (zero when the arm is relaxed)
An all-zero history is therefore the undeformed, fully relaxed state. `history_in` and
`history_out` may be the same array: each slot is read before it is written. Only slots
0..term_count are read or written; a law without arms (term_count = 0) touches no history at all.

Cost (one CPU core, float32): the functions evaluate J^(-1/3) by two Newton steps from a Taylor
start (a libm pow or cbrt costs as much as the rest of a Neo-Hookean stress), sum the arms'
offsets G_m D_m before the one push-forward F_bar (.) F_bar^T they share (the deviator is
linear), and take the arms' step factors exp(-h) and (1 - exp(-h))/h from the struct when
`prepare_maxwell_time_step` has stored them for this time step (two transcendentals per arm per
point otherwise). Plane-strain variants (`*_plane_strain`, same signatures) do the same work on
the in-plane 2x2 block and the 33 component; the 2-D quad kernel picks them up through the
`plane_strain_variant` attribute of the generic functions, the 3-D kernel keeps the generic ones.
The energy functions need only the eigenvalues of each arm's c_m = I + C_bar D_m, so they form
Z_m = C_bar D_m (one product with the C_bar they share; in plane strain just the block's trace and
determinant, tr(C D) = C : D^T and det C det D) instead of the push-forward F_bar D_m F_bar^T (two
products, a similar tensor). `maxwell_energy_and_dissipation` returns free energy and dissipation
from one pass over the arms (each history slot read once); the element kernels call it on energy
steps through the `energy_and_dissipation` attribute of the two functions (kernels.law_hooks).
"""

import numpy as np
import warp as wp

MAX_MAXWELL_TERMS = 8
HISTORY_SLOTS = MAX_MAXWELL_TERMS + 1

vec8 = wp.types.vector(length=MAX_MAXWELL_TERMS, dtype=float)


@wp.struct
class MaxwellMaterial:
    """Generalized-Maxwell parameters, SI units.

    long_term_shear_modulus: G_inf, Pa. bulk_modulus: K, Pa. term_count: active arms, 0..8
    (0 is a plain Neo-Hookean solid of shear modulus G_inf). shear_moduli: G_m, Pa.
    relaxation_times: tau_m, s (> 0 for every active arm).
    step_time_step, step_decay, step_weight: a cache of the arms' step factors exp(-dt/tau_m) and
    (1 - exp(-dt/tau_m)) / (dt/tau_m) for the time step dt = step_time_step (s; 0, the default,
    means none), filled by `prepare_maxwell_time_step`; a call with any other time step computes
    the factors itself, so the cache changes only the cost and the last bit of the result.
    """

    long_term_shear_modulus: float
    bulk_modulus: float
    term_count: int
    shear_moduli: vec8
    relaxation_times: vec8
    step_time_step: float
    step_decay: vec8
    step_weight: vec8


def prepare_maxwell_time_step(material: MaxwellMaterial, time_step: float) -> None:
    """Store the arms' step factors for `time_step` (s) in `material` (host side, once per time step).

    Computed in float64 from the float32 values the kernels see, then rounded: at least as accurate
    as the in-kernel fallback. Does nothing when the cache already holds `time_step`.
    """
    dt = float(np.float32(time_step))
    if dt <= 0.0 or float(material.step_time_step) == dt:
        return
    count = int(material.term_count)
    times = np.asarray(list(material.relaxation_times), dtype=np.float32).astype(np.float64)
    decay = np.zeros(MAX_MAXWELL_TERMS)
    weight = np.zeros(MAX_MAXWELL_TERMS)
    h = dt / times[:count]
    decay[:count] = np.exp(-h)
    weight[:count] = -np.expm1(-h) / h
    material.step_decay = vec8(*decay)
    material.step_weight = vec8(*weight)
    material.step_time_step = dt


@wp.func
def _relaxed_fraction_per_unit_h(h: float) -> float:
    """(1 - exp(-h)) / h, accurate in float32 from h = 0 (returns 1) to h -> infinity."""
    if h < 1.0e-3:
        # Taylor series: the direct form loses all digits when exp(-h) rounds to 1.
        return 1.0 - h * (0.5 - h * (1.0 / 6.0 - h / 24.0))
    u = wp.exp(-h)
    if u == 0.0:
        return 1.0 / h
    # Kahan's expm1 trick: dividing by ln(u) of the rounded u (= -h) cancels the rounding of u.
    return (u - 1.0) / wp.log(u)


@wp.func
def _step_factors(material: MaxwellMaterial, time_step: float, use_cache: bool, m: int) -> wp.vec2:
    """(exp(-h), (1 - exp(-h))/h) for arm m, h = dt/tau_m: from the struct's cache or computed."""
    if use_cache:
        return wp.vec2(material.step_decay[m], material.step_weight[m])
    h = time_step / material.relaxation_times[m]
    return wp.vec2(wp.exp(-h), _relaxed_fraction_per_unit_h(h))


@wp.func
def _inverse_cube_root(x: float) -> float:
    """x^(-1/3), to float32 round-off; NaN for x <= 0.

    libm's pow or cbrt cost as much as the rest of a Neo-Hookean stress, so near 1 (every volume
    ratio of a nearly incompressible solid) the binomial series in t = x - 1 to t^5, evaluated in
    Estrin form (truncation 0.11 t^6 < 7e-9 for |t| < 1/16), and out to |t| = 1/4 a second-order
    start with two Newton steps y <- y + y (1 - x y^3) / 3 (error 2e^2 per step: 3e-3, 2e-5, 1e-9).
    """
    t = x - 1.0
    if wp.abs(t) < 0.0625:
        t2 = t * t
        low = 1.0 - t * (1.0 / 3.0)
        mid = 2.0 / 9.0 - t * (14.0 / 81.0)
        high = 35.0 / 243.0 - t * (91.0 / 729.0)
        return low + t2 * (mid + t2 * high)
    if wp.abs(t) < 0.25:
        y = 1.0 - t * (1.0 / 3.0 - t * (2.0 / 9.0))
        y += y * (1.0 - x * y * y * y) * (1.0 / 3.0)
        y += y * (1.0 - x * y * y * y) * (1.0 / 3.0)
        return y
    if x > 0.0:
        return wp.pow(x, -1.0 / 3.0)
    return wp.nan


@wp.func
def _x_minus_log1p(y: float) -> float:
    """y - ln(1 + y) without cancellation for small y."""
    if wp.abs(y) < 1.0e-2:
        return y * y * (0.5 - y * (1.0 / 3.0 - y * (0.25 - y * 0.2)))
    return y - wp.log(1.0 + y)


@wp.func
def _gap_from_invariants(i1: float, i2: float, i3: float) -> float:
    """tr(Y) - ln det(I + Y) from the principal invariants of Y (see `_conformation_gap`)."""
    return _x_minus_log1p(i1 + i2 + i3) - (i2 + i3)


@wp.func
def _conformation_gap(y: wp.mat33) -> float:
    """tr(Y) - ln det(I + Y) >= 0 for I + Y positive definite, without cancellation.

    det(I + Y) = 1 + I1 + I2 + I3 with the principal invariants of Y, so
    tr Y - ln det(I + Y) = -(I2 + I3) + (s - ln(1 + s)), s = I1 + I2 + I3; each term is formed
    from products of the (small) entries of Y instead of differences of numbers near 1.
    """
    i1 = wp.trace(y)
    i2 = 0.5 * (i1 * i1 - wp.ddot(y, wp.transpose(y)))
    i3 = wp.determinant(y)
    return _gap_from_invariants(i1, i2, i3)


@wp.func
def _volumetric_energy(bulk_modulus: float, volume_ratio: float) -> float:
    """U(J) = K/4 (J^2 - 1 - 2 ln J), written in j = J - 1 to avoid cancellation near J = 1."""
    j = volume_ratio - 1.0
    return 0.25 * bulk_modulus * (j * j + 2.0 * _x_minus_log1p(j))


@wp.func
def _deviator(m: wp.mat33) -> wp.mat33:
    return m - wp.identity(n=3, dtype=float) * (wp.trace(m) / 3.0)


@wp.func
def _isochoric_part(deformation_gradient: wp.mat33) -> wp.mat33:
    return deformation_gradient * _inverse_cube_root(wp.determinant(deformation_gradient))


@wp.func
def _arm_push_forward(f_bar: wp.mat33, offset: wp.mat33) -> wp.mat33:
    """F_bar D F_bar^T: a (weighted sum of) arm offset(s) in the current configuration, for the stress."""
    return f_bar * offset * wp.transpose(f_bar)


@wp.func
def _arm_conformation_offset(c_bar: wp.mat33, offset: wp.mat33) -> wp.mat33:
    """Z_m = C_bar D_m = c_m - I, with c_m = C_bar A_m the arm's conformation tensor.

    The arm's energy and dissipation are functions of the eigenvalues of c_m only, so this one
    product stands in for the push-forward F_bar D_m F_bar^T (two products; similar to Z_m, by F_bar^T).
    """
    return c_bar * offset


@wp.func
def _dissipation_gap(z: wp.mat33) -> float:
    """tr(c + c^-1 - 2 I) = tr(Z^2 (I + Z)^-1) for c = I + Z: formed from Z, without cancellation.

    The trace of a product as Z^2 : ((I + Z)^-1)^T, a third of the multiplications of the product."""
    return wp.ddot(z * z, wp.transpose(wp.inverse(wp.identity(n=3, dtype=float) + z)))


# -- generic 3-D functions -------------------------------------------------------------------------


@wp.func
def maxwell_cauchy_stress(
    material: MaxwellMaterial,
    deformation_gradient: wp.mat33,
    time_step: float,
    point: int,
    history_in: wp.array2d(dtype=wp.mat33),
    history_out: wp.array2d(dtype=wp.mat33),
) -> wp.mat33:
    """Advance the arms of `point` over `time_step` (s) to `deformation_gradient`; Cauchy stress, Pa.

    The driving tensor C_bar^-1 is taken to vary linearly over the step, and the arm equation is
    integrated exactly for that path: D <- exp(-h) D - (1 - exp(-h))/h * dC_bar^-1, h = dt/tau.
    A zero time step is a pure jump (the arms respond elastically). An inverted point (J <= 0)
    gives NaN, for the caller's stability check to catch rather than a silently clamped stress.
    """
    identity = wp.identity(n=3, dtype=float)
    volume_ratio = wp.determinant(deformation_gradient)
    f_bar = deformation_gradient * _inverse_cube_root(volume_ratio)
    deviatoric = f_bar * wp.transpose(f_bar) * material.long_term_shear_modulus
    if material.term_count > 0:
        driving_offset = wp.inverse(wp.transpose(f_bar) * f_bar) - identity
        # Difference of two stored small tensors: exact in floating point, so increments telescope.
        driving_increment = driving_offset - history_in[point, 0]
        history_out[point, 0] = driving_offset
        use_cache = time_step == material.step_time_step and time_step > 0.0
        # sum_m G_m dev(F_bar D_m F_bar^T) = dev(F_bar (sum_m G_m D_m) F_bar^T): one push-forward.
        weighted_offset = wp.mat33(0.0)
        for m in range(material.term_count):
            factors = _step_factors(material, time_step, use_cache, m)
            offset = history_in[point, m + 1] * factors[0] - driving_increment * factors[1]
            history_out[point, m + 1] = offset
            weighted_offset += offset * material.shear_moduli[m]
        deviatoric += _arm_push_forward(f_bar, weighted_offset)

    pressure = 0.5 * material.bulk_modulus * (volume_ratio - 1.0 / volume_ratio)
    return _deviator(deviatoric) / volume_ratio + identity * pressure


@wp.func
def _equilibrium_energy(material: MaxwellMaterial, f_bar: wp.mat33, volume_ratio: float) -> float:
    """G_inf/2 (tr b_bar - 3) + U(J), J/m^3.

    G_inf/2 (tr b_bar - 3) equals G_inf/2 (tr b_bar - 3 - ln det b_bar) since det b_bar = 1; the
    second form is evaluated without cancellation.
    """
    identity = wp.identity(n=3, dtype=float)
    energy = 0.5 * material.long_term_shear_modulus * _conformation_gap(f_bar * wp.transpose(f_bar) - identity)
    return energy + _volumetric_energy(material.bulk_modulus, volume_ratio)


@wp.func
def maxwell_free_energy_density(
    material: MaxwellMaterial,
    deformation_gradient: wp.mat33,
    point: int,
    history: wp.array2d(dtype=wp.mat33),
) -> float:
    """Helmholtz free energy per reference volume, J/m^3: equilibrium + volumetric + arms.

    `history` is the state after the step that reached `deformation_gradient`.
    """
    volume_ratio = wp.determinant(deformation_gradient)
    f_bar = deformation_gradient * _inverse_cube_root(volume_ratio)
    energy = _equilibrium_energy(material, f_bar, volume_ratio)
    if material.term_count == 0:
        return energy
    c_bar = wp.transpose(f_bar) * f_bar
    for m in range(material.term_count):
        z = _arm_conformation_offset(c_bar, history[point, m + 1])
        energy += 0.5 * material.shear_moduli[m] * _conformation_gap(z)
    return energy


@wp.func
def maxwell_dissipation_rate(
    material: MaxwellMaterial,
    deformation_gradient: wp.mat33,
    point: int,
    history: wp.array2d(dtype=wp.mat33),
) -> float:
    """Viscous dissipation rate per reference volume, W/m^3, from the arms' internal variables.

    Per arm G_m/(2 tau_m) tr(c + c^-1 - 2I) = G_m/(2 tau_m) tr(Z^2 (I + Z)^-1) with c = I + Z;
    at small strain this is s_m:s_m / (2 G_m tau_m) with s_m the arm's deviatoric stress.
    """
    rate = float(0.0)
    if material.term_count == 0:
        return rate
    f_bar = _isochoric_part(deformation_gradient)
    c_bar = wp.transpose(f_bar) * f_bar
    for m in range(material.term_count):
        z = _arm_conformation_offset(c_bar, history[point, m + 1])
        rate += 0.5 * material.shear_moduli[m] / material.relaxation_times[m] * _dissipation_gap(z)
    return rate


@wp.func
def maxwell_energy_and_dissipation(
    material: MaxwellMaterial,
    deformation_gradient: wp.mat33,
    point: int,
    history: wp.array2d(dtype=wp.mat33),
) -> wp.vec2:
    """(`maxwell_free_energy_density`, `maxwell_dissipation_rate`): J/m^3, W/m^3, in one pass.

    The two share J^(-1/3), C_bar, and each arm's history read and conformation offset Z_m; the
    per-arm terms are the same expressions as in the two functions, so the results are the same.
    """
    volume_ratio = wp.determinant(deformation_gradient)
    f_bar = deformation_gradient * _inverse_cube_root(volume_ratio)
    energy = _equilibrium_energy(material, f_bar, volume_ratio)
    rate = float(0.0)
    if material.term_count > 0:
        c_bar = wp.transpose(f_bar) * f_bar
        for m in range(material.term_count):
            z = _arm_conformation_offset(c_bar, history[point, m + 1])
            energy += 0.5 * material.shear_moduli[m] * _conformation_gap(z)
            rate += 0.5 * material.shear_moduli[m] / material.relaxation_times[m] * _dissipation_gap(z)
    return wp.vec2(energy, rate)


# -- plane-strain variants -------------------------------------------------------------------------
# Same signatures and results as the generic functions, for F = [[F00, F01, 0], [F10, F11, 0], [0, 0, F22]]
# and a history of the same block form (which the law keeps once it starts from zero, as the model
# does). Every tensor then has an in-plane 2x2 block and a 33 component: a 2x2 inverse, products and
# invariants replace the 3x3 ones. The entries outside the block are returned and stored as zeros.


vec5 = wp.types.vector(length=5, dtype=float)


@wp.func
def _plane_block(m: wp.mat33) -> vec5:
    """The entries 00, 01, 10, 11, 22 of a block-form tensor."""
    return vec5(m[0, 0], m[0, 1], m[1, 0], m[1, 1], m[2, 2])


@wp.func
def _plane_push_forward(s2: float, f: wp.mat22, f22: float, d: wp.mat33) -> wp.mat33:
    """F_bar D F_bar^T for block-form F_bar = s (f, f22) and D."""
    d2 = wp.mat22(d[0, 0], d[0, 1], d[1, 0], d[1, 1])
    y = f * d2 * wp.transpose(f) * s2
    return wp.mat33(y[0, 0], y[0, 1], 0.0, y[1, 0], y[1, 1], 0.0, 0.0, 0.0, s2 * f22 * f22 * d[2, 2])


@wp.func
def _plane_gap(y: wp.mat33) -> float:
    """`_conformation_gap` of a block-form Y, its invariants from the block's minors."""
    minor = y[0, 0] * y[1, 1] - y[0, 1] * y[1, 0]
    in_plane = y[0, 0] + y[1, 1]
    return _gap_from_invariants(in_plane + y[2, 2], minor + in_plane * y[2, 2], minor * y[2, 2])


@wp.func
def maxwell_cauchy_stress_plane_strain(
    material: MaxwellMaterial,
    deformation_gradient: wp.mat33,
    time_step: float,
    point: int,
    history_in: wp.array2d(dtype=wp.mat33),
    history_out: wp.array2d(dtype=wp.mat33),
) -> wp.mat33:
    """`maxwell_cauchy_stress` for a block-form (plane-strain) F and history."""
    f = wp.mat22(deformation_gradient[0, 0], deformation_gradient[0, 1],
                 deformation_gradient[1, 0], deformation_gradient[1, 1])
    f22 = deformation_gradient[2, 2]
    plane_det = wp.determinant(f)
    # The 3x3 form, rounded exactly as the generic function rounds it (the pressure of a nearly
    # incompressible solid amplifies the last bit of J - 1 by K/G).
    volume_ratio = wp.determinant(deformation_gradient)
    s = _inverse_cube_root(volume_ratio)
    s2 = s * s
    # F_bar F_bar^T, scaled by G_inf
    b = f * wp.transpose(f) * (s2 * material.long_term_shear_modulus)
    b22 = s2 * f22 * f22 * material.long_term_shear_modulus
    deviatoric = wp.mat33(b[0, 0], b[0, 1], 0.0, b[1, 0], b[1, 1], 0.0, 0.0, 0.0, b22)
    if material.term_count > 0:
        # C_bar^-1 = (s^2 F^T F)^-1: in-plane adj(f) adj(f)^T / (s^2 det^2), 33 component 1 / (s^2 F22^2).
        adjugate = wp.mat22(f[1, 1], -f[0, 1], -f[1, 0], f[0, 0])
        inverse_block = adjugate * wp.transpose(adjugate) * (1.0 / (s2 * plane_det * plane_det))
        driving_offset = wp.mat33(inverse_block[0, 0] - 1.0, inverse_block[0, 1], 0.0,
                                  inverse_block[1, 0], inverse_block[1, 1] - 1.0, 0.0,
                                  0.0, 0.0, 1.0 / (s2 * f22 * f22) - 1.0)
        driving_increment = _plane_block(driving_offset) - _plane_block(history_in[point, 0])
        history_out[point, 0] = driving_offset
        use_cache = time_step == material.step_time_step and time_step > 0.0
        # The five block entries of each arm, as a vec5 (the other four are zero).
        weighted_offset = vec5(0.0)
        # Unrolled over all slots (constant indices, no loop bookkeeping); inactive arms are skipped.
        for m in range(wp.static(MAX_MAXWELL_TERMS)):
            if m < material.term_count:
                factors = _step_factors(material, time_step, use_cache, m)
                offset = _plane_block(history_in[point, m + 1]) * factors[0] - driving_increment * factors[1]
                history_out[point, m + 1] = wp.mat33(offset[0], offset[1], 0.0, offset[2], offset[3], 0.0,
                                                     0.0, 0.0, offset[4])
                weighted_offset += offset * material.shear_moduli[m]
        deviatoric += _plane_push_forward(s2, f, f22, wp.mat33(
            weighted_offset[0], weighted_offset[1], 0.0, weighted_offset[2], weighted_offset[3], 0.0,
            0.0, 0.0, weighted_offset[4]))

    inverse_volume_ratio = 1.0 / volume_ratio
    pressure = 0.5 * material.bulk_modulus * (volume_ratio - inverse_volume_ratio)
    mean = (deviatoric[0, 0] + deviatoric[1, 1] + deviatoric[2, 2]) * (1.0 / 3.0)
    return wp.mat33(
        (deviatoric[0, 0] - mean) * inverse_volume_ratio + pressure, deviatoric[0, 1] * inverse_volume_ratio, 0.0,
        deviatoric[1, 0] * inverse_volume_ratio, (deviatoric[1, 1] - mean) * inverse_volume_ratio + pressure, 0.0,
        0.0, 0.0, (deviatoric[2, 2] - mean) * inverse_volume_ratio + pressure)


@wp.func
def _plane_equilibrium_energy(material: MaxwellMaterial, f: wp.mat22, f22: float, s2: float,
                              volume_ratio: float) -> float:
    """`_equilibrium_energy` for block-form F_bar = s (f, f22), s2 = s^2."""
    b = f * wp.transpose(f) * s2
    b_offset = wp.mat33(b[0, 0] - 1.0, b[0, 1], 0.0, b[1, 0], b[1, 1] - 1.0, 0.0, 0.0, 0.0, s2 * f22 * f22 - 1.0)
    energy = 0.5 * material.long_term_shear_modulus * _plane_gap(b_offset)
    return energy + _volumetric_energy(material.bulk_modulus, volume_ratio)


@wp.func
def _plane_arm_invariants(c_block: wp.mat22, c_block_det: float, c22: float, d: wp.mat33) -> wp.vec3:
    """(trace, determinant) of the in-plane block of Z_m = C_bar D_m, and its 33 entry, for a
    block-form C_bar (in-plane block `c_block` with determinant `c_block_det`, 33 entry `c22`) and D_m.

    Energy and dissipation of an arm need no more than these (`_arm_conformation_offset`):
    tr(C D) = C : D^T, det(C D) = det C det D, so no product of the blocks is formed at all.
    """
    trace = (c_block[0, 0] * d[0, 0] + c_block[0, 1] * d[1, 0]) + (c_block[1, 0] * d[0, 1] + c_block[1, 1] * d[1, 1])
    minor = c_block_det * (d[0, 0] * d[1, 1] - d[0, 1] * d[1, 0])
    return wp.vec3(trace, minor, c22 * d[2, 2])


@wp.func
def _plane_energy_gap(z: wp.vec3) -> float:
    """`_conformation_gap` of a block-form Z from `_plane_arm_invariants`."""
    return _gap_from_invariants(z[0] + z[2], z[1] + z[0] * z[2], z[1] * z[2])


@wp.func
def _plane_dissipation_gap_over(z: wp.vec3, relaxation_time: float) -> float:
    """`_dissipation_gap` of a block-form Z from `_plane_arm_invariants`, divided by tau (1/s).

    With t, d the block's trace and determinant (Cayley-Hamilton): tr(Z^2 (I + Z)^-1) of the block is
    (t^2 - 2d + t d) / (1 + t + d), where t^2 - 2d = tr(Z^2) >= t^2/2 (real eigenvalues: Z is similar
    to a symmetric tensor), so nothing cancels; the 33 part is z^2 / (1 + z). One division for both
    and the 1/tau.
    """
    t = z[0]
    d = z[1]
    block_det = 1.0 + t + d  # det(I + Z) of the block
    one_33 = 1.0 + z[2]
    numerator = (t * t - 2.0 * d + t * d) * one_33 + z[2] * z[2] * block_det
    return numerator / (block_det * one_33 * relaxation_time)


@wp.func
def _plane_conformation(f: wp.mat22, f22: float, s2: float) -> wp.vec4:
    """C_bar of block-form F_bar = s (f, f22): in-plane block entries 00, 01, 11 and the 33 entry."""
    c = wp.transpose(f) * f * s2
    return wp.vec4(c[0, 0], c[0, 1], c[1, 1], s2 * f22 * f22)


@wp.func
def maxwell_free_energy_density_plane_strain(
    material: MaxwellMaterial,
    deformation_gradient: wp.mat33,
    point: int,
    history: wp.array2d(dtype=wp.mat33),
) -> float:
    """`maxwell_free_energy_density` for a block-form (plane-strain) F and history."""
    f = wp.mat22(deformation_gradient[0, 0], deformation_gradient[0, 1],
                 deformation_gradient[1, 0], deformation_gradient[1, 1])
    f22 = deformation_gradient[2, 2]
    volume_ratio = wp.determinant(deformation_gradient)
    s = _inverse_cube_root(volume_ratio)
    s2 = s * s
    energy = _plane_equilibrium_energy(material, f, f22, s2, volume_ratio)
    if material.term_count == 0:
        return energy
    c = _plane_conformation(f, f22, s2)
    c_block = wp.mat22(c[0], c[1], c[1], c[2])
    c_block_det = wp.determinant(c_block)
    for m in range(material.term_count):
        z = _plane_arm_invariants(c_block, c_block_det, c[3], history[point, m + 1])
        energy += 0.5 * material.shear_moduli[m] * _plane_energy_gap(z)
    return energy


@wp.func
def maxwell_dissipation_rate_plane_strain(
    material: MaxwellMaterial,
    deformation_gradient: wp.mat33,
    point: int,
    history: wp.array2d(dtype=wp.mat33),
) -> float:
    """`maxwell_dissipation_rate` for a block-form (plane-strain) F and history."""
    rate = float(0.0)
    if material.term_count == 0:
        return rate
    f = wp.mat22(deformation_gradient[0, 0], deformation_gradient[0, 1],
                 deformation_gradient[1, 0], deformation_gradient[1, 1])
    s = _inverse_cube_root(wp.determinant(deformation_gradient))
    c = _plane_conformation(f, deformation_gradient[2, 2], s * s)
    c_block = wp.mat22(c[0], c[1], c[1], c[2])
    c_block_det = wp.determinant(c_block)
    for m in range(material.term_count):
        z = _plane_arm_invariants(c_block, c_block_det, c[3], history[point, m + 1])
        rate += 0.5 * material.shear_moduli[m] * _plane_dissipation_gap_over(z, material.relaxation_times[m])
    return rate


@wp.func
def maxwell_energy_and_dissipation_plane_strain(
    material: MaxwellMaterial,
    deformation_gradient: wp.mat33,
    point: int,
    history: wp.array2d(dtype=wp.mat33),
) -> wp.vec2:
    """`maxwell_energy_and_dissipation` for a block-form (plane-strain) F and history: each arm's
    history is read and its invariants formed once, for both sums."""
    f = wp.mat22(deformation_gradient[0, 0], deformation_gradient[0, 1],
                 deformation_gradient[1, 0], deformation_gradient[1, 1])
    f22 = deformation_gradient[2, 2]
    volume_ratio = wp.determinant(deformation_gradient)
    s = _inverse_cube_root(volume_ratio)
    s2 = s * s
    energy = _plane_equilibrium_energy(material, f, f22, s2, volume_ratio)
    rate = float(0.0)
    if material.term_count > 0:
        c = _plane_conformation(f, f22, s2)
        c_block = wp.mat22(c[0], c[1], c[1], c[2])
        c_block_det = wp.determinant(c_block)
        for m in range(material.term_count):
            z = _plane_arm_invariants(c_block, c_block_det, c[3], history[point, m + 1])
            energy += 0.5 * material.shear_moduli[m] * _plane_energy_gap(z)
            rate += 0.5 * material.shear_moduli[m] * _plane_dissipation_gap_over(z, material.relaxation_times[m])
    return wp.vec2(energy, rate)


# The quad kernel (kernels.element_quad) swaps in a function's `plane_strain_variant`, and calls
# the stress function's `prepare_time_step(material, time_step)` on the host before a launch.
maxwell_cauchy_stress.plane_strain_variant = maxwell_cauchy_stress_plane_strain
maxwell_free_energy_density.plane_strain_variant = maxwell_free_energy_density_plane_strain
maxwell_dissipation_rate.plane_strain_variant = maxwell_dissipation_rate_plane_strain
maxwell_energy_and_dissipation.plane_strain_variant = maxwell_energy_and_dissipation_plane_strain
# The element and material-point kernels call the fused function in place of the pair it names
# (kernels.law_hooks.energy_and_dissipation_func): one pass over the arms on energy steps.
maxwell_free_energy_density.energy_and_dissipation = maxwell_energy_and_dissipation
maxwell_dissipation_rate.energy_and_dissipation = maxwell_energy_and_dissipation
maxwell_cauchy_stress.prepare_time_step = prepare_maxwell_time_step
maxwell_cauchy_stress_plane_strain.prepare_time_step = prepare_maxwell_time_step
