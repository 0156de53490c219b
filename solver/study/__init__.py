"""The study layer: scenes (config checking and expansion into cases), the cost model, outcome
classification, tables, figures and accuracy tables. It imports the solver core, never the
reverse; the Snakefile and its rules call it.

Modules: :mod:`.scenes` (:class:`~.scenes.Sweep`), :mod:`.cost`, :mod:`.outcomes`
(:func:`~.outcomes.classify`), :mod:`.tables`, :mod:`.figures` (matplotlib), :mod:`.accuracy`.
"""
