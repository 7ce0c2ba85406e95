"""The outputs of the heel-contact study kind (shoetrib.studies.heel_contact): per contact face, totals,
the dynamic relaxation's convergence, the untreaded patches, and across a load sweep A = a F^b."""

from __future__ import annotations

from shoetrib.results.declared import fit_parameter, run_field, run_scalar, summary_field, summary_fit

NODE_POSITIONS = run_field("node_positions", "m", "volume mesh node coordinates (node x 3)")
ELEMENTS = run_field("elements", "1", "hexahedra as node indices (element x 8)")
CONTACT_FACES = run_field("contact_faces", "1", "the outsole's floor-facing quads as node indices (face x 4)")
FACE_PRESSURE = run_field("face_pressure", "Pa", "contact pressure p_i of every contact face")
FACE_AREA = run_field("face_area", "m^2", "area A_i of every contact face")
FACE_CENTROID = run_field("face_centroid", "m", "centroid of every contact face")
CENTRE_OF_PRESSURE = run_field("centre_of_pressure", "m", "centre of pressure on the floor")
FLOOR_NORMAL = run_field("floor_normal", "1", "unit normal of the tilted floor")
CONTACT_AREA = run_scalar("contact_area", "m^2", "total area of the faces in contact (sum A_i where p_i > 0)")
MEAN_PRESSURE = run_scalar("mean_pressure", "Pa", "normal force over the contact area")
PEAK_PRESSURE = run_scalar("peak_pressure", "Pa", "largest face pressure")
NORMAL_FORCE = run_scalar("normal_force", "N", "normal force the floor carries (the target)")
CONTACT_FORCE = run_scalar("contact_force", "N", "sum of the contact faces' forces at the end of the relaxation")
LARGEST_PATCH_AREA = run_scalar("largest_patch_area", "m^2", "area of the largest untreaded contact patch")

RUN = (
    NODE_POSITIONS, ELEMENTS, CONTACT_FACES, FACE_PRESSURE, FACE_AREA, FACE_CENTROID, CENTRE_OF_PRESSURE, FLOOR_NORMAL,
    CONTACT_AREA, MEAN_PRESSURE, PEAK_PRESSURE, NORMAL_FORCE, CONTACT_FORCE,
    run_scalar("force_balance_error", "1", "|contact force - normal force| / normal force (convergence)"),
    run_scalar("kinetic_energy_ratio", "1", "kinetic over internal energy at the end (convergence)"),
    run_scalar("hourglass_energy_ratio", "1", "hourglass over internal energy at the end"),
    run_scalar("last_push", "m", "the rigid last's displacement at the end"),
    run_scalar("step_count", "1", "dynamic-relaxation steps"),
    run_scalar("relaxation_wall_time", "s", "wall-clock time of the relaxation"),
    run_scalar("element_steps_per_second", "1/s", "element updates per second of wall time"),
    run_scalar("element_count", "1", "hexahedra in the mesh"),
    run_scalar("youngs_modulus", "Pa", "the elastic outsole's Young's modulus (the law's instantaneous one)"),
    run_scalar("mesh_scaled_jacobian_min", "1", "smallest scaled Jacobian of the mesh"),
    run_scalar("untreaded_patch_count", "1", "connected untreaded contact patches"),
    LARGEST_PATCH_AREA,
    run_scalar("largest_patch_ap_length", "m", "anterior-posterior length of the largest patch"),
    run_scalar("largest_patch_ml_length", "m", "medial-lateral length of the largest patch"),
    run_scalar("rectangular_untreaded_area", "m^2", "the largest patch's bounding rectangle"),
    run_field("patch_area", "m^2", "area of every untreaded patch"),
    run_field("patch_ap_length", "m", "anterior-posterior length of every patch"),
    run_field("patch_ml_length", "m", "medial-lateral length of every patch"),
)

SUMMARY_NORMAL_FORCE = summary_field("normal_force", "N", "each run's normal force")
SUMMARY_ANGLE = summary_field("angle", "deg", "each run's shoe-floor angle")
SUMMARY_CONTACT_AREA = summary_field("contact_area", "m^2", "each run's contact area")
SUMMARY_GROUP = summary_field("group", "1", "each run's group: the runs that differ only in their normal force")
CONTACT_AREA_POWER_LAW = summary_fit("contact_area_power_law_<group>", "A = a F^b (Eq. 5-3) over one group's "
                                     "runs, three loads or more", (
    fit_parameter("a", "m^2/N^b", "prefactor"), fit_parameter("a_standard_error", "m^2/N^b", "its standard error"),
    fit_parameter("b", "1", "exponent"), fit_parameter("b_standard_error", "1", "its standard error"),
    fit_parameter("r_squared", "1", "coefficient of determination")))

SUMMARY = (
    SUMMARY_NORMAL_FORCE, SUMMARY_ANGLE, SUMMARY_CONTACT_AREA,
    summary_field("mean_pressure", "Pa", "each run's mean pressure"),
    SUMMARY_GROUP, CONTACT_AREA_POWER_LAW,
)

OUTPUTS = RUN + SUMMARY
