# Helpers shared by the rules: everything comes from SWEEP (solver.study.scenes.Sweep of the config).
import importlib.util
import json

RUN_IDS = sorted(SWEEP.runs)
SCENES = list(SWEEP.scenes)
ACCURACY_SCENES = [s for s in SCENES if SWEEP.scenes[s].kind == "accuracy"]
MOVIE_SCENES = [s for s in SCENES if SWEEP.scenes[s].kind == "movie"]
PAPER_CHECK_SCENES = [s for s in SCENES if SWEEP.scenes[s].kind == "paper_check"]
# scenes of the linear stability engine (no runs): one job per line (rule stability_line)
EIGEN_SCENES = [s for s in SCENES if SWEEP.scenes[s].eigen]
EIGEN_MAPS = [s for s in EIGEN_SCENES if SWEEP.scenes[s].kind == "stability_map"]
LINES = SWEEP.eigen_lines()
# MP4 through the ffmpeg of imageio-ffmpeg; GIF (pillow) where that package is not installed
MOVIE_EXT = "mp4" if importlib.util.find_spec("imageio_ffmpeg") else "gif"


def movie_files():
    """results/movies/<scene>/<run_id>.mp4 of every movie scene."""
    return [f"results/movies/{s}/{rid}.{MOVIE_EXT}" for s in MOVIE_SCENES for rid in scene_run_ids(s)]


def movie_options(wildcards):
    p = SWEEP.scenes[wildcards.scene].plot
    return {k: p[k] for k in ("fps", "max_frames", "t_range", "title")}


def _quarantine_corrupt_stores():
    """Before the DAG is built: stores of this sweep that fail the quick check are moved aside
    (<id>.zarr.corrupt-<n>) and their outcome rows dropped, so Snakemake recomputes them."""
    from pathlib import Path

    from solver.store import quarantine_store, verify_store

    bad = set()
    for rid in RUN_IDS:
        p = Path("results/runs") / f"{rid}.zarr"
        if p.exists():
            problem = verify_store(p, rid)
            if problem:
                dest = quarantine_store(p, problem)
                bad.add(rid)
                print(f"corrupt run store {p} ({problem}): moved to {dest}, it will be rerun")
    if not bad:
        return
    # everything derived from a bad store is dropped (cheap to redo), so that Snakemake, which
    # does not regenerate missing intermediates under up-to-date outputs, recomputes the chain
    derived = [Path(f"results/outcomes/{rid}.json") for rid in bad]
    derived.append(Path("results/tables/outcomes.csv"))
    derived.append(Path("results/tables/paper_check.csv"))
    for scene in SCENES:
        if bad & set(scene_run_ids(scene)):
            derived += [Path(f"results/tables/{scene}.csv"), Path(f"results/figures/{scene}.png"),
                        Path(f"results/tables/{scene}_errors.csv")]
    for f in derived:
        f.unlink(missing_ok=True)



wildcard_constraints:
    run_id="[0-9a-f]{16}",
    line_id="[0-9a-f]{16}",
    scene="|".join(SCENES),


def run_case(run_id):
    """The Case of a run of the given configs. A run that none of them makes is asked for only as
    the source of an ``ic: state`` start (its store is that start's input): say so, and which
    config to add, rather than a bare KeyError."""
    try:
        return SWEEP.runs[run_id]
    except KeyError:
        starts = sorted(r for r, c in SWEEP.runs.items() if c.ic == "state" and c.start_run == run_id)
        raise ValueError(
            f"run {run_id} is not a run of the given configs"
            + (
                f", but {', '.join(starts)} start from its store (ic: state, start_run): give the "
                "config that makes it too (one more --configfile)"
                if starts
                else ""
            )
        ) from None


def case_params(wildcards):
    """The case's canonical content (non-default fields; what its id hashes)."""
    return run_case(wildcards.run_id).to_dict(drop_defaults=True)


def start_store(wildcards):
    """The store of the run an ``ic: state`` run starts from (none for the other starts)."""
    case = run_case(wildcards.run_id)
    return [f"results/runs/{case.start_run}.zarr"] if case.ic == "state" else []


def scene_spec(wildcards):
    return json.dumps(SWEEP.scenes[wildcards.scene].spec(), sort_keys=True)


def scene_run_ids(scene):
    """The runs of a scene (none for an eigen scene: its points are not runs)."""
    if SWEEP.scenes[scene].eigen:
        return []
    return list(dict.fromkeys(r.run_id for r in SWEEP.scenes[scene].runs))


def scene_lines(wildcards):
    """results/stability/<line id>.json of an eigen scene (nothing for other kinds)."""
    ids = [ln["id"] for ln in SWEEP.scenes[wildcards.scene].lines()]
    return expand("results/stability/{line_id}.json", line_id=ids)


def line_spec(wildcards):
    return json.dumps(LINES[wildcards.line_id], sort_keys=True)


def scene_outcomes(wildcards):
    return expand("results/outcomes/{run_id}.json", run_id=scene_run_ids(wildcards.scene))


def scene_stores(wildcards):
    return expand("results/runs/{run_id}.zarr", run_id=scene_run_ids(wildcards.scene))


def classify_params():
    return config.get("classify") or {}


def paper_check_specs():
    """Specs (with their claims) of every paper_check scene: a change of a claim reruns the table."""
    return json.dumps([SWEEP.scenes[s].spec() for s in PAPER_CHECK_SCENES], sort_keys=True)


def paper_check_stores():
    ids = dict.fromkeys(rid for s in PAPER_CHECK_SCENES for rid in scene_run_ids(s))
    return expand("results/runs/{run_id}.zarr", run_id=list(ids))


def paper_check_table_of(wildcards):
    """The figure of a paper_check scene draws results/tables/paper_check.csv (so that the default
    target builds it); other kinds need nothing more."""
    if SWEEP.scenes[wildcards.scene].kind == "paper_check":
        return ["results/tables/paper_check.csv"]
    return []


_quarantine_corrupt_stores()
