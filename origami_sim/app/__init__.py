"""What users run: the command line (:mod:`.cli`), the jobs behind ``simulate`` (:mod:`.job`,
:mod:`.sheet_job`, :mod:`.compliant_job`), sweeps on a local pool or Ray (:mod:`.sweep`) and
the live viewer (:mod:`.viewer`). The top floor: nothing in the package imports it.
"""
