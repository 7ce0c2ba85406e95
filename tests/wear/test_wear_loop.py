"""The wear loop's acceptance checks: Archard volume, volume balance, flatness, bevel wear, localisation, remeshing."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from shoetrib.foundation.plugin_registry import PluginRegistry
from shoetrib.plugins.geometry.parametric import GeometryParametricHeel
from shoetrib.plugins.wear import WearArchard, WearPowerLaw
from shoetrib.foundation.records import PluginKind
from shoetrib.solid3d.heel import run_heel_contact
from shoetrib.wear.column_outsole import build_mesh, design_from_mesh, design_state
from shoetrib.wear.loop import ContactState, WearMode, WearSettings, initial_state, iterate
from shoetrib.wear.surface import surface_nodes

K = 0.005e-9  # m^3/(N m), mid-range shoe outsole
REFERENCE = ContactState(40.0, 0.0, 0.0, 0.0)


def elastic(youngs_modulus=8e6):
    record = PluginRegistry.default().get(PluginKind.MATERIAL_LAW, "elastic")
    return record.factory(youngs_modulus=youngs_modulus, poisson_ratio=0.49, density=1200.0)


def outsole(heel, size_m):
    design = design_from_mesh(heel.volume_mesh(element_size_m=size_m, contact_refinement=2.0))
    return design, initial_state(design, build_mesh(design, design_state(design)))


def heel_contact(material):
    def contact(mesh, state):
        return run_heel_contact(mesh, material, normal_force_n=state.normal_force_n, angle_rad=state.angle_rad,
                                lateral_angle_rad=state.lateral_angle_rad)
    return contact


def even_pressure(pressure_pa):
    """A contact stand-in: every contact face carries the same pressure over its whole area."""
    def contact(mesh, state):
        area = mesh.contact_face_areas_m2()
        return SimpleNamespace(face_pressure_pa=np.full(area.size, pressure_pa), face_area_m2=area,
                               contact_area_m2=float(area.sum()))
    return contact


def small_block(**extra):
    return GeometryParametricHeel(heel_length=0.03, heel_width=0.03, heel_thickness=0.01, **extra)


def test_archard_flat_punch_removes_k_f_s():
    # A flat punch pressed square (0 deg) in physical mode: the mesh loses k F s, F the carried load.
    # 1 %: the relaxation's force tolerance is 1 %, and the column move is exact for a flat surface.
    design, state = outsole(small_block(), 5e-3)
    schedule = (ContactState(100.0, 0.0, 0.0, 10.0),)
    settings = WearSettings(law=WearArchard(k=K), schedule=schedule, reference=REFERENCE, mode=WearMode.PHYSICAL)
    worn, record = iterate(state, design, settings, heel_contact(elastic()), reference=False)
    expected = K * 100.0 * 10.0 * record.slip_m / 10.0
    assert record.slip_m == pytest.approx(10.0)  # 5e-6 mm per pass wear: one sub-step
    assert record.mesh_volume_change_m3 == pytest.approx(expected, rel=0.01)
    assert record.wear_volume_m3 == pytest.approx(expected, rel=0.01)


def test_flat_block_pressed_evenly_stays_flat():
    # Even pressure wears every node alike, through several remeshes: the bottom stays plane to
    # rounding (1e-12 m), and the volume lost is the plan area times the wear depth (1e-9 relative).
    design, state = outsole(small_block(), 5e-3)
    schedule = (ContactState(1.0, 0.0, 0.0, 1.0),)
    settings = WearSettings(law=WearArchard(k=K), schedule=schedule, reference=REFERENCE, aspect_ratio_growth=1.05)
    volume0 = state.column_mesh.mesh.volume_m3
    for _ in range(4):
        state, record = iterate(state, design, settings, even_pressure(2e5), reference=False)
    mesh = state.column_mesh.mesh
    bottom = mesh.nodes[np.unique(mesh.contact_faces), 2]
    assert np.ptp(bottom) < 1e-12
    assert bottom.mean() == pytest.approx(4 * 2e-4, rel=1e-9)
    assert state.remesh_count >= 1
    assert volume0 - mesh.volume_m3 == pytest.approx(0.03 * 0.03 * 8e-4, rel=1e-9)


@pytest.fixture(scope="module")
def beveled_heel():
    heel = GeometryParametricHeel(heel_length=0.06, heel_width=0.04, heel_thickness=0.015,
                                  bevel_angle=math.radians(10.0), bevel_length=0.015, block_length=0.01,
                                  block_width=0.01, groove_width=0.003, groove_depth=0.003)
    design, state = outsole(heel, 4e-3)
    return design, state


def test_heel_volume_per_iteration_is_sum_of_nodal_wear(beveled_heel):
    # On the beveled treaded heel at 7 deg, the volume the moved mesh loses equals sum(dh_i A_i) within
    # 2 % (the column move matches the normal move to first order in the surface slope change).
    design, state = beveled_heel
    settings = WearSettings(law=WearArchard(k=K), schedule=(ContactState(40.0, math.radians(7.0), 0.0, 48.0),),
                            reference=REFERENCE)
    _, record = iterate(state, design, settings, heel_contact(elastic()), reference=False)
    assert record.peak_depth_m == pytest.approx(2e-4, rel=1e-9)
    assert record.mesh_volume_change_m3 == pytest.approx(record.wear_volume_m3, rel=0.02)


def test_bevel_at_17_deg_wears_posterior_edge_first_and_power_law_localises(beveled_heel):
    design, state = beveled_heel
    mesh = state.column_mesh.mesh
    result = heel_contact(elastic())(mesh, ContactState(40.0, math.radians(17.0), 0.0, 48.0))
    surface = surface_nodes(mesh.nodes, mesh.contact_faces)
    pressure = surface.nodal_pressure_pa(result.face_pressure_pa, result.face_area_m2)
    x = mesh.nodes[surface.node, 0]
    archard = WearArchard(k=K).wear_depth(pressure, 48.0)
    # Posterior edge: the deepest wear lies on the bevel (x < 15 mm of a 60 mm heel).
    assert x[np.argmax(archard)] < 0.015
    assert np.all(archard[x > 0.03] == 0.0)

    def area_fraction_of_half_the_wear(depth):
        volume = depth * surface.area_m2
        order = np.argsort(volume)[::-1]
        needed = np.searchsorted(np.cumsum(volume[order]), 0.5 * volume.sum()) + 1
        worn = surface.area_m2[depth > 0.0].sum()
        return surface.area_m2[order[:needed]].sum() / worn

    linear = area_fraction_of_half_the_wear(WearPowerLaw(k=K, n=1.0, p_ref=2e5).wear_depth(pressure, 48.0))
    cubic = area_fraction_of_half_the_wear(WearPowerLaw(k=K, n=2.5, p_ref=2e5).wear_depth(pressure, 48.0))
    assert linear == pytest.approx(area_fraction_of_half_the_wear(archard), rel=1e-12)
    assert cubic < linear


def test_remesh_keeps_volume_and_contact_area(beveled_heel):
    # A remesh forced on the first iteration: volume within 1 % of the design less the worn volume,
    # contact area at the reference state within 3 % of the moved mesh's.
    design, state = beveled_heel
    volume0 = state.column_mesh.mesh.volume_m3
    settings = WearSettings(law=WearArchard(k=K), schedule=(ContactState(40.0, math.radians(7.0), 0.0, 48.0),),
                            reference=ContactState(250.0, math.radians(7.0), 0.0, 0.0), aspect_ratio_growth=1.0001)
    worn, record = iterate(state, design, settings, heel_contact(elastic()))
    assert record.remeshed
    assert worn.column_mesh.mesh.volume_m3 == pytest.approx(volume0 - record.wear_volume_m3, rel=0.01)
    assert record.reference.contact_area_m2 == pytest.approx(record.moved_contact_area_m2, rel=0.03)
