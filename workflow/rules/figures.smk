# One figure per scene, drawn from its table and its runs' stores (solver.study.figures).


rule figure:
    input:
        table="results/tables/{scene}.csv",
        stores=scene_stores,
        checks=paper_check_table_of,
        lines=scene_lines,
        attractors=attractor_inputs_of,
    output:
        report(
            "results/figures/{scene}.png",
            caption="../report/figure.rst",
            category="Figures",
            labels={"scene": "{scene}"},
        ),
    params:
        spec=scene_spec,
    log:
        "results/logs/figure/{scene}.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/figure.py"


rule movie:
    input:
        "results/runs/{run_id}.zarr",
    output:
        f"results/movies/{{scene}}/{{run_id}}.{MOVIE_EXT}",
    params:
        options=movie_options,
    log:
        "results/logs/movie/{scene}/{run_id}.log",
    conda:
        "../../environment.yml"
    script:
        "../scripts/movie.py"
