"""Rule movie: the movie of one run of a movie scene (solver.study.movies.render_movie)."""

import contextlib

from solver.study.movies import render_movie

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
    o = dict(sm.params.options)
    res = render_movie(
        sm.input[0],
        sm.output[0],
        fps=o["fps"],
        max_frames=o["max_frames"],
        t_range=o["t_range"],
        title=o["title"],
    )
    print(f"wrote {res['frames']} frames with {res['writer']}")
