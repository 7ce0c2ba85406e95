"""The outputs each built-in study kind declares (`StudyKindRecord.outputs`), one module per kind, plus the
run checks several kinds share (`checks`).

They sit in the results layer, not beside the kinds in `shoetrib.studies`, because the layers below the
kinds read them: the whole-shoe orchestrator reads a heel contact's and a micro sweep's datasets, and the
report's figure code reads every kind's, each through these declared names rather than as strings.
"""
