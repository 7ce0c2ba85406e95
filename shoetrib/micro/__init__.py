"""The microscopic (asperity-scale) friction model: an explicit plane-strain FE block on a rigid rough floor."""

from shoetrib.explicit.audit import DissipationAudit, audit_window
from shoetrib.explicit.window import WindowCheck, creep_time

from .driver import EnergyAccount, MicroResult2D, load_to_pressure, loading_time_limit, run_micro_2d
from .floor import SampledFloor, cylinder_floor, floor_from_function, sawtooth_floor, sinusoid_floor
from .mesh import BlockMesh, centred_lines, graded_lines, structured_block_mesh
from .model import Contacts, Control, Ledger, Model, State, build_model
from .options import ContactRule, SolverOptions
from .solver import MicroSolver2D

__all__ = [
    "BlockMesh", "ContactRule", "Contacts", "Control", "DissipationAudit", "EnergyAccount", "Ledger",
    "MicroResult2D", "MicroSolver2D", "Model", "SampledFloor", "SolverOptions", "State", "WindowCheck",
    "audit_window", "build_model", "centred_lines", "creep_time", "cylinder_floor", "floor_from_function",
    "graded_lines", "load_to_pressure", "loading_time_limit", "run_micro_2d", "sawtooth_floor",
    "sinusoid_floor", "structured_block_mesh",
]
