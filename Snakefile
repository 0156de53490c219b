"""Sweep pipeline of the membrane-flutter study (see README.md ("The sweep pipeline")).

config (validated) -> scenes -> cases -> run ids -> results/runs/<id>.zarr (rule simulate)
-> results/outcomes/<id>.json (classify) -> results/tables/*.csv (tabulate)
-> results/figures/<scene>.png (figure).

Without --configfile the embedded default config/config.yaml is used; a --configfile replaces it
(it is not merged with it).
"""

import os

from snakemake.utils import min_version, validate

min_version("8.0")

if not workflow.overwrite_configfiles:

    configfile: os.path.join(workflow.basedir, "config", "config.yaml")


from solver.study.scenes import Sweep

SWEEP = Sweep(config)  # checks first, with messages that name the bad key/scene and what is allowed
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/attractors_common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/classify.smk"
include: "workflow/rules/tabulate.smk"
include: "workflow/rules/attractors.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/stability.smk"


localrules:
    all,
    runs_index,
    classify,
    tabulate,
    tabulate_scene,
    accuracy_table,
    crossing_table,
    figure,
    movie,
    attractor_table,
    attractor_sets,
    attractor_figure,


rule all:
    default_target: True
    input:
        "results/tables/runs.csv",
        "results/tables/outcomes.csv",
        expand("results/tables/{scene}.csv", scene=SCENES),
        expand("results/figures/{scene}.png", scene=SCENES),
        expand("results/tables/{scene}_errors.csv", scene=ACCURACY_SCENES),
        expand("results/tables/crossings/{scene}.csv", scene=EIGEN_MAPS),
        movie_files(),
        attractor_table_files(),
        attractor_figure_files(),
