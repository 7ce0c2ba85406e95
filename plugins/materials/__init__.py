"""Built-in material laws: Prony series, standard linear solid, elastic, Shore A hardness, and the broadband
master-curve and glass-transition laws."""

from shoetrib.api import hookimpl

from . import elastic, families, master_curve, prony, standard_linear_solid


@hookimpl
def shoetrib_material_laws():
    return [prony.RECORD, standard_linear_solid.RECORD, elastic.ELASTIC_RECORD, elastic.SHORE_A_RECORD,
            master_curve.MASTER_CURVE_RECORD, master_curve.GLASS_TRANSITION_RECORD, families.BRANCH_RECORD]
