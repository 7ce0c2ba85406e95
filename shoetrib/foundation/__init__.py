"""The bottom of the package: input errors (exit code 2), units, the plugin records and hook specifications, the plugin registry, and curve fits."""
