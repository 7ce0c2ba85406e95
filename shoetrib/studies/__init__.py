"""Built-in study kinds: core modules, registered through the `shoetrib` entry point (pyproject.toml) the
same way a third-party study kind is."""

from shoetrib.foundation.hookspecs import hookimpl
from shoetrib.studies.heel_contact import HEEL_CONTACT_STUDY
from shoetrib.studies.material_point import MATERIAL_POINT_STUDY
from shoetrib.studies.micro_contact import MICRO_CONTACT_STUDY
from shoetrib.studies.micro_sweep import MICRO_SWEEP_STUDY
from shoetrib.studies.operating_point import OPERATING_POINT_STUDY
from shoetrib.studies.shoe_cof import SHOE_COF_STUDY
from shoetrib.studies.wear import WEAR_STUDY


@hookimpl
def shoetrib_study_kinds():
    return [HEEL_CONTACT_STUDY, MATERIAL_POINT_STUDY, MICRO_CONTACT_STUDY, MICRO_SWEEP_STUDY, OPERATING_POINT_STUDY,
            SHOE_COF_STUDY, WEAR_STUDY]
