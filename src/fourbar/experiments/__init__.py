"""The experiment layer: one run, its folder, studies over seeds, the reproduction of Table 3.

Written once over a mechanism's :class:`~fourbar.model.LinkageModel`: :mod:`.cases` (the
paper's three cases as problems), :mod:`.run` (one optimisation run and its result),
:mod:`.identity` (which run a result is; a folder's overwrite policy), :mod:`.run_files` (the run folder), :mod:`.results` (reading a result back), :mod:`.archive`
and :mod:`.archive_rules` (the bounded Pareto archive), :mod:`.quality` and :mod:`.hvapprox`
(hypervolume), :mod:`.statistics` (the tests of a study), :mod:`.study` (many runs on
Dask), :mod:`.reproduce` (Table 3) and :mod:`.report` (a study's report).
"""
