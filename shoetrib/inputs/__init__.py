"""Study-file tables and their checks: the config fields, the gait quantities declared once, and mesh sanity."""
